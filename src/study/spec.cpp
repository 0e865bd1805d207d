// The study file and its cases: load_study parses and checks the file,
// enumerate_cases lists the runs in the documented order (docs/study.md).
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <set>

#include "io/config_loader.hpp"
#include "io/config_reader.hpp"
#include "io/config_text.hpp"
#include "run/model.hpp"
#include "study/study.hpp"

namespace shz::study {

namespace fs = std::filesystem;
using io::ConfigError;

const std::vector<std::string>& material_cases() {
  static const std::vector<std::string> v = {"real", "E_soft_mu_real", "E_hard_mu_real", "E_real_mu_soft",
                                             "E_real_mu_hard"};
  return v;
}

namespace {

const std::vector<std::string>& top_keys() {
  static const std::vector<std::string> k = {"description", "base", "out", "X", "cases", "seeds",
                                             "seeds_by_case", "reuse_identical", "archive", "report", "set", "jobs",
                                             "threads", "sweep", "slurm"};
  return k;
}
const std::vector<std::string>& slurm_keys() {
  static const std::vector<std::string> k = {"cpus_per_task", "time", "collect_time", "partition", "account",
                                             "qos", "mem", "max_parallel", "ranks", "sbatch", "setup"};
  return k;
}

// The study file goes through the config reader's pieces
// (io/config_reader.hpp), so its messages read as a config's do:
// "file:line: key: problem".
struct Reader {
  std::string source;  // the study file as given on the command line

  std::string where(const toml::node& n) const { return io::reader::where(source, n.source().begin); }
  [[noreturn]] void fail(const toml::node& n, const std::string& key, const std::string& problem) const {
    io::reader::fail(where(n), key, problem);
  }
  [[noreturn]] void fail_type(const toml::node& n, const std::string& key, const std::string& expected) const {
    io::reader::fail_type(where(n), key, n, expected);
  }

  std::string string(const toml::node& n, const std::string& key) const {
    const auto* s = n.as_string();
    if (!s) fail_type(n, key, "a string");
    const std::string v = s->get();
    if (v.find_first_of("\n\r") != std::string::npos) fail(n, key, "must be one line");
    return v;
  }
  long integer(const toml::node& n, const std::string& key, long min) const {
    const auto* i = n.as_integer();
    if (!i) fail_type(n, key, "an integer");
    if (i->get() < min) fail(n, key, std::to_string(i->get()) + " must be >= " + std::to_string(min));
    return static_cast<long>(i->get());
  }
  double number(const toml::node& n, const std::string& key) const {
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    if (const auto* d = n.as_floating_point()) return d->get();
    fail_type(n, key, "a number");
  }
  bool boolean(const toml::node& n, const std::string& key) const {
    const auto* b = n.as_boolean();
    if (!b) fail_type(n, key, "true or false");
    return b->get();
  }
  const toml::table& table(const toml::node& n, const std::string& key) const {
    const auto* t = n.as_table();
    if (!t) fail_type(n, key, "a table [" + key + "]");
    return *t;
  }
  const toml::array& array(const toml::node& n, const std::string& key, bool non_empty = true) const {
    const auto* a = n.as_array();
    if (!a) fail_type(n, key, "an array");
    if (non_empty && a->empty()) fail(n, key, "must not be empty");
    return *a;
  }
  std::vector<std::string> strings(const toml::node& n, const std::string& key) const {
    std::vector<std::string> v;
    const auto& a = array(n, key, false);
    for (std::size_t i = 0; i < a.size(); ++i) v.push_back(string(*a.get(i), key + "[" + std::to_string(i) + "]"));
    return v;
  }

