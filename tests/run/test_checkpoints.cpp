// A run's checkpoint files and the hash a saved state is checked against
// (run/checkpoints.hpp): a checkpoint survives a change of the resume-safe
// keys, a prepared bed also one of output.* and analysis.*, neither a change
// of the physics.
#include <gtest/gtest.h>

#include <fstream>

#include "../io/io_fixtures.hpp"
#include "io/config_loader.hpp"
#include "run/checkpoints.hpp"

namespace shz::run {
namespace {

using iotest::TempDir;

TEST(Checkpoints, FilesAreTheRunsCheckpointsOldestFirst) {
  TempDir d;
  EXPECT_TRUE(checkpoint_files(d.path().string()).empty());  // no checkpoints/ folder
  EXPECT_EQ(checkpoint_name(1234), "checkpoints/ckpt_000000001234.h5");
  std::filesystem::create_directories(d.path() / "checkpoints");
  for (const char* n : {"ckpt_000000000200.h5", "ckpt_000000000100.h5", "diagnostic.h5", "ckpt_000000000300.tmp"})
    std::ofstream(d / (std::string("checkpoints/") + n)) << "x";
  const auto v = checkpoint_files(d.path().string());
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].filename(), "ckpt_000000000100.h5");
  EXPECT_EQ(v[1].filename(), "ckpt_000000000200.h5");
}

TEST(Checkpoints, StateHashIgnoresOnlyWhatCannotHaveChangedTheState) {
  const SimConfig c = io::load_default_config();
  const auto with = [](const std::string& set) { return io::load_default_config({set}); };
  for (const SavedState s : {SavedState::Checkpoint, SavedState::Bed}) {
    const std::string h = state_hash(c, s);
    EXPECT_EQ(h.size(), 16u);
    EXPECT_EQ(state_hash(with("run.lambda_end=50"), s), h);
    EXPECT_EQ(state_hash(with("run.threads=3"), s), h);
    EXPECT_EQ(state_hash(with("checkpoint.keep=7"), s), h);
    EXPECT_NE(state_hash(with("sample.seed=99"), s), h);
    EXPECT_NE(state_hash(with("cell.omega=0.3"), s), h);
  }
  // Outputs and analysis act once shearing starts: a bed is the same, a
  // checkpoint taken during shearing is not.
  for (const char* set : {"output.snapshot_interval=0.5", "analysis.samples=7"}) {
    EXPECT_EQ(state_hash(with(set), SavedState::Bed), state_hash(c, SavedState::Bed)) << set;
    EXPECT_NE(state_hash(with(set), SavedState::Checkpoint), state_hash(c, SavedState::Checkpoint)) << set;
  }
}

}  // namespace
}  // namespace shz::run
