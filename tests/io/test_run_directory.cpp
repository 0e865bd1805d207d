// The run directory guard: fresh directories, no overwrite without --force,
// and --force removing only shearzone's own outputs.
#include <gtest/gtest.h>

#include <string>

#include "io/run_directory.hpp"
#include "io_fixtures.hpp"

using namespace shz;
using namespace shz::io;
using namespace shz::iotest;

TEST(RunDirectory, CreatesFreshDirectoryAndResolvesPaths) {
  TempDir d;
  const auto dir = d / "runs/one";
  auto rd = RunDirectory::create(dir, false);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_EQ(rd.path("results.json"), dir + "/results.json");
  rd.ensure_subdir("snapshots");
  EXPECT_TRUE(fs::is_directory(dir + "/snapshots"));
  // An empty directory, or one without a run's markers, is fine to reuse.
  EXPECT_NO_THROW(RunDirectory::create(dir, false));
}

TEST(RunDirectory, RefusesExistingRunWithoutForce) {
  for (const char* marker : {"results.json", "config.toml", "checkpoints"}) {
    TempDir d;
    const auto dir = d / "run";
    fs::create_directories(dir);
    if (std::string(marker) == "checkpoints") fs::create_directories(dir + "/checkpoints");
    else spit(dir + "/" + marker, "x");
    const std::string msg = error_of([&] { RunDirectory::create(dir, false); });
    EXPECT_EQ(msg, "run directory '" + dir + "' already exists (use --force to overwrite)")
        << marker;
    EXPECT_TRUE(fs::exists(dir + "/" + marker));
  }
}

TEST(RunDirectory, ForceRemovesOnlyOwnOutputs) {
  TempDir d;
  const auto dir = d / "run";
  const auto outside = d / "user_data";
  fs::create_directories(dir + "/snapshots");
  fs::create_directories(dir + "/checkpoints");
  fs::create_directories(dir + "/figures");
  fs::create_directories(dir + "/my_scripts");
  fs::create_directories(outside);
  for (const char* f : {"config.toml", "log.txt", "timeseries.csv", "results.json",
                        "snapshots.pvd", "fields.h5", "fields.json", "profile.csv",
                        "snapshots/snap_000000.vtu", "checkpoints/ckpt_1.h5", "figures/w.png",
                        "notes.txt", "my_scripts/plot.py", "results.json.bak", "myfields.h5"})
    spit(dir + "/" + f, "x");
  spit(outside + "/precious.dat", "keep me");
  // A user's symlink named like an output is removed as a link, never followed.
  fs::remove_all(dir + "/figures");
  fs::create_directory_symlink(outside, dir + "/figures");

  RunDirectory::create(dir, true);
  for (const char* gone : {"config.toml", "log.txt", "timeseries.csv", "results.json",
                           "snapshots.pvd", "fields.h5", "fields.json", "profile.csv",
                           "snapshots", "checkpoints", "figures"})
    EXPECT_FALSE(fs::exists(fs::symlink_status(dir + "/" + gone))) << gone;
  for (const char* kept : {"notes.txt", "my_scripts/plot.py", "results.json.bak", "myfields.h5"})
    EXPECT_TRUE(fs::exists(dir + "/" + kept)) << kept;
  EXPECT_EQ(slurp(outside + "/precious.dat"), "keep me");
}

TEST(RunDirectory, RefusesFileInPlaceOfDirectory) {
  TempDir d;
  spit(d / "file", "x");
  EXPECT_THROW(RunDirectory::create(d / "file", true), std::runtime_error);
  EXPECT_THROW(RunDirectory::open(d / "file"), std::runtime_error);
}

TEST(RunDirectory, OpenRequiresExistingDirectory) {
  TempDir d;
  const std::string msg = error_of([&] { RunDirectory::open(d / "nope"); });
  EXPECT_NE(msg.find("nope"), std::string::npos);
  EXPECT_NO_THROW(RunDirectory::open(d / ""));
}

TEST(RunDirectory, LogAppendsTimestampedLines) {
  TempDir d;
  auto rd = RunDirectory::create(d / "run", false);
  rd.log("hello");
  RunDirectory::open(d / "run").log("world");
  const std::string s = slurp(d / "run/log.txt");
  std::istringstream in(s);
  std::string l1, l2, l3;
  ASSERT_TRUE(std::getline(in, l1));
  ASSERT_TRUE(std::getline(in, l2));
  EXPECT_FALSE(std::getline(in, l3));
  // "YYYY-MM-DDTHH:MM:SS.mmm hello"
  ASSERT_EQ(l1.size(), 23u + 1 + 5);
  EXPECT_EQ(l1[4], '-');
  EXPECT_EQ(l1[10], 'T');
  EXPECT_EQ(l1[19], '.');
  EXPECT_EQ(l1.substr(24), "hello");
  EXPECT_EQ(l2.substr(24), "world");
}
