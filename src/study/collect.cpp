// `shearzone study --collect`: one row per case from its results.json, the
// fits of SPEC §7, and the figures (scripts/plot_study.py).
//
// study_results.csv/.json and study_fits.csv are a function of the cases'
// results only (no paths, clocks or host names), so a study collected after a
// local run and after the same runs as Slurm array tasks gives identical
// files. Wall times go to study_timing.csv.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "analysis/block_statistics.hpp"
#include "core/csv.hpp"
#include "io/atomic_file.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"
#include "io/python_script.hpp"
#include "io/run_directory.hpp"
#include "study/fits.hpp"
#include "study/study.hpp"

namespace shz::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The numbers read from results.json. Keys missing from finished cases are
// counted for one warning per key.
struct Reader {
  const json* j = nullptr;
  bool finished = false;
  std::map<std::string, int>* missing = nullptr;

  double num(const std::string& path) const {
    if (!j) return kNaN;
    const json* p = j;
    std::size_t a = 0;
    while (true) {
      const std::size_t b = path.find('.', a);
      const std::string k = path.substr(a, b == std::string::npos ? std::string::npos : b - a);
      if (!p->is_object() || !p->contains(k)) {
        if (finished && missing) ++(*missing)[path];
        return kNaN;
      }
      p = &(*p)[k];
      if (b == std::string::npos) break;
      a = b + 1;
    }
    if (p->is_number()) return p->get<double>();
    if (p->is_boolean()) return p->get<bool>() ? 1.0 : 0.0;
    if (!p->is_null() && finished && missing) ++(*missing)[path];
    return kNaN;  // null: a NaN the run wrote
  }
  std::string str(const std::string& key) const {
    if (j && j->is_object() && j->contains(key) && (*j)[key].is_string()) return (*j)[key].get<std::string>();
    return "";
  }
};

// The study tables hold every number exactly (the shortest text that reads
// back to the same double).
csv::Table table() { return csv::Table(csv::Digits::Exact); }

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// Numeric columns of study_results.csv: header, results.json path.
struct Column {
  const char* header;
  const char* path;
  bool optional = false;  // absent from runs without blocks: no warning
};
const std::vector<Column>& numeric_columns() {
  static const std::vector<Column> c = {
      {"N_A", "particles.A"},
      {"N_B", "particles.B"},
      {"H[m]", "filling_height"},
      {"R_s[m]", "cell.split_radius"},
      {"z_top[m]", "shear_band.z_top"},
      {"W[m]", "shear_band.W"},
      {"W_err[m]", "shear_band.W_err"},
      {"R_c[m]", "shear_band.R_c"},
      {"R_c_err[m]", "shear_band.R_c_err"},
      {"r2", "shear_band.r2"},
      {"band_valid", "shear_band.valid"},
      {"mu", "friction.mu"},
      {"mu_err", "friction.mu_err"},
      {"mu_n_points", "friction.n_points"},
      {"W_block_err[m]", "shear_band.W_block_err", true},
      {"R_c_block_err[m]", "shear_band.R_c_block_err", true},
      {"mu_block_err", "friction.mu_block_err", true},
      {"r_A_minus_r_B[m]", "blocks.r_A_minus_r_B.mean", true},
      {"r_A_minus_r_B_err[m]", "blocks.r_A_minus_r_B.err", true},
      {"z_A_minus_z_B[m]", "blocks.z_A_minus_z_B.mean", true},
      {"z_A_minus_z_B_err[m]", "blocks.z_A_minus_z_B.err", true},
      {"mean_r_A[m]", "segregation.A.mean_r"},
      {"mean_z_A[m]", "segregation.A.mean_z"},
      {"mean_r_B[m]", "segregation.B.mean_r"},
      {"mean_z_B[m]", "segregation.B.mean_z"},
  };
  return c;
}

json num_json(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }


std::string fmt(double x, const char* f = "%.4g") {
  if (!std::isfinite(x)) return "nan";
  char b[40];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

}  // namespace

