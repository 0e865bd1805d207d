#pragma once
// TOML config -> SimConfig (SI, validated), and back. Every key, its unit and
// range are listed in docs/config.md. All problems with the input surface as
// ConfigError with a one-line message naming the source, line, key and value.
#include <stdexcept>
#include <string>
#include <vector>

#include "io/sim_config.hpp"

namespace shz::io {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// text: TOML text; source: file name used in messages and stored in
// SimConfig::source. overrides: "section.key=value" strings (from --set),
// applied after the file; validation runs on the merged result.
SimConfig load_config_string(const std::string& text, const std::string& source,
                             const std::vector<std::string>& overrides = {});
SimConfig load_config_file(const std::string& path, const std::vector<std::string>& overrides = {});
// The quick preset compiled into the binary (configs/quick.toml); source = "<quick preset>".
SimConfig load_default_config(const std::vector<std::string>& overrides = {});

// The paper defaults that apply to every key a file leaves out (source = "").
SimConfig default_sim_config();

// Every key with a plain SI value (keywords like "auto" stay keywords), in the
// order of docs/config.md. Loading it gives back an identical SimConfig, and
// writing that again gives identical text. Throws ConfigError if the config
// does not hold exactly the two species A and B.
std::string resolved_config_toml(const SimConfig& config);

// FNV-1a (16 hex digits) of resolved_config_toml with `source` ignored: two
// configs hash alike exactly when every key has the same value. Callers reset
// the keys that do not matter to them first (e.g. run.threads for a resume).
std::string config_hash(const SimConfig& config);

// Every valid dotted key ("cell.outer_radius", "species.A.diameter", ...).
std::vector<std::string> config_keys();

// Dotted keys whose values differ (exact comparison; `source` is ignored).
// Used to refuse a resume under a changed config.
std::vector<std::string> config_differences(const SimConfig& a, const SimConfig& b);

}  // namespace shz::io
