#pragma once
// A shear-cell run from config to results: preparation (insert, settle,
// glue), shearing, outputs, checkpoints and resume. The phases are a state
// machine over integer step counts, so a resumed run fires every output at the
// same step as an uninterrupted one.
#include <memory>
#include <string>
#include <vector>

#include "io/sim_config.hpp"

namespace shz::run {

struct RunRequest {
  std::string out_dir;
  int threads = 0;              // 0 = config's run.threads, then OpenMP default
  bool force = false;
  bool quiet = false;           // no live progress line
};

// Exit codes shared by run/resume.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInterrupted = 130;

// Starts a fresh run of `config` in req.out_dir.
int run_simulation(const SimConfig& config, const RunRequest& req);
// Continues the run in `dir` from its newest valid checkpoint.
int resume_simulation(const std::string& dir, const std::vector<std::string>& overrides, const RunRequest& req);

// Keys that may differ between a run and its resume without changing the
// trajectory up to the checkpoint.
const std::vector<std::string>& resume_safe_keys();

}  // namespace shz::run
