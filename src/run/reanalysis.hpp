#pragma once
// `shearzone analyze DIR`: the coarse-grained fields and fits again from the
// samples a run stored (samples/*.h5), optionally under other analysis.*
// settings. With the run's own settings it reproduces the on-the-fly results.
#include <string>
#include <vector>

namespace shz::run {

struct Reanalysis {
  long samples = 0;             // stored samples inside the window
  bool blocks_dropped = false;  // the run's block errors were removed
};

// Rewrites fields.csv, fields.h5, profile.csv and results.json of the
// finished run in `dir`. Throws std::invalid_argument for a directory or
// --set it cannot analyse.
Reanalysis reanalyze_run(const std::string& dir, const std::vector<std::string>& sets);

}  // namespace shz::run
