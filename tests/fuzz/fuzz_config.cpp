// libFuzzer target for the config layer. Any input must either load or throw
// ConfigError; any other exception, a crash or a sanitizer report is a bug.
// A config that loads must also survive the resolved-TOML round trip exactly,
// since resume compares configs through it.
//
// Lines starting with "#set " are used as --set overrides (they are TOML
// comments, so the rest of the input still parses as the file).
#include <cstdint>
#include <cstdlib>
#include <cstdio>
#include <string>
#include <vector>

#include "io/config_loader.hpp"
#include "io/units.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  std::vector<std::string> overrides;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    if (text.compare(begin, 5, "#set ") == 0) overrides.push_back(text.substr(begin + 5, end - begin - 5));
    begin = end + 1;
  }

  // The unit parser on its own, on the first line.
  try {
    shz::io::units::parse_as(text.substr(0, text.find('\n')), shz::io::units::Dimension::Length);
  } catch (const shz::io::units::UnitError&) {
  }

  shz::SimConfig config;
  try {
    config = shz::io::load_config_string(text, "fuzz.toml", overrides);
  } catch (const shz::io::ConfigError&) {
    return 0;
  }
  // Not inside the try: the resolved text of a valid config must load.
  const std::string resolved = shz::io::resolved_config_toml(config);
  const shz::SimConfig back = shz::io::load_config_string(resolved, "fuzz.toml");
  if (!shz::io::config_differences(config, back).empty() || shz::io::resolved_config_toml(back) != resolved) {
    std::fprintf(stderr, "resolved config does not round-trip:\n%s\n", resolved.c_str());
    std::abort();
  }
  return 0;
}