namespace {

// One case as collect sees it: where its results are and what they say.
struct CaseData {
  std::string dir;     // result_dir: its own, the archive's, or the case it shares a run with
  CaseState state = CaseState::NotStarted;
  json res;            // results.json (null when unreadable)
  bool have = false;
  bool finished() const { return state == CaseState::Finished && have; }
};

// The ensemble of the finished runs of one (material case, X, sweep) point:
// each run's window value with its block error (else its fit error), pooled
// by ensemble_mean (docs/analysis.md, "Error bars").
struct Quantity {
  const char* name;
  const char* value;
  const char* block_err;
  const char* fit_err;  // used when the run has no block error; may be null
};
const std::vector<Quantity>& ensemble_quantities() {
  static const std::vector<Quantity> q = {
      {"W", "shear_band.W", "shear_band.W_block_err", "shear_band.W_err"},
      {"R_c", "shear_band.R_c", "shear_band.R_c_block_err", "shear_band.R_c_err"},
      {"mu", "friction.mu", "friction.mu_block_err", "friction.mu_err"},
      {"r_A_minus_r_B", "blocks.r_A_minus_r_B.mean", "blocks.r_A_minus_r_B.err", nullptr},
      {"z_A_minus_z_B", "blocks.z_A_minus_z_B.mean", "blocks.z_A_minus_z_B.err", nullptr},
      {"mean_r_A", "blocks.mean_r_A.mean", "blocks.mean_r_A.err", nullptr},
      {"mean_z_A", "blocks.mean_z_A.mean", "blocks.mean_z_A.err", nullptr},
      {"mean_r_B", "blocks.mean_r_B.mean", "blocks.mean_r_B.err", nullptr},
      {"mean_z_B", "blocks.mean_z_B.mean", "blocks.mean_z_B.err", nullptr},
      {"H", "filling_height", nullptr, nullptr},
  };
  return q;
}

RunValue run_value(const json& res, const Quantity& q) {
  const Reader r{&res, false, nullptr};
  double err = q.block_err ? r.num(q.block_err) : kNaN;
  if (!std::isfinite(err) && q.fit_err) err = r.num(q.fit_err);
  if (!q.block_err && !q.fit_err) err = 0;  // an exact number of the run (H)
  return {r.num(q.value), err};
}

void copy_tree_file(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::create_directories(to.parent_path(), ec);
  fs::copy_file(from, to, fs::copy_options::overwrite_existing, ec);
  if (ec) std::fprintf(stderr, "study: warning: cannot copy %s to %s: %s\n", from.c_str(), to.c_str(), ec.message().c_str());
}

}  // namespace