  // A --set string: "section.key=value"; the study's own axes may not be set.
  void check_set(const toml::node& n, const std::string& key, const std::string& s, bool seeds_given) const {
    const auto eq = s.find('=');
    std::string k = eq == std::string::npos ? "" : s.substr(0, eq);
    k.erase(0, k.find_first_not_of(" \t"));
    k.erase(k.find_last_not_of(" \t") + 1);
    if (k.empty()) fail(n, key, io::text::quoted(s) + " must be section.key=value (--set syntax)");
    if (k == "sample.X") fail(n, key, io::text::quoted(s) + ": sample.X is the study's X list, not a set");
    if (k == "sample.case") fail(n, key, io::text::quoted(s) + ": sample.case is the study's cases list, not a set");
    if (k == "sample.seed" && seeds_given)
      fail(n, key, io::text::quoted(s) + ": sample.seed conflicts with the study's seeds list");
  }
};

void check_keys(const Reader& r, const toml::table& t, const std::vector<std::string>& allowed,
                const std::string& prefix) {
  io::reader::check_keys(t, r.source, prefix, allowed, "docs/study.md for the study file's keys");
}

std::string format_x(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}

bool valid_label(const std::string& s) {
  if (s.empty() || s.size() > 40) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-'; });
}

bool valid_slurm_time(const std::string& s) {
  static const std::regex re(R"(^(\d+-)?\d+(:\d+){0,2}$)");
  return std::regex_match(s, re);
}

void parse_slurm(const Reader& r, const toml::table& t, SlurmSettings& s) {
  check_keys(r, t, slurm_keys(), "slurm.");
  for (auto&& [k, v] : t) {
    const std::string key = "slurm." + std::string(k.str());
    const std::string leaf(k.str());
    if (leaf == "cpus_per_task") s.cpus_per_task = static_cast<int>(r.integer(v, key, 1));
    else if (leaf == "max_parallel") s.max_parallel = static_cast<int>(r.integer(v, key, 0));
    else if (leaf == "ranks") s.ranks = static_cast<int>(r.integer(v, key, 1));
    else if (leaf == "sbatch") {
      s.sbatch = r.strings(v, key);
      for (const auto& o : s.sbatch)
        if (o.rfind("-", 0) != 0) r.fail(v, key, io::text::quoted(o) + " must be an sbatch option like '--constraint=avx2'");
    }
    else if (leaf == "setup") s.setup = r.strings(v, key);
    else {
      const std::string val = r.string(v, key);
      if ((leaf == "time" || leaf == "collect_time") && !valid_slurm_time(val))
        r.fail(v, key, io::text::quoted(val) + " is not a Slurm time (minutes, HH:MM:SS or D-HH:MM:SS)");
      if (leaf == "time") s.time = val;
      else if (leaf == "collect_time") s.collect_time = val;
      else if (leaf == "partition") s.partition = val;
      else if (leaf == "account") s.account = val;
      else if (leaf == "qos") s.qos = val;
      else if (leaf == "mem") s.mem = val;
    }
  }
}

void parse_sweep(const Reader& r, const toml::table& t, bool seeds_given, std::vector<SweepAxis>& out) {
  std::vector<std::pair<toml::source_position, SweepAxis>> axes;
  for (auto&& [k, v] : t) {
    const std::string label(k.str());
    const std::string key = "sweep." + label;
    if (!valid_label(label)) r.fail(v, key, "the axis name may hold only letters, digits, '_' and '-'");
    SweepAxis ax;
    ax.label = label;
    const auto& a = r.array(v, key);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& e = *a.get(i);
      const std::string ek = key + "[" + std::to_string(i) + "]";
      std::vector<std::string> sets;
      if (e.is_string()) sets.push_back(r.string(e, ek));
      else if (e.is_array()) sets = r.strings(e, ek);
      else r.fail_type(e, ek, "a --set string or an array of them");
      if (sets.empty()) r.fail(e, ek, "must not be empty");
      for (const auto& s : sets) r.check_set(e, ek, s, seeds_given);
      if (std::find(ax.values.begin(), ax.values.end(), sets) != ax.values.end())
        r.fail(e, ek, "duplicate value");
      ax.values.push_back(sets);
    }
    axes.emplace_back(k.source().begin, std::move(ax));
  }
  // toml++ iterates keys sorted; the axis order is the file's.
  std::stable_sort(axes.begin(), axes.end(), [](const auto& a, const auto& b) {
    return a.first.line != b.first.line ? a.first.line < b.first.line : a.first.column < b.first.column;
  });
  for (auto& [p, ax] : axes) out.push_back(std::move(ax));
}

}  // namespace

