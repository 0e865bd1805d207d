#pragma once
// JSON files of a run (results.json and friends), always replaced atomically
// so a reader never sees half a document.
#include <string>

#include <nlohmann/json.hpp>

namespace shz::io {

// Pretty-printed with 2-space indentation and a trailing newline.
void write_json_atomic(const std::string& path, const nlohmann::json& j);

// Throws std::runtime_error naming the path if the file cannot be read or
// does not parse.
nlohmann::json read_json(const std::string& path);

// Objects merge key by key, recursively; anything else in `patch` (numbers,
// arrays, strings, null) replaces what was there. Unlike RFC 7386 merge
// patch, null is stored, not treated as "delete": NaN results serialize as
// null and must not make keys vanish.
void deep_merge(nlohmann::json& target, const nlohmann::json& patch);

// Reads `path` if it exists (it must then be a JSON object), deep-merges
// `patch` into it, writes the result atomically and returns it. Analysis
// stages each add their part of results.json this way.
nlohmann::json merge_into_results(const std::string& path, const nlohmann::json& patch);

}  // namespace shz::io