int collect(const StudySpec& s, const std::vector<StudyCase>& cases, bool plot) {
  fs::create_directories(s.out);
  std::map<std::string, int> missing;
  int finished = 0;
  std::vector<std::string> unfinished;

  std::vector<CaseData> data(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    CaseData& d = data[i];
    d.dir = result_dir(s, cases, cases[i]);
    d.state = case_state(d.dir);
    if (fs::exists(d.dir + "/results.json")) {
      try {
        d.res = io::read_json(d.dir + "/results.json");
        d.have = d.res.is_object();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "study: warning: %s\n", e.what());
      }
    }
  }

  json jcases = json::array();
  csv::Table csv = table();
  csv.field("index").field("name").field("case").field("X").field("seed");
  for (const auto& ax : s.sweeps) csv.field(ax.label);
  csv.field("status").field("run_status").field("same_as");
  for (const auto& c : numeric_columns()) csv.field(c.header);
  csv.field("final_state_digest").end_row();
  csv::Table timing = table();
  timing.row({"index", "name", "status", "note", "wall_seconds[s]", "shear_wall_seconds[s]", "threads",
              "particle_steps_per_second"});

  for (std::size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    const CaseData& d = data[i];
    const bool fin = d.state == CaseState::Finished;
    if (fin) ++finished;
    else unfinished.push_back(c.name);
    const std::string same_as = c.same_as >= 0 ? cases[static_cast<std::size_t>(c.same_as)].name : "";
    // Only a finished run's numbers are results; an unfinished one's
    // results.json holds the preparation only.
    Reader r{fin && d.have ? &d.res : nullptr, fin, &missing};
    Reader quiet{r.j, false, nullptr};
    long seed = 0;
    if (c.seed) {
      seed = *c.seed;
    } else {
      try {
        seed = io::load_config_file(s.base_path, c.overrides).sample.seed;
      } catch (const std::exception&) {
      }
    }
    csv.integer(c.index).field(c.name).field(c.material_case).num(c.X).integer(seed);
    json jsweep = json::object();
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) {
      const auto& v = s.sweeps[a].values[c.sweep[a]];
      csv.field(join(v, " "));
      jsweep[s.sweeps[a].label] = v;
    }
    // What the run itself recorded, with its lock (docs/running.md, "Status"):
    // running, finished, interrupted, failed, died, not started.
    const std::string run_status = io::RunDirectory::status(d.dir).state;
    csv.field(state_name(d.state)).field(run_status).field(same_as);
    for (const auto& col : numeric_columns()) csv.num((col.optional ? quiet : r).num(col.path));
    const std::string digest = fin && d.have ? r.str("final_state_digest") : "";
    csv.field(digest).end_row();

    auto v = [&](const char* path) { return num_json(quiet.num(path)); };
    json jc = {
        {"index", c.index},
        {"name", c.name},
        {"case", c.material_case},
        {"X", c.X},
        {"seed", seed},
        {"sweep", jsweep},
        {"status", state_name(d.state)},
        {"run_status", run_status},
        {"same_as", same_as.empty() ? json(nullptr) : json(same_as)},
        {"dir", d.dir},  // made relative to each destination below
        {"particles", {{"A", v("particles.A")}, {"B", v("particles.B")}}},
        {"filling_height", v("filling_height")},
        {"split_radius", v("cell.split_radius")},
        {"shear_band",
         {{"z_top", v("shear_band.z_top")},
          {"W", v("shear_band.W")},
          {"W_err", v("shear_band.W_err")},
          {"W_block_err", v("shear_band.W_block_err")},
          {"R_c", v("shear_band.R_c")},
          {"R_c_err", v("shear_band.R_c_err")},
          {"R_c_block_err", v("shear_band.R_c_block_err")},
          {"r2", v("shear_band.r2")},
          {"valid", [&]() {
             const json vv = v("shear_band.valid");
             return vv.is_number() ? json(vv.get<double>() != 0) : json(nullptr);
           }()}}},
        {"friction",
         {{"mu", v("friction.mu")},
          {"mu_err", v("friction.mu_err")},
          {"mu_block_err", v("friction.mu_block_err")},
          {"n_points", v("friction.n_points")}}},
        {"segregation",
         {{"A", {{"mean_r", v("segregation.A.mean_r")}, {"mean_z", v("segregation.A.mean_z")}}},
          {"B", {{"mean_r", v("segregation.B.mean_r")}, {"mean_z", v("segregation.B.mean_z")}}}}},
        {"final_state_digest", digest.empty() ? json(nullptr) : json(digest)},
    };
    jcases.push_back(jc);

    Reader t{d.have ? &d.res : nullptr, false, nullptr};
    timing.integer(c.index).field(c.name).field(state_name(d.state)).field(same_as.empty() ? "" : "same as " + same_as);
    for (const char* k : {"wall_seconds", "shear_wall_seconds", "threads", "particle_steps_per_second"})
      timing.num(t.num(k));
    timing.end_row();
  }

  // The ensemble of each (material case, X, sweep): seeds pooled.
  struct Point {
    std::string material_case;
    std::vector<int> sweep;
    double X;
    std::vector<std::size_t> members;
  };
  std::vector<Point> points;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    auto it = std::find_if(points.begin(), points.end(), [&](const Point& p) {
      return p.material_case == c.material_case && p.sweep == c.sweep && p.X == c.X;
    });
    if (it == points.end()) {
      points.push_back({c.material_case, c.sweep, c.X, {}});
      it = points.end() - 1;
    }
    it->members.push_back(i);
  }
  // A point whose runs all reuse another model's (reuse_identical) is that
  // model's point: it pools every run of it, e.g. all of real's seeds at
  // X = 0 for E_soft_mu_real at X = 0, not only the seeds it lists itself.
  for (Point& p : points) {
    const bool reused = std::all_of(p.members.begin(), p.members.end(),
                                    [&](std::size_t i) { return cases[i].same_as >= 0; });
    if (!reused || p.members.empty()) continue;
    const int target = cases[p.members.front()].same_as;
    for (const Point& q : points)
      if (std::any_of(q.members.begin(), q.members.end(), [&](std::size_t i) { return cases[i].index == target; }) &&
          std::none_of(q.members.begin(), q.members.end(), [&](std::size_t i) { return cases[i].same_as >= 0; })) {
        p.members = q.members;
        break;
      }
  }
  csv::Table ecsv = table();
  ecsv.field("case");
  for (const auto& ax : s.sweeps) ecsv.field(ax.label);
  ecsv.field("X").field("runs");
  for (const auto& q : ensemble_quantities())
    for (const char* part : {"", "_err", "_err_blocks", "_err_between"}) ecsv.field(std::string(q.name) + part);
  ecsv.end_row();
  json jens = json::array();
  std::vector<EnsembleMean> mu_points(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Point& p = points[k];
    json jsweep = json::object();
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) jsweep[s.sweeps[a].label] = s.sweeps[a].values[p.sweep[a]];
    json je = {{"case", p.material_case}, {"sweep", jsweep}, {"X", p.X}};
    int runs = 0;
    std::vector<double> row;
    for (const auto& q : ensemble_quantities()) {
      std::vector<RunValue> vals;
      for (std::size_t i : p.members)
        if (data[i].finished()) vals.push_back(run_value(data[i].res, q));
      const EnsembleMean e = ensemble_mean(vals);
      runs = std::max(runs, e.runs);
      if (std::string(q.name) == "mu") mu_points[k] = e;
      row.insert(row.end(), {e.mean, e.err, e.err_blocks, e.err_between});
      je[q.name] = {{"mean", num_json(e.mean)}, {"err", num_json(e.err)}, {"err_blocks", num_json(e.err_blocks)},
                    {"err_between", num_json(e.err_between)}, {"runs", e.runs}};
    }
    je["runs"] = runs;
    ecsv.field(p.material_case);
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) ecsv.field(join(s.sweeps[a].values[p.sweep[a]], " "));
    ecsv.num(p.X).integer(runs);
    for (double x : row) ecsv.num(x);
    ecsv.end_row();
    jens.push_back(je);
  }

  // Fits of mu(X), one per material case and sweep combination, over the
  // ensemble points weighted by their errors.
  json jfits = json::array();
  csv::Table fcsv = table();
  fcsv.field("case");
  for (const auto& ax : s.sweeps) fcsv.field(ax.label);
  for (const char* h : {"quantity", "model", "mu_0", "mu_0_err", "a", "a_err", "cov_mu_0_a", "chi2", "dof", "n_points",
                        "weighted", "error_scale", "note"})
    fcsv.field(h);
  fcsv.end_row();
  std::vector<std::string> summary;
  std::set<std::pair<std::string, std::vector<int>>> groups_done;
  for (const auto& p0 : points) {
    const auto key = std::make_pair(p0.material_case, p0.sweep);
    if (!groups_done.insert(key).second) continue;
    const std::string model = mu_model(p0.material_case);
    std::vector<double> x, y, e;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (points[k].material_case != p0.material_case || points[k].sweep != p0.sweep) continue;
      x.push_back(model == "linear" ? points[k].X : points[k].X * points[k].X);
      y.push_back(mu_points[k].mean);
      e.push_back(mu_points[k].err);
    }
    const std::string formula = model == "linear" ? "mu = mu_0 + a X" : "mu = mu_0 + a X^2";
    const LineFit f = fit_line(x, y, e);
    json jsweep = json::object();
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) jsweep[s.sweeps[a].label] = s.sweeps[a].values[p0.sweep[a]];
    const double na = kNaN;
    json jf = {{"case", p0.material_case},
               {"sweep", jsweep},
               {"quantity", "mu"},
               {"model", formula},
               {"ok", f.ok},
               {"mu_0", num_json(f.ok ? f.c0 : na)},
               {"mu_0_err", num_json(f.ok ? f.c0_err : na)},
               {"a", num_json(f.ok ? f.c1 : na)},
               {"a_err", num_json(f.ok ? f.c1_err : na)},
               {"cov_mu_0_a", num_json(f.ok ? f.cov01 : na)},
               {"chi2", num_json(f.ok ? f.chi2 : na)},
               {"dof", f.dof},
               {"n_points", f.n},
               {"weighted", f.weighted},
               {"error_scale", f.scale},
               {"note", f.note}};
    jfits.push_back(jf);
    fcsv.field(p0.material_case);
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) fcsv.field(join(s.sweeps[a].values[p0.sweep[a]], " "));
    fcsv.field("mu").field(formula);
    for (double x : {f.c0, f.c0_err, f.c1, f.c1_err, f.cov01, f.chi2}) fcsv.num(f.ok ? x : na);
    fcsv.integer(f.dof).integer(f.n).integer(f.weighted ? 1 : 0).num(f.scale).field(f.note).end_row();
    std::string line = "  " + p0.material_case;
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) line += " " + s.sweeps[a].label + std::to_string(p0.sweep[a]);
    line += ": " + formula + ": ";
    if (f.ok)
      line += "mu_0 = " + fmt(f.c0) + " +- " + fmt(f.c0_err) + ", a = " + fmt(f.c1) + " +- " + fmt(f.c1_err) + " (" +
              std::to_string(f.n) + " points" + (f.weighted ? ", weighted" : ", unweighted") + ")";
    else
      line += "no fit (" + f.note + ")";
    summary.push_back(line);
  }

  json sweep_def = json::object();
  for (const auto& ax : s.sweeps) sweep_def[ax.label] = ax.values;
  json seeds_by_case = json::object();
  for (const auto& [k, v] : s.seeds_by_case) seeds_by_case[k] = v;
  json doc = {
      {"study",
       {{"name", s.name},
        {"description", s.description},
        {"base", s.base},
        {"X", s.X},
        {"cases", s.cases},
        {"seeds", s.seeds},
        {"seeds_by_case", seeds_by_case},
        {"set", s.sets},
        {"sweep", sweep_def},
        {"n_cases", cases.size()},
        {"n_finished", finished}}},
      {"units", {{"length", "m"}, {"mu", "1"}}},
      {"cases", jcases},
      {"ensemble", jens},
      {"fits", jfits},
  };
  // The case directories relative to where the document lies, so that the
  // archive's copy points into the archive wherever it is checked out.
  // In the archive's copy a case points to its archived copy when there is one.
  auto doc_for = [&](const std::string& base) {
    json d = doc;
    const bool in_archive = !s.archive.empty() && base == s.archive;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      const StudyCase& c = cases[i];
      std::string dir = data[i].dir;
      if (in_archive) {
        const std::string a = archive_dir(s, c.same_as >= 0 ? cases[static_cast<std::size_t>(c.same_as)] : c);
        if (case_state(a) == CaseState::Finished) dir = a;
      }
      d["cases"][i]["dir"] = fs::path(dir).lexically_relative(base).string();
    }
    return d;
  };
  io::write_file_atomic(s.out + "/study_results.csv", csv.text());
  io::write_json_atomic(s.out + "/study_results.json", doc_for(s.out));
  io::write_file_atomic(s.out + "/study_ensemble.csv", ecsv.text());
  io::write_file_atomic(s.out + "/study_fits.csv", fcsv.text());
  io::write_file_atomic(s.out + "/study_timing.csv", timing.text());

  for (const auto& [key, n] : missing)
    std::fprintf(stderr, "study: warning: %d finished case(s) have no %s in results.json: written as nan/null\n", n,
                 key.c_str());
  if (!unfinished.empty()) {
    std::string names;
    for (std::size_t i = 0; i < unfinished.size() && i < 6; ++i) names += (i ? ", " : "") + unfinished[i];
    if (unfinished.size() > 6) names += ", ...";
    std::fprintf(stderr, "study: warning: %zu of %zu cases not finished (%s): their rows are nan\n",
                 unfinished.size(), cases.size(), names.c_str());
  }
  std::fprintf(stderr, "study: collected %d/%zu finished cases into %s/study_results.csv, .json (ensemble in "
               "study_ensemble.csv, fits in study_fits.csv)\n",
               finished, cases.size(), s.out.c_str());
  for (const auto& l : summary) std::fprintf(stderr, "%s\n", l.c_str());

  if (plot) {
    const std::string script = io::script_path("plot_study.py");
    if (!fs::exists(script)) {
      std::fprintf(stderr, "study: warning: %s not found: no figures\n", script.c_str());
    } else if (!fs::exists("/usr/bin/python3")) {
      std::fprintf(stderr, "study: warning: /usr/bin/python3 not found: no figures\n");
    } else {
      const int rc = io::run_python_script(script, s.out);
      if (rc != 0)
        std::fprintf(stderr, "study: warning: plot_study.py failed (exit %d): tables are written, figures may be missing\n",
                     rc);
    }
  }
  if (!s.archive.empty()) {
    fs::create_directories(s.archive);
    io::write_file_atomic(s.archive + "/study_results.csv", csv.text());
    io::write_json_atomic(s.archive + "/study_results.json", doc_for(s.archive));
    io::write_file_atomic(s.archive + "/study_ensemble.csv", ecsv.text());
    io::write_file_atomic(s.archive + "/study_fits.csv", fcsv.text());
    io::write_file_atomic(s.archive + "/study_timing.csv", timing.text());
    // A study with a report script draws the archive's figures itself.
    std::error_code ec;
    if (s.report.empty() && fs::is_directory(s.out + "/figures", ec))
      for (const auto& e : fs::directory_iterator(s.out + "/figures", ec))
        if (e.is_regular_file()) copy_tree_file(e.path(), fs::path(s.archive) / "figures" / e.path().filename());
    std::fprintf(stderr, "study: tables%s copied to the archive %s\n", plot && s.report.empty() ? " and figures" : "",
                 s.archive.c_str());
  }
  if (!s.report.empty()) {
    if (!fs::exists(s.report)) {
      std::fprintf(stderr, "study: warning: report script %s not found\n", s.report.c_str());
    } else {
      const int rc = io::run_python_script(s.report, s.archive.empty() ? s.out : s.archive);
      if (rc != 0) std::fprintf(stderr, "study: warning: report script %s failed (exit %d)\n", s.report.c_str(), rc);
    }
  }
  return finished;
}

}  // namespace shz::study