StudySpec load_study(const std::string& path, const std::string& out_override) {
  if (!fs::exists(path)) throw ConfigError("study file " + io::text::quoted(path) + " not found");
  if (fs::is_directory(path)) throw ConfigError(io::text::quoted(path) + " is a directory, expected a study file");
  Reader r{path};
  const toml::table root = io::reader::parse(io::reader::read_file(path, "study file"), path);
  check_keys(r, root, top_keys(), "");
  StudySpec s;
  s.file = fs::absolute(path).lexically_normal().string();
  s.name = fs::path(path).stem().string();
  const fs::path dir = fs::path(s.file).parent_path();

  const bool seeds_given = root.contains("seeds") || root.contains("seeds_by_case");
  if (const auto* n = root.get("description")) s.description = r.string(*n, "description");
  if (const auto* n = root.get("base")) {
    s.base = r.string(*n, "base");
    if (s.base.empty()) r.fail(*n, "base", "must not be empty");
    const fs::path p = fs::path(s.base).is_absolute() ? fs::path(s.base) : dir / s.base;
    if (!fs::is_regular_file(p))
      r.fail(*n, "base", io::text::quoted(s.base) + " not found (looked for " + p.lexically_normal().string() + ")");
    s.base_path = fs::absolute(p).lexically_normal().string();
  } else {
    throw ConfigError(path + ": base: missing; name the config every case starts from, e.g. base = \"quick.toml\" (relative to the study file)");
  }
  std::string out = "studies/" + s.name;
  if (const auto* n = root.get("out")) {
    out = r.string(*n, "out");
    if (out.empty()) r.fail(*n, "out", "must not be empty");
  }
  if (!out_override.empty()) out = out_override;
  s.out = fs::absolute(out).lexically_normal().string();
  while (s.out.size() > 1 && s.out.back() == '/') s.out.pop_back();

  if (const auto* n = root.get("X")) {
    const auto& a = r.array(*n, "X");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& e = *a.get(i);
      const std::string k = "X[" + std::to_string(i) + "]";
      const double x = r.number(e, k);
      if (!std::isfinite(x) || x < 0 || x > 1) r.fail(e, k, io::text::format_double(x) + " must be in [0, 1]");
      if (std::find(s.X.begin(), s.X.end(), x) != s.X.end()) r.fail(e, k, io::text::format_double(x) + " is listed twice");
      s.X.push_back(x);
    }
  } else {
    throw ConfigError(path + ": X: missing; list the mixing ratios, e.g. X = [0, 0.05, 0.25, 0.5, 0.75, 0.85, 1]");
  }
  if (const auto* n = root.get("cases")) {
    const auto& a = r.array(*n, "cases");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const toml::node& e = *a.get(i);
      const std::string k = "cases[" + std::to_string(i) + "]";
      const std::string c = r.string(e, k);
      const auto& all = material_cases();
      if (std::find(all.begin(), all.end(), c) == all.end()) {
        std::string msg = io::text::quoted(c) + " is not a material case";
        const std::string hint = io::text::nearest(c, all);
        if (!hint.empty()) msg += " (did you mean \"" + hint + "\"?)";
        r.fail(e, k, msg + "; one of real, E_soft_mu_real, E_hard_mu_real, E_real_mu_soft, E_real_mu_hard");
      }
      if (std::find(s.cases.begin(), s.cases.end(), c) != s.cases.end()) r.fail(e, k, io::text::quoted(c) + " is listed twice");
      s.cases.push_back(c);
    }
  } else {
    s.cases = {"real"};
  }
  auto seed_list = [&](const toml::node& n, const std::string& key) {
    std::vector<long> out;
    const auto& a = r.array(n, key);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string k = key + "[" + std::to_string(i) + "]";
      const long v = r.integer(*a.get(i), k, 0);
      if (std::find(out.begin(), out.end(), v) != out.end()) r.fail(*a.get(i), k, std::to_string(v) + " is listed twice");
      out.push_back(v);
    }
    return out;
  };
  if (const auto* n = root.get("seeds")) s.seeds = seed_list(*n, "seeds");
  if (const auto* n = root.get("seeds_by_case")) {
    for (auto&& [k, v] : r.table(*n, "seeds_by_case")) {
      const std::string c(k.str());
      const std::string key = "seeds_by_case." + c;
      if (std::find(s.cases.begin(), s.cases.end(), c) == s.cases.end())
        r.fail(v, key, io::text::quoted(c) + " is not one of the study's cases");
      s.seeds_by_case[c] = seed_list(v, key);
    }
  }
  if (const auto* n = root.get("reuse_identical")) {
    s.reuse_identical = r.boolean(*n, "reuse_identical");
  }
  if (const auto* n = root.get("archive")) {
    const std::string a = r.string(*n, "archive");
    if (a.empty()) r.fail(*n, "archive", "must not be empty");
    const fs::path p = fs::path(a).is_absolute() ? fs::path(a) : dir / a;
    s.archive = fs::absolute(p).lexically_normal().string();
    while (s.archive.size() > 1 && s.archive.back() == '/') s.archive.pop_back();
    if (s.archive == s.out) r.fail(*n, "archive", "must not be the study directory itself");
  }
  if (const auto* n = root.get("report")) {
    const std::string a = r.string(*n, "report");
    const fs::path p = fs::path(a).is_absolute() ? fs::path(a) : dir / a;
    if (!fs::is_regular_file(p)) r.fail(*n, "report", io::text::quoted(a) + " not found (looked for " + p.lexically_normal().string() + ")");
    s.report = fs::absolute(p).lexically_normal().string();
  }
  if (const auto* n = root.get("set")) {
    const auto& a = r.array(*n, "set", false);
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string k = "set[" + std::to_string(i) + "]";
      const std::string v = r.string(*a.get(i), k);
      r.check_set(*a.get(i), k, v, seeds_given);
      s.sets.push_back(v);
    }
  }
  if (const auto* n = root.get("jobs")) s.jobs = static_cast<int>(r.integer(*n, "jobs", 1));
  if (const auto* n = root.get("threads")) s.threads = static_cast<int>(r.integer(*n, "threads", 0));
  if (const auto* n = root.get("sweep")) {
    parse_sweep(r, r.table(*n, "sweep"), seeds_given, s.sweeps);
  }
  if (const auto* n = root.get("slurm")) {
    parse_slurm(r, r.table(*n, "slurm"), s.slurm);
  }
  return s;
}

