// Compiled (not run) in the clang fuzz build: fails the build if toml++ or
// nlohmann::json stop compiling with clang, before anything subtler is fuzzed.
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace {
[[maybe_unused]] int use_both() {
  const toml::table t = toml::parse("a = 1");
  const nlohmann::json j = {{"a", t["a"].value_or(0)}};
  return j["a"].get<int>();
}
}  // namespace
