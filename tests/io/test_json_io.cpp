// JSON files: write, read, and merge into results.json.
#include <gtest/gtest.h>

#include <string>

#include "io/json_io.hpp"
#include "io_fixtures.hpp"

using namespace shz;
using namespace shz::io;
using namespace shz::iotest;

TEST(JsonIo, WriteReadAndMergeIntoResults) {
  TempDir d;
  const auto p = d / "results.json";
  write_json_atomic(p, {{"a", {{"x", 1}, {"y", 2}}}, {"b", {1, 2}}});
  EXPECT_EQ(slurp(p).substr(0, 9), "{\n  \"a\": ");
  EXPECT_EQ(slurp(p).back(), '\n');
  const auto merged = merge_into_results(
      p, {{"a", {{"y", 3}, {"z", {{"deep", true}}}}}, {"b", {5}}, {"c", nullptr}});
  const auto back = read_json(p);
  EXPECT_EQ(back, merged);
  EXPECT_EQ(back["a"]["x"], 1);
  EXPECT_EQ(back["a"]["y"], 3);
  EXPECT_EQ(back["a"]["z"]["deep"], true);
  EXPECT_EQ(back["b"], nlohmann::json({5}));
  ASSERT_TRUE(back.contains("c"));
  EXPECT_TRUE(back["c"].is_null());
  // Into a missing file: the patch becomes the file.
  EXPECT_EQ(merge_into_results(d / "new.json", {{"k", 1}}), nlohmann::json({{"k", 1}}));
  EXPECT_EQ(read_json(d / "new.json")["k"], 1);
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(JsonIo, ErrorsNameThePath) {
  TempDir d;
  spit(d / "bad.json", "{\"a\": ");
  std::string msg = error_of([&] { read_json(d / "bad.json"); });
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  msg = error_of([&] { merge_into_results(d / "bad.json", {{"a", 1}}); });
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_EQ(slurp(d / "bad.json"), "{\"a\": ");  // a damaged file is not overwritten
  msg = error_of([&] { read_json(d / "absent.json"); });
  EXPECT_NE(msg.find("absent.json"), std::string::npos) << msg;
  spit(d / "arr.json", "[1]");
  EXPECT_THROW(merge_into_results(d / "arr.json", {{"a", 1}}), std::runtime_error);
}
