// The one CSV format (core/csv.hpp): NaN of either sign as "nan" (never
// glibc's "-nan"), the infinities as "inf" and "-inf", negative zero as "-0",
// finite numbers byte for byte as the committed results have them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/csv.hpp"

namespace shz::csv {
namespace {

TEST(CsvNumber, NonFiniteAndNegativeZeroAsDocumented) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const Digits d : {Digits::Ten, Digits::Exact}) {
    EXPECT_EQ(number(nan, d), "nan");
    EXPECT_EQ(number(-nan, d), "nan");
    EXPECT_EQ(number(std::copysign(nan, -1.0), d), "nan");
    EXPECT_EQ(number(inf, d), "inf");
    EXPECT_EQ(number(-inf, d), "-inf");
    EXPECT_EQ(number(-0.0, d), "-0");
    EXPECT_EQ(number(0.0, d), "0");
  }
}

TEST(CsvNumber, FiniteNumbersInTheirPrecision) {
  // Ten digits, as printf's %.10g: fields, profiles, time series.
  EXPECT_EQ(number(0.1 + 0.2), "0.3");
  EXPECT_EQ(number(1.0 / 3.0), "0.3333333333");
  EXPECT_EQ(number(-2e-12), "-2e-12");
  EXPECT_EQ(number(123456789012.0), "1.23456789e+11");
  EXPECT_EQ(number(40.0), "40");
  // Exact, the shortest text that reads back to the same double: study tables.
  EXPECT_EQ(number(0.1 + 0.2, Digits::Exact), "0.30000000000000004");
  EXPECT_EQ(number(0.5, Digits::Exact), "0.5");
  EXPECT_EQ(number(1.0, Digits::Exact), "1");
  EXPECT_EQ(number(-2.7207170737555725e-06, Digits::Exact), "-2.7207170737555725e-06");
  EXPECT_EQ(number(1e21, Digits::Exact), "1e+21");
}

TEST(CsvTable, CellsCommasRowsAndQuotedFields) {
  Table t;
  t.row({"a", "b,c", "d"});
  t.num(1.5).integer(-3).field("say \"hi\"").end_row();
  t.field("").num(std::nan("")).end_row();
  EXPECT_EQ(t.text(), "a,\"b,c\",d\n1.5,-3,\"say \"\"hi\"\"\"\n,nan\n");
  Table e(Digits::Exact);
  e.num(0.1 + 0.2).field("x\ny").end_row();
  EXPECT_EQ(e.take(), "0.30000000000000004,\"x\ny\"\n");
}

}  // namespace
}  // namespace shz::csv
