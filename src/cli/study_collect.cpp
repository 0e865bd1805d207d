// `shearzone study --collect`: one row per case from its results.json, the
// fits of SPEC §7, and the figures (scripts/plot_study.py).
//
// study_results.csv/.json and study_fits.csv are a function of the cases'
// results only (no paths, clocks or host names), so a study collected after a
// local run and after the same runs as Slurm array tasks gives identical
// files. Wall times go to study_timing.csv.
#include <sys/wait.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "cli/python_script.hpp"
#include "cli/study.hpp"
#include "cli/study_fits.hpp"
#include "io/atomic_file.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"

#ifndef SHZ_SOURCE_DIR
#define SHZ_SOURCE_DIR "."
#endif

namespace shz::cli::study {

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

std::string csv_num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  // Shortest form that reads back to the same double.
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? sep : "") + v[i];
  return s;
}

// Numeric columns of study_results.csv: header, results.json path.
struct Column {
  const char* header;
  const char* path;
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

int collect(const StudySpec& s, const std::vector<StudyCase>& cases, bool plot) {
  fs::create_directories(s.out);
  std::map<std::string, int> missing;
  int finished = 0;
  std::vector<std::string> unfinished;

  json jcases = json::array();
  std::string csv = "index,name,case,X,seed";
  for (const auto& ax : s.sweeps) (csv += ',') += csv_field(ax.label);
  csv += ",status";
  for (const auto& c : numeric_columns()) csv += std::string(",") + c.header;
  csv += ",final_state_digest\n";
  std::string timing = "index,name,status,wall_seconds[s],shear_wall_seconds[s],threads,particle_steps_per_second\n";

  // Per-case values the fits need.
  std::vector<double> mu(cases.size(), kNaN), mu_err(cases.size(), kNaN);

  for (std::size_t i = 0; i < cases.size(); ++i) {
    const StudyCase& c = cases[i];
    const std::string dir = case_dir(s, c);
    const CaseState st = case_state(dir);
    json res;
    bool have = false;
    if (fs::exists(dir + "/results.json")) {
      try {
        res = io::read_json(dir + "/results.json");
        have = res.is_object();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "study: warning: %s\n", e.what());
      }
    }
    const bool fin = st == CaseState::Finished;
    if (fin) ++finished;
    else unfinished.push_back(c.name);
    // Only a finished run's numbers are results; an unfinished one's
    // results.json holds the preparation only.
    Reader r{fin && have ? &res : nullptr, fin, &missing};
    long seed = 0;
    if (c.seed) {
      seed = *c.seed;
    } else {
      try {
        seed = io::load_config_file(s.base_path, c.overrides).sample.seed;
      } catch (const std::exception&) {
      }
    }
    // CSV row.
    csv += std::to_string(c.index) + "," + csv_field(c.name) + "," + c.material_case + "," + csv_num(c.X) + "," +
           std::to_string(seed);
    json jsweep = json::object();
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) {
      const auto& v = s.sweeps[a].values[c.sweep[a]];
      (csv += ',') += csv_field(join(v, " "));
      jsweep[s.sweeps[a].label] = v;
    }
    csv += std::string(",") + state_name(st);
    std::vector<double> vals;
    for (const auto& col : numeric_columns()) {
      vals.push_back(r.num(col.path));
      (csv += ',') += csv_num(vals.back());
    }
    const std::string digest = fin && have ? r.str("final_state_digest") : "";
    (csv += ',') += digest + "\n";
    mu[i] = r.num("friction.mu");
    mu_err[i] = r.num("friction.mu_err");

    auto v = [&](const char* path) { return num_json(Reader{r.j, false, nullptr}.num(path)); };
    json jc = {
        {"index", c.index},
        {"name", c.name},
        {"case", c.material_case},
        {"X", c.X},
        {"seed", seed},
        {"sweep", jsweep},
        {"status", state_name(st)},
        {"dir", "cases/" + c.name},
        {"particles", {{"A", v("particles.A")}, {"B", v("particles.B")}}},
        {"filling_height", v("filling_height")},
        {"split_radius", v("cell.split_radius")},
        {"shear_band",
         {{"z_top", v("shear_band.z_top")},
          {"W", v("shear_band.W")},
          {"W_err", v("shear_band.W_err")},
          {"R_c", v("shear_band.R_c")},
          {"R_c_err", v("shear_band.R_c_err")},
          {"r2", v("shear_band.r2")},
          {"valid", [&]() {
             const json vv = v("shear_band.valid");
             return vv.is_number() ? json(vv.get<double>() != 0) : json(nullptr);
           }()}}},
        {"friction", {{"mu", v("friction.mu")}, {"mu_err", v("friction.mu_err")}, {"n_points", v("friction.n_points")}}},
        {"segregation",
         {{"A", {{"mean_r", v("segregation.A.mean_r")}, {"mean_z", v("segregation.A.mean_z")}}},
          {"B", {{"mean_r", v("segregation.B.mean_r")}, {"mean_z", v("segregation.B.mean_z")}}}}},
        {"final_state_digest", digest.empty() ? json(nullptr) : json(digest)},
    };
    jcases.push_back(jc);

