#pragma once
// The one way shearzone writes CSV: a table built cell by cell, numbers in
// one of two precisions, NaN and the infinities spelled as Python's float()
// and numpy read them back ("nan", "inf", "-inf", never glibc's "-nan"), text
// fields quoted only where they hold a comma, a quote or a line break.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace shz::csv {

enum class Digits {
  Ten,    // %.10g: fields, profiles, time series (averages: more digits would be noise)
  Exact,  // the shortest text that reads back to the same double: the study tables
};

// NaN of either sign as "nan", the infinities as "inf" and "-inf"; a finite
// number in the given precision, negative zero as "-0".
inline void append_number(std::string& s, double x, Digits d = Digits::Ten) {
  if (std::isnan(x)) {
    s += "nan";
    return;
  }
  if (std::isinf(x)) {
    s += x > 0 ? "inf" : "-inf";
    return;
  }
  char b[40];
  if (d == Digits::Ten) {
    const int n = std::snprintf(b, sizeof b, "%.10g", x);
    s.append(b, static_cast<std::size_t>(n));
  } else {
    const auto r = std::to_chars(b, b + sizeof b, x);
    s.append(b, r.ptr);
  }
}

inline std::string number(double x, Digits d = Digits::Ten) {
  std::string s;
  append_number(s, x, d);
  return s;
}

// A text field as is, or in double quotes (inner quotes doubled) where it
// holds a comma, a quote or a line break.
inline void append_field(std::string& s, std::string_view f) {
  if (f.find_first_of(",\"\n\r") == std::string_view::npos) {
    s += f;
    return;
  }
  s += '"';
  for (char c : f) {
    if (c == '"') s += '"';
    s += c;
  }
  s += '"';
}

// A table in memory: cells of a row are separated by commas, end_row()
// ends the line. Every CSV file of a run or a study is written from one.
class Table {
 public:
  explicit Table(Digits d = Digits::Ten) : digits_(d) {}

  Table& num(double x) {
    next();
    append_number(text_, x, digits_);
    return *this;
  }
  Table& integer(long long v) {
    next();
    text_ += std::to_string(v);
    return *this;
  }
  Table& field(std::string_view f) {
    next();
    append_field(text_, f);
    return *this;
  }
  Table& fields(const std::vector<std::string>& fs) {
    for (const auto& f : fs) field(f);
    return *this;
  }
  Table& end_row() {
    text_ += '\n';
    open_ = false;
    return *this;
  }
  // A whole row of text fields (a header).
  Table& row(std::initializer_list<std::string_view> fs) {
    for (auto f : fs) field(f);
    return end_row();
  }

  void reserve(std::size_t n) { text_.reserve(n); }
  const std::string& text() const { return text_; }
  std::string take() {
    open_ = false;
    return std::move(text_);
  }

 private:
  void next() {
    if (open_) text_ += ',';
    open_ = true;
  }
  std::string text_;
  Digits digits_;
  bool open_ = false;
};

}  // namespace shz::csv
