#pragma once
// Range and consistency rules on a merged config. Kept apart from parsing:
// the rules see the final values (file + --set), and cross-key rules such as
// split_radius < outer_radius only make sense after the merge.
#include <map>
#include <string>

#include "io/sim_config.hpp"

namespace shz::io::detail {

// Where a key's value came from, for messages.
struct Origin {
  std::string where;     // "configs/paper.toml:12" or "configs/paper.toml: --set 'k=v'"
  std::string shown;     // the value as written: "'2.5 mm'", "0.4"
  bool keyword = false;  // the user wrote the key's keyword ("auto", "none")
};
using Origins = std::map<std::string, Origin>;

// Throws ConfigError for the first rule broken. Keys without an origin hold
// defaults; they are blamed only when the conflicting key is a default too.
void validate(const SimConfig& c, const Origins& origins, const std::string& source);

}  // namespace shz::io::detail
