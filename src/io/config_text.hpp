#pragma once
// Small text helpers shared by the config layer: how values appear in error
// messages and in the resolved TOML. Kept apart so that messages look the same
// whether they come from the unit parser, the loader or the validator.
#include <string>
#include <string_view>
#include <vector>

namespace shz::io::text {

// Control characters escaped and long values cut, so that an error message
// stays on one line whatever the input was.
std::string one_line(std::string_view text, std::size_t max_shown = 80);
// one_line() in single quotes: how a string value appears in a message.
std::string quoted(std::string_view text);

// Shortest decimal form that reads back to the same double (std::to_chars),
// always with a '.' or an exponent so TOML reads it as a float: "0.075",
// "80.0", "4.1e-06". Never used on non-finite values (validation rejects them).
std::string format_double(double v);

// Levenshtein distance; used to suggest the nearest valid key or choice.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `wrong`, or "" when none is close enough to be a
// plausible typo (a suggestion far off is worse than none).
std::string nearest(std::string_view wrong, const std::vector<std::string>& candidates);

}  // namespace shz::io::text
