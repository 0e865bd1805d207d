#include "io/config_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>

namespace shz::io::text {

std::string one_line(std::string_view text, std::size_t max_shown) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    // Cut at a character boundary, not inside a UTF-8 sequence.
    if (i >= max_shown && (c & 0xC0) != 0x80) {
      out += "...";
      break;
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string quoted(std::string_view text) {
  // Appended piecewise: "'" + s + "'" trips a false -Wrestrict in GCC 12 at -O3.
  std::string out(1, '\'');
  out += one_line(text);
  out += '\'';
  return out;
}

std::string format_double(double v) {
  char buf[64];
  auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  std::string s(buf, ec == std::errc() ? end : buf);
  // Fixed notation without a point would read back as a TOML integer, which
  // overflows int64 for large values and turns -0.0 into +0.0.
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

namespace {
std::string_view leaf(std::string_view key) {
  const auto dot = key.rfind('.');
  return dot == std::string_view::npos ? key : key.substr(dot + 1);
}
}  // namespace

std::string nearest(std::string_view wrong, const std::vector<std::string>& candidates) {
  // Very long input is not a typo; skip the quadratic distance.
  if (wrong.size() > 200) return {};
  std::string best;
  std::size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(wrong, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  const std::size_t limit = std::max<std::size_t>(2, wrong.size() / 3);
  if (best_d <= limit) return best;
  // A right key name in the wrong place (e.g. 'outer_radius' at the top level
  // or under [run]) is far from the full dotted key but still worth naming.
  const std::string_view wleaf = leaf(wrong);
  best.clear();
  best_d = std::string::npos;
  for (const auto& c : candidates) {
    const std::size_t d = edit_distance(wleaf, leaf(c));
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best_d <= std::min<std::size_t>(2, wleaf.size() / 3) ? best : std::string{};
}

}  // namespace shz::io::text
