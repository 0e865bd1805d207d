// CSV tables: header, ten-digit rows, truncation after a resume point.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "io/csv_writer.hpp"
#include "io_fixtures.hpp"

using namespace shz;
using namespace shz::io;
using namespace shz::iotest;

TEST(CsvWriter, WritesHeaderAndRowsWithTenDigits) {
  TempDir d;
  const auto p = d / "ts.csv";
  {
    CsvWriter w(p, {"t", "a", "b"});
    w.row({0.1 + 0.2, 1.0 / 3.0, -2e-12});
    // Flushed per row: the content is on disk before the writer closes.
    EXPECT_EQ(slurp(p), "t,a,b\n0.3,0.3333333333,-2e-12\n");
    EXPECT_THROW(w.row({1, 2}), std::runtime_error);
  }
  EXPECT_THROW(CsvWriter(d / "no/dir.csv", {"t"}), std::runtime_error);
  EXPECT_THROW(CsvWriter(d / "x.csv", {"t", "a,b"}), std::runtime_error);
}

TEST(CsvWriter, TruncateRowsAfterResumePointThenAppend) {
  TempDir d;
  const auto p = d / "ts.csv";
  {
    CsvWriter w(p, {"t", "x"});
    for (int i = 0; i < 10; ++i) w.row({static_cast<double>(i), 10.0 * i});
  }
  // A crash mid-row leaves a torn last line.
  std::ofstream(p, std::ios::app) << "10,1";
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 4.5), 5u);
  EXPECT_EQ(slurp(p), "t,x\n0,0\n1,10\n2,20\n3,30\n4,40\n");
  {
    CsvWriter w(p, {"t", "x"}, CsvWriter::Mode::append);
    w.row({5, 50});
  }
  EXPECT_EQ(slurp(p), "t,x\n0,0\n1,10\n2,20\n3,30\n4,40\n5,50\n");
  // Boundary: a row exactly at the resume time is kept.
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 5.0), 6u);
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 4.99999999999), 6u);  // "5" was 4.99999999999 rounded
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 4.9999), 5u);
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, -1.0), 0u);
  EXPECT_EQ(slurp(p), "t,x\n");
  EXPECT_EQ(CsvWriter::truncate_rows_after(d / "missing.csv", 1.0), 0u);
  EXPECT_FALSE(fs::exists(d / "missing.csv"));
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(CsvWriter, AppendChecksHeaderAndStartsFreshWhenMissing) {
  TempDir d;
  const auto p = d / "ts.csv";
  { CsvWriter(p, {"t", "x"}, CsvWriter::Mode::append).row({1, 2}); }
  EXPECT_EQ(slurp(p), "t,x\n1,2\n");
  const std::string msg = error_of([&] { CsvWriter(p, {"t", "y"}, CsvWriter::Mode::append); });
  EXPECT_NE(msg.find("header"), std::string::npos) << msg;
  std::ofstream(p, std::ios::app) << "3,";
  EXPECT_THROW(CsvWriter(p, {"t", "x"}, CsvWriter::Mode::append), std::runtime_error);
}
