#pragma once
// The list of every config key: its TOML name, what values it takes and where
// it lives in SimConfig. Loader, writer, differ and key listing all walk this
// one list, so a key added here is parsed, written back and compared without
// further code (docs/config.md is checked against it by a test).
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/sim_config.hpp"
#include "io/units.hpp"

namespace shz::io::schema {

enum class Kind {
  Number,   // double (or optional<double>): TOML number or unit string
  Integer,  // integral member: TOML integer
  Choice,   // enum member: one of a fixed set of strings
  Window,   // pair of doubles written as a two-element array
};

struct Field {
  std::string key;  // dotted: "cell.outer_radius", "species.A.diameter"
  Kind kind = Kind::Number;
  units::Dimension dimension = units::Dimension::None;  // Number: unit strings accepted
  // Number/Integer: a string standing for "automatic"/"unset" ("auto",
  // "none"); empty when the key has none. The accessors map it to nullopt.
  std::string keyword;
  std::string unit;  // unit of the stored value, for comments and messages ("m", "deg", "rad")
  std::vector<std::string> choices;         // Choice: accepted strings, by enum index
  std::int64_t int_min = 0, int_max = 0;    // Integer: what the member type can hold

  std::function<std::optional<double>(const SimConfig&)> get_number;
  std::function<void(SimConfig&, std::optional<double>)> set_number;
  std::function<std::optional<std::int64_t>(const SimConfig&)> get_integer;
  std::function<void(SimConfig&, std::optional<std::int64_t>)> set_integer;
  std::function<int(const SimConfig&)> get_choice;
  std::function<void(SimConfig&, int)> set_choice;
  std::function<std::array<double, 2>(const SimConfig&)> get_window;
  std::function<void(SimConfig&, std::array<double, 2>)> set_window;

  std::string section() const { return key.substr(0, key.rfind('.')); }
  std::string name() const { return key.substr(key.rfind('.') + 1); }
};

// In documentation order; sections appear contiguously.
const std::vector<Field>& fields();
const Field* find(std::string_view key);
// Section names ("cell", "species", "species.A", ...): a TOML table at one of
// these paths is walked into; anything else that is not a key is unknown.
bool is_section(std::string_view path);

// The value of a key as TOML text: a number, a quoted keyword or choice, or
// an array. Exact (shortest round-trip doubles), so equal text = equal value.
std::string value_text(const Field& f, const SimConfig& c);

// Paper defaults (struct initialisers + SPEC Table 2 species).
SimConfig defaults();

}  // namespace shz::io::schema