    Reader t{have ? &res : nullptr, false, nullptr};
    timing += std::to_string(c.index) + "," + csv_field(c.name) + "," + state_name(st) + "," +
              csv_num(t.num("wall_seconds")) + "," + csv_num(t.num("shear_wall_seconds")) + "," +
              csv_num(t.num("threads")) + "," + csv_num(t.num("particle_steps_per_second")) + "\n";
  }

  // Fits of mu(X), one per material case and sweep combination (seeds pooled).
  json jfits = json::array();
  std::string fcsv = "case";
  for (const auto& ax : s.sweeps) (fcsv += ',') += csv_field(ax.label);
  fcsv += ",quantity,model,mu_0,mu_0_err,a,a_err,cov_mu_0_a,chi2,dof,n_points,weighted,error_scale,note\n";
  std::vector<std::string> summary;
  std::set<std::pair<std::string, std::vector<int>>> groups_done;
  for (const auto& c0 : cases) {
    const auto key = std::make_pair(c0.material_case, c0.sweep);
    if (!groups_done.insert(key).second) continue;
    std::vector<double> x, y, e;
    for (std::size_t i = 0; i < cases.size(); ++i) {
      if (cases[i].material_case != c0.material_case || cases[i].sweep != c0.sweep) continue;
      const std::string model = mu_model(c0.material_case);
      x.push_back(model == "linear" ? cases[i].X : cases[i].X * cases[i].X);
      y.push_back(mu[i]);
      e.push_back(mu_err[i]);
    }
    const std::string model = mu_model(c0.material_case);
    const std::string formula = model == "linear" ? "mu = mu_0 + a X" : "mu = mu_0 + a X^2";
    const LineFit f = fit_line(x, y, e);
    json jsweep = json::object();
    std::string sweep_csv;
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) {
      const auto& v = s.sweeps[a].values[c0.sweep[a]];
      jsweep[s.sweeps[a].label] = v;
      (sweep_csv += ',') += csv_field(join(v, " "));
    }
    const double na = kNaN;
    json jf = {{"case", c0.material_case},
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
    fcsv += c0.material_case + sweep_csv + ",mu," + csv_field(formula) + "," + csv_num(f.ok ? f.c0 : na) + "," +
            csv_num(f.ok ? f.c0_err : na) + "," + csv_num(f.ok ? f.c1 : na) + "," + csv_num(f.ok ? f.c1_err : na) +
            "," + csv_num(f.ok ? f.cov01 : na) + "," + csv_num(f.ok ? f.chi2 : na) + "," + std::to_string(f.dof) +
            "," + std::to_string(f.n) + "," + (f.weighted ? "1" : "0") + "," + csv_num(f.scale) + "," +
            csv_field(f.note) + "\n";
    std::string line = "  " + c0.material_case;
    for (std::size_t a = 0; a < s.sweeps.size(); ++a) line += " " + s.sweeps[a].label + std::to_string(c0.sweep[a]);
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
  json doc = {
      {"study",
       {{"name", s.name},
        {"description", s.description},
        {"base", s.base},
        {"X", s.X},
        {"cases", s.cases},
        {"seeds", s.seeds},
        {"set", s.sets},
        {"sweep", sweep_def},
        {"n_cases", cases.size()},
        {"n_finished", finished}}},
      {"units", {{"length", "m"}, {"mu", "1"}}},
      {"cases", jcases},
      {"fits", jfits},
  };
  io::write_file_atomic(s.out + "/study_results.csv", csv);
  io::write_json_atomic(s.out + "/study_results.json", doc);
  io::write_file_atomic(s.out + "/study_fits.csv", fcsv);
  io::write_file_atomic(s.out + "/study_timing.csv", timing);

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
  std::fprintf(stderr, "study: collected %d/%zu finished cases into %s/study_results.csv, .json (fits in study_fits.csv)\n",
               finished, cases.size(), s.out.c_str());
  for (const auto& l : summary) std::fprintf(stderr, "%s\n", l.c_str());

  if (plot) {
    const std::string script = script_path("plot_study.py");
    if (!fs::exists(script)) {
      std::fprintf(stderr, "study: warning: %s not found: no figures\n", script.c_str());
    } else if (!fs::exists("/usr/bin/python3")) {
      std::fprintf(stderr, "study: warning: /usr/bin/python3 not found: no figures\n");
    } else {
      const int rc = run_python_script(script, s.out);
      if (rc != 0)
        std::fprintf(stderr, "study: warning: plot_study.py failed (exit %d): tables are written, figures may be missing\n",
                     rc);
    }
  }
  return finished;
}

}  // namespace shz::cli::study
