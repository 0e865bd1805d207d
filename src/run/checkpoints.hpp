#pragma once
// A run's checkpoints, checkpoints/ckpt_<step>.h5 in its directory, and the
// hash that says under which configurations a saved state is still valid.
#include <filesystem>
#include <string>
#include <vector>

#include "io/sim_config.hpp"

namespace shz::run {

// The checkpoint files of the run directory `dir`, oldest first (the names
// sort by step); none when the folder is missing or unreadable.
std::vector<std::filesystem::path> checkpoint_files(const std::string& dir);
// Where the checkpoint at `step` goes, relative to the run directory.
std::string checkpoint_name(long step);

// The resolved config's hash with the keys reset that cannot have changed
// the saved state: for a checkpoint the resume-safe keys (run.lambda_end,
// run.threads, checkpoint.*); for a prepared bed (`bench --state`) also
// output.* and analysis.*, which act only once shearing starts.
enum class SavedState { Checkpoint, Bed };
std::string state_hash(const SimConfig& c, SavedState what);
// The dotted keys in which the saved states of a and b differ (those keys
// reset alike): empty exactly when their state_hash agree.
std::vector<std::string> state_differences(const SimConfig& a, const SimConfig& b, SavedState what);
// A saved state's stored resolved config (TOML) against c, re-read with
// today's schema so that keys added since take their defaults on both
// sides: "" when they agree, else why not, to follow "... under another
// configuration": " (differs in k1, k2, ...)" (at most five keys named) or
// " that this build cannot read (...)".
std::string stored_config_mismatch(const std::string& stored_toml, const std::string& source, const SimConfig& c,
                                   SavedState what);

}  // namespace shz::run
