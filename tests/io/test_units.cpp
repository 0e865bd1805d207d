// Unit strings -> SI: exact values for decimal prefixes (the written decimal
// number is shifted, never multiplied by an inexact 1e-3), and errors that
// name the text and the dimension.
#include <gtest/gtest.h>

#include <cmath>

#include "core/constants.hpp"
#include "io/units.hpp"

namespace u = shz::io::units;
using u::Dimension;

namespace {

double si(const char* text, Dimension d) { return u::parse_as(text, d); }

std::string error_of(const char* text, Dimension d) {
  try {
    u::parse_as(text, d);
  } catch (const u::UnitError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Units, LengthsAreExact) {
  EXPECT_EQ(si("2.5 mm", Dimension::Length), 0.0025);
  EXPECT_EQ(si("2.5mm", Dimension::Length), 0.0025);
  EXPECT_EQ(si("47.6 mm", Dimension::Length), 0.0476);
  EXPECT_EQ(si("75 mm", Dimension::Length), 0.075);
  EXPECT_EQ(si("1.25 mm", Dimension::Length), 0.00125);
  EXPECT_EQ(si("3.0 mm", Dimension::Length), 0.003);
  EXPECT_EQ(si("7.5 cm", Dimension::Length), 0.075);
  EXPECT_EQ(si("0.075 m", Dimension::Length), 0.075);
  EXPECT_EQ(si("250 um", Dimension::Length), 0.00025);
  EXPECT_EQ(si("250 \u00b5m", Dimension::Length), 0.00025);
  EXPECT_EQ(si("2.5e-3 m", Dimension::Length), 0.0025);
  EXPECT_EQ(si("2.5E1 mm", Dimension::Length), 0.025);
  EXPECT_EQ(si("-3 mm", Dimension::Length), -0.003);
  EXPECT_EQ(si("+3 mm", Dimension::Length), 0.003);
  EXPECT_EQ(si(".5 mm", Dimension::Length), 0.0005);
  EXPECT_EQ(si("5. mm", Dimension::Length), 0.005);
  EXPECT_EQ(si("  2.5   mm  ", Dimension::Length), 0.0025);
}

TEST(Units, PressuresAreExact) {
  EXPECT_EQ(si("50 kPa", Dimension::Pressure), 50000.0);
  EXPECT_EQ(si("5000 kPa", Dimension::Pressure), 5e6);
  EXPECT_EQ(si("5e3 kPa", Dimension::Pressure), 5e6);
  EXPECT_EQ(si("5 MPa", Dimension::Pressure), 5e6);
  EXPECT_EQ(si("0.3 GPa", Dimension::Pressure), 3e8);
  EXPECT_EQ(si("12 Pa", Dimension::Pressure), 12.0);
}

TEST(Units, TimesAreExact) {
  EXPECT_EQ(si("4.1e-6 s", Dimension::Time), 4.1e-6);
  EXPECT_EQ(si("4.1 us", Dimension::Time), 4.1e-6);
  EXPECT_EQ(si("4.1 \u00b5s", Dimension::Time), 4.1e-6);
  EXPECT_EQ(si("0.2 ms", Dimension::Time), 2e-4);
  EXPECT_EQ(si("600 s", Dimension::Time), 600.0);
  EXPECT_EQ(si("10 min", Dimension::Time), 600.0);
  EXPECT_EQ(si("1.5 h", Dimension::Time), 5400.0);
}

TEST(Units, OtherDimensions) {
  EXPECT_EQ(si("0.52 rad/s", Dimension::AngularVelocity), 0.52);
  EXPECT_EQ(si("60 rpm", Dimension::AngularVelocity), 60 * (2.0 * shz::kPi / 60.0));
  EXPECT_DOUBLE_EQ(si("60 rpm", Dimension::AngularVelocity), 2.0 * shz::kPi);
  EXPECT_EQ(si("1017 kg/m^3", Dimension::Density), 1017.0);
  EXPECT_EQ(si("1017 kg/m3", Dimension::Density), 1017.0);
  EXPECT_EQ(si("1.017 g/cm^3", Dimension::Density), 1017.0);
  EXPECT_EQ(si("9.81 m/s^2", Dimension::Acceleration), 9.81);
  EXPECT_EQ(si("0.0248 m/s", Dimension::Velocity), 0.0248);
  EXPECT_EQ(si("24.8 mm/s", Dimension::Velocity), 0.0248);
}

TEST(Units, PlainNumberIsSiForAnyDimension) {
  EXPECT_EQ(si("0.075", Dimension::Length), 0.075);
  EXPECT_EQ(si("0.5", Dimension::None), 0.5);
  const auto q = u::parse("42");
  EXPECT_EQ(q.value, 42.0);
  EXPECT_EQ(q.dimension, Dimension::None);
}

TEST(Units, ParseReportsTheDimension) {
  EXPECT_EQ(u::parse("50 kPa").dimension, Dimension::Pressure);
  EXPECT_EQ(u::parse("2 mm").dimension, Dimension::Length);
  EXPECT_EQ(u::parse("3 rpm").dimension, Dimension::AngularVelocity);
}

TEST(Units, WrongDimensionNamesBoth) {
  EXPECT_EQ(error_of("50 kPa", Dimension::Length), "'50 kPa' is a pressure, expected a length");
  EXPECT_EQ(error_of("2 mm", Dimension::Time), "'2 mm' is a length, expected a time");
  EXPECT_EQ(error_of("2 mm", Dimension::None), "'2 mm' is a length, expected a plain number");
}

TEST(Units, MalformedInputIsAnError) {
  for (const char* bad : {"", "   ", "mm", "abc", "2.5 furlong", "2.5 MM", "5e kPa", "1.2.3 mm", "--2 mm", "2,5 mm",
                          "0x10 mm", "inf mm", "nan", "1e999 m", "1e-999 m", "1e99999999999999999999999 m"}) {
    EXPECT_THROW(u::parse_as(bad, Dimension::Length), u::UnitError) << bad;
  }
  EXPECT_NE(error_of("2.5 furlong", Dimension::Length).find("unknown unit 'furlong'"), std::string::npos);
  // The accepted units are listed for the dimension being asked for.
  EXPECT_NE(error_of("2.5 furlong", Dimension::Length).find("mm"), std::string::npos);
}

TEST(Units, MessagesStayOnOneLine) {
  const std::string e = error_of("2\n mm", Dimension::Length);
  EXPECT_FALSE(e.empty());
  EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(Units, SiUnitNames) {
  EXPECT_EQ(u::si_unit(Dimension::Length), "m");
  EXPECT_EQ(u::si_unit(Dimension::Pressure), "Pa");
  EXPECT_EQ(u::si_unit(Dimension::Density), "kg/m^3");
  EXPECT_EQ(u::si_unit(Dimension::None), "");
}
