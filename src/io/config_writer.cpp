// SimConfig -> resolved TOML, key listing and comparison. All three go
// through schema::value_text, so "differs" means "would be written differently".
#include <string>

#include "core/hash.hpp"
#include "io/config_loader.hpp"
#include "io/config_schema.hpp"

namespace shz::io {

namespace {

void require_two_species(const SimConfig& c) {
  if (c.species.size() != 2 || c.species[0].name != "A" || c.species[1].name != "B")
    throw ConfigError("config" + (c.source.empty() ? std::string() : " from " + c.source) + " has " +
                      std::to_string(c.species.size()) + " species; expected exactly A and B");
}

}  // namespace

std::string resolved_config_toml(const SimConfig& c) {
  require_two_species(c);
  std::string out =
      "# shearzone resolved configuration: every key, values in SI units\n"
      "# (m, Pa, s, kg/m^3, rad/s, m/s^2; angles in degrees). See docs/config.md.\n";
  std::string section;
  for (const auto& f : schema::fields()) {
    if (f.section() != section) {
      section = f.section();
      out += "\n[" + section + "]\n";
    }
    out += f.name() + " = " + schema::value_text(f, c);
    if (!f.unit.empty()) out += "  # " + f.unit;
    out += "\n";
  }
  return out;
}

std::vector<std::string> config_keys() {
  std::vector<std::string> keys;
  for (const auto& f : schema::fields()) keys.push_back(f.key);
  return keys;
}

std::vector<std::string> config_differences(const SimConfig& a, const SimConfig& b) {
  require_two_species(a);
  require_two_species(b);
  std::vector<std::string> diff;
  for (const auto& f : schema::fields())
    if (schema::value_text(f, a) != schema::value_text(f, b)) diff.push_back(f.key);
  return diff;
}

std::string config_hash(const SimConfig& config) {
  SimConfig k = config;
  k.source.clear();
  const std::string t = resolved_config_toml(k);
  Fnv1a h;
  h.add(t.data(), t.size());
  return h.hex();
}

}  // namespace shz::io
