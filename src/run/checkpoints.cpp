#include "run/checkpoints.hpp"

#include <algorithm>
#include <cstdio>

#include "io/config_loader.hpp"

namespace shz::run {

namespace fs = std::filesystem;

std::vector<fs::path> checkpoint_files(const std::string& dir) {
  std::vector<fs::path> v;
  std::error_code ec;
  for (fs::directory_iterator it(fs::path(dir) / "checkpoints", ec), end; !ec && it != end; it.increment(ec)) {
    const std::string n = it->path().filename().string();
    if (n.rfind("ckpt_", 0) == 0 && it->path().extension() == ".h5") v.push_back(it->path());
  }
  std::sort(v.begin(), v.end());
  return v;
}

std::string checkpoint_name(long step) {
  char name[64];
  std::snprintf(name, sizeof name, "checkpoints/ckpt_%012ld.h5", step);
  return name;
}

namespace {

// c with the keys reset that cannot have changed the saved state.
SimConfig state_keys(const SimConfig& c, SavedState what) {
  SimConfig k = c;
  const SimConfig d = io::default_sim_config();
  k.run.lambda_end = d.run.lambda_end;
  k.run.threads = d.run.threads;
  k.checkpoint = d.checkpoint;
  k.output.vtu_pieces_from = d.output.vtu_pieces_from;  // a file layout, not the state (docs/mpi.md)
  if (what == SavedState::Bed) {
    k.output = d.output;
    k.analysis = d.analysis;
  }
  return k;
}

}  // namespace

std::string state_hash(const SimConfig& c, SavedState what) { return io::config_hash(state_keys(c, what)); }

std::vector<std::string> state_differences(const SimConfig& a, const SimConfig& b, SavedState what) {
  return io::config_differences(state_keys(a, what), state_keys(b, what));
}

std::string stored_config_mismatch(const std::string& stored_toml, const std::string& source, const SimConfig& c,
                                   SavedState what) {
  SimConfig stored;
  try {
    stored = io::load_config_string(stored_toml, source);
  } catch (const io::ConfigError& e) {
    return std::string(" that this build cannot read (") + e.what() + ")";
  }
  const std::vector<std::string> diff = state_differences(stored, c, what);
  if (diff.empty()) return "";
  std::string keys;
  for (std::size_t k = 0; k < diff.size() && k < 5; ++k) keys += (k ? ", " : "") + diff[k];
  if (diff.size() > 5) keys += ", ...";
  return " (differs in " + keys + ")";
}

}  // namespace shz::run
