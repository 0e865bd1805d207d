#pragma once
// Unit strings in configs ("2.5 mm", "5e3 kPa", "0.52 rad/s"): parsed once at
// load time into SI doubles, so no other layer ever sees a unit.
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace shz::io::units {

enum class Dimension { None, Length, Pressure, Time, Velocity, AngularVelocity, Density, Acceleration };

// "a length", "a pressure", ...; "a plain number" for None. Used in messages.
std::string dimension_name(Dimension d);
// The SI unit a value of this dimension is stored in ("m", "Pa", ...; "" for None).
std::string si_unit(Dimension d);
// Unit strings accepted for a dimension, in the order they are documented.
std::vector<std::string> unit_names(Dimension d);

struct UnitError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Quantity {
  double value;         // SI
  Dimension dimension;  // None when the text had no unit
};

// "<number>[ ]<unit>" -> SI. A missing unit gives Dimension::None and the
// number as written. Decimal prefixes shift the decimal exponent of the
// written number before it is converted, so "47.6 mm" gives exactly the
// double nearest to 0.0476. Throws UnitError for a malformed number, an
// unknown unit or a value that is not finite in double precision.
Quantity parse(std::string_view text);

// parse() plus a dimension check: a unitless number is taken as SI; a unit of
// another dimension throws "'50 kPa' is a pressure, expected a length".
double parse_as(std::string_view text, Dimension expected);

}  // namespace shz::io::units
