#pragma once
// What every TOML file shearzone reads shares, run configs and study files
// alike: the syntax error with its line and column, problems reported as
// "file:line: key: problem" with the value shown as written, and an unknown
// key answered with the nearest valid one.
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "io/config_loader.hpp"

namespace shz::io::reader {

// The file's text; `what` names it in messages ("config file", "study file").
std::string read_file(const std::string& path, const std::string& what);
toml::table parse(const std::string& text, const std::string& source);

// "source:line", or the source alone where the position is unknown.
std::string where(const std::string& source, const toml::source_position& pos);
[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& problem);

// The value as the user wrote it, and its TOML type ("a string", ...).
std::string shown(const toml::node& n);
std::string type_name(const toml::node& n);
// "'x' is a string, expected <expected>".
[[noreturn]] void fail_type(const std::string& where, const std::string& key, const toml::node& n,
                            const std::string& expected);

// "unknown key 'k' (did you mean 'm'?); see <see>".
std::string unknown_key_message(const std::string& key, const std::vector<std::string>& valid, const std::string& see);
// Throws for the first key of `t` (in file order) that is not `prefix` + one of `allowed`.
void check_keys(const toml::table& t, const std::string& source, const std::string& prefix,
                const std::vector<std::string>& allowed, const std::string& see);

}  // namespace shz::io::reader