std::vector<StudyCase> enumerate_cases(const StudySpec& s) {
  // Sweep combinations, last axis fastest.
  std::vector<std::vector<int>> combos = {{}};
  for (const auto& ax : s.sweeps) {
    std::vector<std::vector<int>> next;
    for (const auto& c : combos)
      for (int k = 0; k < static_cast<int>(ax.values.size()); ++k) {
        auto d = c;
        d.push_back(k);
        next.push_back(d);
      }
    combos = std::move(next);
  }
  auto seeds_of = [&](const std::string& mc) {
    std::vector<std::optional<long>> seeds;
    const auto it = s.seeds_by_case.find(mc);
    const std::vector<long>& list = it != s.seeds_by_case.end() ? it->second : s.seeds;
    if (list.empty()) seeds.push_back(std::nullopt);
    for (long v : list) seeds.push_back(v);
    return seeds;
  };

  std::vector<StudyCase> out;
  std::set<std::string> names;
  for (const auto& mc : s.cases)
    for (double x : s.X)
      for (const auto& seed : seeds_of(mc))
        for (const auto& combo : combos) {
          StudyCase c;
          c.index = static_cast<int>(out.size());
          c.material_case = mc;
          c.X = x;
          c.seed = seed;
          c.sweep = combo;
          c.name = mc + "_X" + format_x(x);
          if (seed) c.name += "_s" + std::to_string(*seed);
          c.overrides = s.sets;
          for (std::size_t a = 0; a < combo.size(); ++a) {
            c.name += "_" + s.sweeps[a].label + std::to_string(combo[a]);
            for (const auto& v : s.sweeps[a].values[combo[a]]) c.overrides.push_back(v);
          }
          c.overrides.push_back("sample.X=" + io::text::format_double(x));
          c.overrides.push_back("sample.case=\"" + mc + "\"");
          if (seed) c.overrides.push_back("sample.seed=" + std::to_string(*seed));
          if (!names.insert(c.name).second)
            throw ConfigError(s.file + ": two cases share the directory name '" + c.name +
                              "' (X values too close for 6 significant digits?)");
          out.push_back(std::move(c));
        }
  if (s.reuse_identical) {
    // The first case of each model runs; later ones read its results. A case
    // whose config does not load keeps its own run (plan_case reports it).
    std::map<std::string, int> first;
    for (StudyCase& c : out) {
      std::string fp;
      try {
        fp = run::model_fingerprint(io::load_config_file(s.base_path, c.overrides));
      } catch (const std::exception&) {
        continue;
      }
      const auto [it, fresh] = first.emplace(fp, c.index);
      if (!fresh) c.same_as = it->second;
    }
  }
  return out;
}

}  // namespace shz::study
