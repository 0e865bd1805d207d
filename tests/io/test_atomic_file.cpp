// Atomic files: written whole or not at all, with errors that name the path.
#include <gtest/gtest.h>

#include <string>

#include "io/atomic_file.hpp"
#include "io_fixtures.hpp"

using namespace shz;
using namespace shz::io;
using namespace shz::iotest;

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTempFile) {
  TempDir d;
  const auto p = d / "a.txt";
  write_file_atomic(p, "first");
  EXPECT_EQ(slurp(p), "first");
  write_file_atomic(p, std::string("sec\0ond", 7));
  EXPECT_EQ(slurp(p), std::string("sec\0ond", 7));
  write_file_atomic(p, "");
  EXPECT_EQ(slurp(p), "");
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(AtomicFile, FailureNamesPathAndReason) {
  TempDir d;
  const auto p = d / "missing_dir/a.txt";
  const std::string msg = error_of([&] { write_file_atomic(p, "x"); });
  EXPECT_NE(msg.find("missing_dir"), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
  EXPECT_FALSE(has_temp_files(d.path()));
}
