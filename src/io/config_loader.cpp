// TOML text + --set overrides -> validated SimConfig. The walk over the TOML
// tree only decides which schema field a node belongs to; converting and
// checking values is shared by file entries and overrides (apply_value).
#include "io/config_loader.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>

#include "embedded_presets.hpp"
#include "io/config_reader.hpp"
#include "io/config_schema.hpp"
#include "io/config_text.hpp"
#include "io/config_validation.hpp"

namespace shz::io {

namespace {

using detail::Origin;
using detail::Origins;
using reader::fail;
using reader::fail_type;
using reader::shown;
using reader::type_name;

std::string unknown_key_message(const std::string& key) {
  return reader::unknown_key_message(key, config_keys(), "docs/config.md for the valid keys");
}

std::string expected_number(const schema::Field& f) {
  std::string e = "a number";
  if (f.dimension != units::Dimension::None) {
    std::string names;
    for (const auto& u : units::unit_names(f.dimension)) names += (names.empty() ? "" : ", ") + u;
    e = units::dimension_name(f.dimension) + " (a number in " + units::si_unit(f.dimension) +
        ", or a string with a unit: " + names + ")";
  }
  if (!f.keyword.empty()) e += " or \"" + f.keyword + "\"";
  return e;
}

std::string choices_list(const schema::Field& f) {
  std::string out;
  for (const auto& c : f.choices) out += (out.empty() ? "" : ", ") + ("\"" + c + "\"");
  return out;
}

std::optional<double> finite_number(const toml::node& n) {
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  if (const auto* d = n.as_floating_point()) return d->get();
  return std::nullopt;
}

// Converts one TOML value for field f and stores it in c; records where it
// came from for the range checks that run after the merge.
void apply_value(const schema::Field& f, const toml::node& n, SimConfig& c, const std::string& where,
                 Origins& origins) {
  Origin origin{where, shown(n), false};
  const std::string& key = f.key;
  const auto wrong_type = [&](const std::string& expected) { fail_type(where, key, n, expected); };
  switch (f.kind) {
    case schema::Kind::Number: {
      if (const auto v = finite_number(n)) {
        if (!std::isfinite(*v)) fail(where, key, origin.shown + " is not a finite number");
        f.set_number(c, *v);
      } else if (const auto* s = n.as_string()) {
        if (!f.keyword.empty() && s->get() == f.keyword) {
          origin.keyword = true;
          f.set_number(c, std::nullopt);
        } else {
          try {
            f.set_number(c, units::parse_as(s->get(), f.dimension));
          } catch (const units::UnitError& e) {
            fail(where, key, e.what());
          }
        }
      } else {
        wrong_type(expected_number(f));
      }
      break;
    }
    case schema::Kind::Integer: {
      if (const auto* i = n.as_integer()) {
        const std::int64_t v = i->get();
        if (v < f.int_min || v > f.int_max)
          fail(where, key,
               origin.shown + " is out of range [" + std::to_string(f.int_min) + ", " + std::to_string(f.int_max) +
                   "]");
        f.set_integer(c, v);
      } else if (const auto* s = n.as_string(); s && !f.keyword.empty() && s->get() == f.keyword) {
        origin.keyword = true;
        f.set_integer(c, std::nullopt);
      } else {
        wrong_type(f.keyword.empty() ? "an integer" : "an integer or \"" + f.keyword + "\"");
      }
      break;
    }
    case schema::Kind::Choice: {
      const auto* s = n.as_string();
      if (!s) fail_type(where, key, n, "one of " + choices_list(f));
      const auto it = std::find(f.choices.begin(), f.choices.end(), s->get());
      if (it == f.choices.end()) {
        std::string msg = origin.shown + " is not one of " + choices_list(f);
        const std::string hint = text::nearest(s->get(), f.choices);
        if (!hint.empty()) msg += " (did you mean \"" + hint + "\"?)";
        fail(where, key, msg);
      }
      f.set_choice(c, static_cast<int>(it - f.choices.begin()));
      break;
    }
    case schema::Kind::Window: {
      const auto* a = n.as_array();
      if (!a || a->size() != 2) {
        if (a) fail(where, key, origin.shown + " has " + std::to_string(a->size()) + " elements, expected [begin, end]");
        fail_type(where, key, n, "an array [begin, end]");
      }
      std::array<double, 2> w{};
      for (std::size_t i = 0; i < 2; ++i) {
        const auto v = finite_number(*a->get(i));
        if (!v) fail(where, key, origin.shown + ": element " + std::to_string(i + 1) + " is not a number");
        if (!std::isfinite(*v)) fail(where, key, origin.shown + ": element " + std::to_string(i + 1) + " is not finite");
        w[i] = *v;
      }
      f.set_window(c, w);
      break;
    }
  }
  origins[key] = std::move(origin);
}

// One entry of the file: a schema key, or something that is not one.
struct Entry {
  std::string path;
  const toml::node* node;
  const schema::Field* field;  // null: unknown key (or a section that is not a table)
  bool section_not_table;
  toml::source_position pos;
};

// Deep unknown tables need no full walk: the first few levels make a
// recognisable key for the message, and the depth of the recursion stays bounded.
constexpr int kMaxUnknownDepth = 4;

void collect(const toml::table& t, const std::string& prefix, int unknown_depth, std::vector<Entry>& out) {
  for (auto&& [k, v] : t) {
    const std::string path = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    toml::source_position pos = k.source().begin;
    if (const auto* f = schema::find(path)) {
      out.push_back({path, &v, f, false, pos});
    } else if (schema::is_section(path)) {
      if (const auto* sub = v.as_table())
        collect(*sub, path, 0, out);
      else
        out.push_back({path, &v, nullptr, true, pos});
    } else if (const auto* sub = v.as_table(); sub && !sub->empty() && unknown_depth < kMaxUnknownDepth) {
      collect(*sub, path, unknown_depth + 1, out);
    } else {
      out.push_back({path, &v, nullptr, false, pos});
    }
  }
}

void apply_file(const toml::table& root, const std::string& source, SimConfig& c, Origins& origins) {
  std::vector<Entry> entries;
  collect(root, "", 0, entries);
  // toml++ tables iterate in key order; report problems in file order.
  std::stable_sort(entries.begin(), entries.end(), [](const Entry& a, const Entry& b) {
    return a.pos.line != b.pos.line ? a.pos.line < b.pos.line : a.pos.column < b.pos.column;
  });
  for (const auto& e : entries) {
    const std::string where = reader::where(source, e.pos);
    if (e.section_not_table)
      fail_type(where, e.path, *e.node, "a table [" + e.path + "]");
    if (!e.field) throw ConfigError(where + ": " + unknown_key_message(e.path));
    apply_value(*e.field, *e.node, c, where, origins);
  }
}

std::string_view trim(std::string_view s) {
  const auto space = [](char ch) { return ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

void apply_override(const std::string& ov, const std::string& source, SimConfig& c, Origins& origins) {
  const std::string where = source + ": --set " + text::quoted(ov);
  const auto eq = ov.find('=');
  if (eq == std::string::npos) throw ConfigError(where + ": expected section.key=value");
  const std::string key(trim(std::string_view(ov).substr(0, eq)));
  const std::string value(trim(std::string_view(ov).substr(eq + 1)));
  const schema::Field* f = schema::find(key);
  if (!f) throw ConfigError(where + ": " + unknown_key_message(key));
  // The value is TOML when it parses as one (numbers, "quoted strings",
  // arrays); otherwise it is taken as a bare string, so that
  // --set cell.floor=smooth and --set cell.outer_radius=50mm work unquoted.
  toml::table parsed;
  bool is_toml = false;
  try {
    const std::string doc = "v = " + value + "\n";
    parsed = toml::parse(std::string_view(doc), std::string_view("--set"));
    is_toml = parsed.size() == 1 && parsed.contains("v");
  } catch (const toml::parse_error&) {
  }
  if (is_toml) {
    apply_value(*f, *parsed.get("v"), c, where, origins);
  } else {
    const toml::value<std::string> as_string(value);
    apply_value(*f, as_string, c, where, origins);
  }
}

}  // namespace

SimConfig default_sim_config() { return schema::defaults(); }

SimConfig load_config_string(const std::string& text, const std::string& source,
                             const std::vector<std::string>& overrides) {
  SimConfig c = schema::defaults();
  c.source = source;
  Origins origins;
  const toml::table root = reader::parse(text, source);
  apply_file(root, source, c, origins);
  for (const auto& ov : overrides) apply_override(ov, source, c, origins);
  detail::validate(c, origins, source);
  return c;
}

SimConfig load_config_file(const std::string& path, const std::vector<std::string>& overrides) {
  return load_config_string(reader::read_file(path, "config file"), path, overrides);
}

SimConfig load_default_config(const std::vector<std::string>& overrides) {
  return load_config_string(kQuickPresetToml, "<quick preset>", overrides);
}

}  // namespace shz::io
