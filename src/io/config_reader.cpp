#include "io/config_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/config_text.hpp"

namespace shz::io::reader {

std::string read_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw ConfigError(path + ": is a directory, expected a TOML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what + ": " + std::strerror(errno));
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) throw ConfigError(path + ": cannot read " + what);
  return buf.str();
}

toml::table parse(const std::string& text, const std::string& source) {
  try {
    return toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw ConfigError(source + ":" + std::to_string(b.line) + ":" + std::to_string(b.column) +
                      ": TOML syntax error: " + text::one_line(e.description(), 1000));
  }
}

std::string where(const std::string& source, const toml::source_position& pos) {
  return pos.line > 0 ? source + ":" + std::to_string(pos.line) : source;
}

void fail(const std::string& where, const std::string& key, const std::string& problem) {
  throw ConfigError(where + ": " + key + ": " + problem);
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a float";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time of day";
    case toml::node_type::date_time: return "a date-time";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a value";
  }
}

std::string shown(const toml::node& n) {
  if (const auto* s = n.as_string()) return text::quoted(s->get());
  if (const auto* i = n.as_integer()) return std::to_string(i->get());
  if (const auto* d = n.as_floating_point()) return text::format_double(d->get());
  if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
  std::ostringstream os;
  n.visit([&](const auto& x) { os << x; });
  return text::one_line(os.str());
}

void fail_type(const std::string& where, const std::string& key, const toml::node& n, const std::string& expected) {
  fail(where, key, shown(n) + " is " + type_name(n) + ", expected " + expected);
}

std::string unknown_key_message(const std::string& key, const std::vector<std::string>& valid, const std::string& see) {
  std::string msg = "unknown key " + text::quoted(key);
  const std::string hint = text::nearest(key, valid);
  if (!hint.empty()) msg += " (did you mean '" + hint + "'?)";
  return msg + "; see " + see;
}

void check_keys(const toml::table& t, const std::string& source, const std::string& prefix,
                const std::vector<std::string>& allowed, const std::string& see) {
  std::vector<std::pair<toml::source_position, std::string>> unknown;
  for (auto&& [k, v] : t)
    if (std::find(allowed.begin(), allowed.end(), std::string(k.str())) == allowed.end())
      unknown.emplace_back(k.source().begin, std::string(k.str()));
  if (unknown.empty()) return;
  // toml++ tables iterate in key order; the first problem is the file's first.
  const auto first = std::min_element(unknown.begin(), unknown.end(), [](const auto& a, const auto& b) {
    return a.first.line != b.first.line ? a.first.line < b.first.line : a.first.column < b.first.column;
  });
  std::vector<std::string> full;
  for (const auto& a : allowed) full.push_back(prefix + a);
  throw ConfigError(where(source, first->first) + ": " + unknown_key_message(prefix + first->second, full, see));
}

}  // namespace shz::io::reader
