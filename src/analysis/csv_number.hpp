#pragma once
// Number formatting shared by the analysis CSV writers: 10 significant digits
// (the fields are averages; more digits would only be noise), and NaN / inf
// spelled the way Python's float() and numpy read them back, without glibc's
// "-nan".
#include <cmath>
#include <cstdio>
#include <string>

namespace shz {

inline void append_csv_number(std::string& s, double x) {
  if (std::isnan(x)) { s += "nan"; return; }
  if (std::isinf(x)) { s += x > 0 ? "inf" : "-inf"; return; }
  char b[32];
  std::snprintf(b, sizeof b, "%.10g", x);
  s += b;
}

}  // namespace shz
