#include "io/json_io.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace shz::io {

void write_json_atomic(const std::string& path, const nlohmann::json& j) {
  std::string text;
  try {
    // error_handler::replace: a stray invalid UTF-8 byte in a string (from a
    // file name, say) must not cost the whole results file.
    text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot serialize JSON for '" + path + "': " + e.what());
  }
  text += '\n';
  write_file_atomic(path, text);
}

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "': " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot parse JSON '" + path + "': " + e.what());
  }
}

void deep_merge(nlohmann::json& target, const nlohmann::json& patch) {
  if (!patch.is_object() || !target.is_object()) {
    target = patch;
    return;
  }
  for (auto it = patch.begin(); it != patch.end(); ++it) deep_merge(target[it.key()], it.value());
}

nlohmann::json merge_into_results(const std::string& path, const nlohmann::json& patch) {
  nlohmann::json j = nlohmann::json::object();
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    j = read_json(path);
    if (!j.is_object())
      throw std::runtime_error("'" + path + "' does not hold a JSON object; refusing to merge");
  }
  deep_merge(j, patch);
  write_json_atomic(path, j);
  return j;
}

}  // namespace shz::io
