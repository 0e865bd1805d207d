#include "io/units.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "core/constants.hpp"
#include "io/config_text.hpp"

namespace shz::io::units {

namespace {

struct Unit {
  std::string_view name;
  Dimension dimension;
  int pow10;      // decimal prefix, applied exactly to the written number
  double factor;  // non-decimal part (rpm, min, h); 1 for most units
};

// Order matters only for documentation and messages: the SI unit first.
constexpr double kRpm = 2.0 * kPi / 60.0;
const Unit kUnits[] = {
    {"m", Dimension::Length, 0, 1},
    {"cm", Dimension::Length, -2, 1},
    {"mm", Dimension::Length, -3, 1},
    {"um", Dimension::Length, -6, 1},
    {"\u00b5m", Dimension::Length, -6, 1},  // micro sign
    {"\u03bcm", Dimension::Length, -6, 1},  // Greek mu
    {"Pa", Dimension::Pressure, 0, 1},
    {"kPa", Dimension::Pressure, 3, 1},
    {"MPa", Dimension::Pressure, 6, 1},
    {"GPa", Dimension::Pressure, 9, 1},
    {"s", Dimension::Time, 0, 1},
    {"ms", Dimension::Time, -3, 1},
    {"us", Dimension::Time, -6, 1},
    {"\u00b5s", Dimension::Time, -6, 1},
    {"\u03bcs", Dimension::Time, -6, 1},
    {"min", Dimension::Time, 0, 60},
    {"h", Dimension::Time, 0, 3600},
    {"m/s", Dimension::Velocity, 0, 1},
    {"cm/s", Dimension::Velocity, -2, 1},
    {"mm/s", Dimension::Velocity, -3, 1},
    {"rad/s", Dimension::AngularVelocity, 0, 1},
    {"rpm", Dimension::AngularVelocity, 0, kRpm},
    {"kg/m^3", Dimension::Density, 0, 1},
    {"kg/m3", Dimension::Density, 0, 1},
    {"g/cm^3", Dimension::Density, 3, 1},
    {"g/cm3", Dimension::Density, 3, 1},
    {"m/s^2", Dimension::Acceleration, 0, 1},
    {"m/s2", Dimension::Acceleration, 0, 1},
};

bool is_digit(char c) { return c >= '0' && c <= '9'; }
bool is_space(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

const Unit* find_unit(std::string_view name) {
  for (const auto& u : kUnits)
    if (u.name == name) return &u;
  return nullptr;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

// A decimal number split into what it says literally: sign+mantissa digits
// and the decimal exponent. Kept as text so that a prefix shift is exact.
struct Number {
  std::string mantissa;  // e.g. "-47.6"
  long long exponent = 0;
  std::size_t length = 0;  // characters consumed
};

bool scan_number(std::string_view s, Number& out) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) {
    if (s[i] == '-') out.mantissa += '-';
    ++i;
  }
  std::size_t digits = 0;
  while (i < s.size() && is_digit(s[i])) out.mantissa += s[i++], ++digits;
  if (i < s.size() && s[i] == '.') {
    out.mantissa += s[i++];
    while (i < s.size() && is_digit(s[i])) out.mantissa += s[i++], ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    std::size_t j = i + 1;
    if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
    const std::size_t exp_begin = j;
    while (j < s.size() && is_digit(s[j])) ++j;
    if (j == exp_begin) return false;  // "5e kPa": an exponent without digits
    const char* first = s.data() + i + 1;
    if (*first == '+') ++first;
    const auto [p, ec] = std::from_chars(first, s.data() + j, out.exponent);
    // A huge exponent cannot give a finite non-zero double anyway; cap it so
    // that adding the prefix cannot overflow.
    if (ec == std::errc::result_out_of_range || out.exponent > 100000 || out.exponent < -100000)
      out.exponent = (s[i + 1] == '-') ? -100000 : 100000;
    i = j;
  }
  out.length = i;
  return true;
}

}  // namespace

std::string dimension_name(Dimension d) {
  switch (d) {
    case Dimension::None: return "a plain number";
    case Dimension::Length: return "a length";
    case Dimension::Pressure: return "a pressure";
    case Dimension::Time: return "a time";
    case Dimension::Velocity: return "a velocity";
    case Dimension::AngularVelocity: return "an angular velocity";
    case Dimension::Density: return "a density";
    case Dimension::Acceleration: return "an acceleration";
  }
  return "a quantity";
}

std::string si_unit(Dimension d) {
  for (const auto& u : kUnits)
    if (u.dimension == d) return std::string(u.name);
  return "";
}

std::vector<std::string> unit_names(Dimension d) {
  std::vector<std::string> out;
  for (const auto& u : kUnits)
    if (u.dimension == d) out.emplace_back(u.name);
  return out;
}

Quantity parse(std::string_view text) {
  const std::string_view s = trim(text);
  Number num;
  if (!scan_number(s, num))
    throw UnitError(text::quoted(text) + " is not a number with an optional unit (e.g. '2.5 mm')");
  const std::string_view unit_name = trim(s.substr(num.length));
  const Unit* unit = nullptr;
  if (!unit_name.empty()) {
    unit = find_unit(unit_name);
    if (!unit) throw UnitError(text::quoted(text) + ": unknown unit " + text::quoted(unit_name));
  }

  const long long exponent = num.exponent + (unit ? unit->pow10 : 0);
  const std::string literal = num.mantissa + "e" + std::to_string(exponent);
  double value = 0;
  const auto [p, ec] = std::from_chars(literal.data(), literal.data() + literal.size(), value);
  if (ec == std::errc::result_out_of_range || !std::isfinite(value))
    throw UnitError(text::quoted(text) + " is out of the range of double precision");
  if (ec != std::errc() || p != literal.data() + literal.size())
    throw UnitError(text::quoted(text) + " is not a number with an optional unit (e.g. '2.5 mm')");
  if (unit && unit->factor != 1) value *= unit->factor;
  if (!std::isfinite(value)) throw UnitError(text::quoted(text) + " is out of the range of double precision");
  return {value, unit ? unit->dimension : Dimension::None};
}

double parse_as(std::string_view text, Dimension expected) {
  Quantity q;
  try {
    q = parse(text);
  } catch (const UnitError& e) {
    // Name what would have been accepted: the reader is fixing this key.
    if (expected == Dimension::None) throw UnitError(std::string(e.what()) + "; expected a plain number");
    throw UnitError(std::string(e.what()) + "; " + dimension_name(expected) + " takes " +
                    join(unit_names(expected)));
  }
  if (q.dimension != Dimension::None && q.dimension != expected)
    throw UnitError(text::quoted(text) + " is " + dimension_name(q.dimension) + ", expected " +
                    dimension_name(expected));
  return q.value;
}

}  // namespace shz::io::units
