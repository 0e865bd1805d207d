// `shearzone study` (issue 5): the study file, the case order, the fits, the
// Slurm scripts, collect on a fixture, and (Slow) a tiny two-case study run
// locally, interrupted, resumed, and run again as two --case-index tasks.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "../cli/cli_harness.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"
#include "run/model.hpp"
#include "setup/sample.hpp"
#include "study/fits.hpp"
#include "study/study.hpp"

namespace shz::test {
namespace {

namespace fs = std::filesystem;
namespace st = shz::study;
using nlohmann::json;

void write_text(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream f(path);
  f << text;
}

std::string source(const std::string& rel) { return std::string(SHZ_SOURCE_DIR) + "/" + rel; }

// A study file in `dir` (written as dir/NAME.toml) with `body` after the base line.
std::string study_file(const std::string& dir, const std::string& body, const std::string& name = "s") {
  const std::string p = dir + "/" + name + ".toml";
  write_text(p, "base = \"" + tiny_config() + "\"\nout = \"" + dir + "/study\"\n" + body);
  return p;
}

std::string load_error(const std::string& text) {
  const std::string dir = fresh_dir("studyerr");
  fs::create_directories(dir);
  write_text(dir + "/bad.toml", text);
  try {
    st::load_study(dir + "/bad.toml");
  } catch (const io::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

// --------------------------------------------------------------- study file

TEST(StudyFile, PresetsEnumerateThePapersThirtyFiveRuns) {
  for (const char* preset : {"configs/study-paper.toml", "configs/study-laptop.toml"}) {
    SCOPED_TRACE(preset);
    const std::string out = fresh_dir("preset");
    const st::StudySpec s = st::load_study(source(preset), out);
    const auto cases = st::enumerate_cases(s);
    ASSERT_EQ(cases.size(), 35u);
    const std::vector<double> X = {0, 0.05, 0.25, 0.5, 0.75, 0.85, 1};
    EXPECT_EQ(s.X, X);
    EXPECT_EQ(s.cases, st::material_cases());
    // Case-major order: index = case * 7 + X.
    for (const auto& c : cases) {
      EXPECT_EQ(c.material_case, st::material_cases()[c.index / 7]);
      EXPECT_EQ(c.X, X[c.index % 7]);
    }
    EXPECT_EQ(cases[0].name, "real_X0");
    EXPECT_EQ(cases[10].name, "E_soft_mu_real_X0.5");
    EXPECT_EQ(cases[34].name, "E_real_mu_hard_X1");
    EXPECT_EQ(st::case_dir(s, cases[3]), out + "/cases/real_X0.5");
    // Every case's config loads, with the study's X and case applied.
    for (const auto& c : cases) {
      const st::CasePlan p = st::plan_case(s, c, false);
      EXPECT_EQ(p.action, st::CasePlan::Fresh);
      const SimConfig cfg = io::load_config_file(s.base_path, c.overrides);
      EXPECT_EQ(cfg.sample.X, c.X);
      EXPECT_EQ(material_case_name(cfg.sample.material_case), c.material_case);
    }
    const SimConfig c0 = io::load_config_file(s.base_path, cases[0].overrides);
    if (std::string(preset).find("paper") != std::string::npos) {
      EXPECT_EQ(c0.cell.wedge_angle_deg, 360);
      EXPECT_EQ(c0.run.lambda_end, 104);
    } else {
      EXPECT_EQ(c0.cell.wedge_angle_deg, 30);
      EXPECT_GE(c0.analysis.lambda_window_begin, 1.0);  // past the transient of the velocity field
    }
  }
}

TEST(StudyFile, SeedsAndSweepsMultiplyInTheDocumentedOrder) {
  const std::string dir = fresh_dir("sweep");
  const std::string p = study_file(dir,
                                   "X = [0, 1]\ncases = [\"real\", \"E_real_mu_hard\"]\nseeds = [3, 4]\n"
                                   "set = [\"run.lambda_end=0.3\"]\n"
                                   "[sweep]\nwidth = [\"analysis.width=1 mm\", \"analysis.width=2 mm\"]\n"
                                   "floor = [[\"cell.floor=rough\"], [\"cell.floor=smooth\", \"walls.friction=0.1\"]]\n");
  const st::StudySpec s = st::load_study(p);
  ASSERT_EQ(s.sweeps.size(), 2u);
  EXPECT_EQ(s.sweeps[0].label, "width");  // file order, not toml++'s key order
  const auto cases = st::enumerate_cases(s);
  ASSERT_EQ(cases.size(), 2u * 2 * 2 * 2 * 2);
  // index = (((case * nX + x) * nSeeds + seed) * nWidth + width) * nFloor + floor
  const auto& c = cases[((1 * 2 + 1) * 2 + 0) * 4 + 1 * 2 + 0];
  EXPECT_EQ(c.name, "E_real_mu_hard_X1_s3_width1_floor0");
  EXPECT_EQ(c.overrides, (std::vector<std::string>{"run.lambda_end=0.3", "analysis.width=2 mm", "cell.floor=rough",
                                                   "sample.X=1.0", "sample.case=\"E_real_mu_hard\"",
                                                   "sample.seed=3"}));
  EXPECT_EQ(cases[1].sweep, (std::vector<int>{0, 1}));
}

TEST(StudyFile, BadInputNamesFileLineAndKey) {
  const std::string base = "base = \"" + tiny_config() + "\"\n";
  struct Case {
    std::string text, expect;
  };
  const std::vector<Case> bad = {
      {base + "X = [0]\ncasess = [\"real\"]\n", "bad.toml:3: unknown key 'casess' (did you mean 'cases'?)"},
      {base + "X = [0, 1.5]\n", "bad.toml:2: X[1]: 1.5 must be in [0, 1]"},
      {base + "X = [0.5, 0.5]\n", "X[1]: 0.5 is listed twice"},
      {base + "X = []\n", "X: must not be empty"},
      {base + "X = [\"0.5\"]\n", "bad.toml:2: X[0]: '0.5' is a string, expected a number"},
      {base + "X = [0]\njobs = \"2\"\n", "bad.toml:3: jobs: '2' is a string, expected an integer"},
      {base + "X = [0]\nslurm = 4\n", "bad.toml:3: slurm: 4 is an integer, expected a table [slurm]"},
      {base + "X = [0]\n[slurm]\nsbatch = [\"constraint=avx2\"]\n", "bad.toml:4: slurm.sbatch: 'constraint=avx2' must be an sbatch option"},
      {base + "X = [0]\ncases = [\"E_soft_mu_reel\"]\n", "did you mean \"E_soft_mu_real\"?"},
      {base + "X = [0]\nset = [\"sample.X=0.3\"]\n", "set[0]: 'sample.X=0.3': sample.X is the study's X list"},
      {base + "X = [0]\nseeds = [1]\nset = [\"sample.seed=2\"]\n", "sample.seed conflicts with the study's seeds"},
      {base + "X = [0]\nset = [\"run.lambda_end\"]\n", "must be section.key=value"},
      {base + "X = [0]\njobs = 0\n", "bad.toml:3: jobs: 0 must be >= 1"},
      {base + "X = [0]\nseeds = [-1]\n", "seeds[0]: -1 must be >= 0"},
      {base + "X = [0]\n[sweep]\n\"a b\" = [\"run.lambda_end=1\"]\n", "sweep.a b: the axis name may hold only"},
      {base + "X = [0]\n[slurm]\ntime = \"forever\"\n", "slurm.time: 'forever' is not a Slurm time"},
      {base + "X = [0]\n[slurm]\ncpu_per_task = 4\n", "unknown key 'slurm.cpu_per_task' (did you mean 'slurm.cpus_per_task'?)"},
      {"X = [0]\n", "base: missing"},
      {"base = \"nope.toml\"\nX = [0]\n", "bad.toml:1: base: 'nope.toml' not found"},
      {base + "cases = [\"real\"]\n", "X: missing"},
      {base + "X = [0\n", "TOML syntax error"},
  };
  for (const auto& b : bad) {
    const std::string msg = load_error(b.text);
    EXPECT_NE(msg.find(b.expect), std::string::npos) << "input:\n" << b.text << "message: " << msg;
  }
}

TEST(StudyFile, BadCaseConfigIsRefusedBeforeAnythingRuns) {
  const std::string dir = fresh_dir("badcase");
  const std::string p = study_file(dir, "X = [0]\nset = [\"cell.outer_radus=40 mm\"]\n");
  const CmdResult r = run_cli("study " + p);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("case 0 (real_X0)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("did you mean 'cell.outer_radius'"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/study/cases/real_X0"));
  const CmdResult idx = run_cli("study " + study_file(dir, "X = [0]\n", "ok") + " --case-index 5");
  EXPECT_EQ(idx.code, 2) << idx.out;
  EXPECT_NE(idx.out.find("indices 0 to 0"), std::string::npos) << idx.out;
}

// --------------------------------------------------------------- fits

TEST(StudyFits, RecoversLineAndWeightedErrors) {
  // mu = 0.14 + 0.18 X^2 exactly: fit in f = X^2.
  std::vector<double> X = {0, 0.05, 0.25, 0.5, 0.75, 0.85, 1}, f, y, e;
  for (double x : X) {
    f.push_back(x * x);
    y.push_back(0.14 + 0.18 * x * x);
    e.push_back(0.01);
  }
  st::LineFit fit = st::fit_line(f, y, e);
  ASSERT_TRUE(fit.ok) << fit.note;
  EXPECT_TRUE(fit.weighted);
  EXPECT_NEAR(fit.c0, 0.14, 1e-12);
  EXPECT_NEAR(fit.c1, 0.18, 1e-12);
  EXPECT_EQ(fit.n, 7);
  EXPECT_EQ(fit.dof, 5);
  // Errors from the weights (chi2 = 0 < dof: no scaling):
  // var(c1) = S / (S Sxx - Sx^2), var(c0) = Sxx / (S Sxx - Sx^2), S = sum w.
  double S = 0, Sx = 0, Sxx = 0;
  for (double v : f) {
    S += 1e4;
    Sx += 1e4 * v;
    Sxx += 1e4 * v * v;
  }
  const double D = S * Sxx - Sx * Sx;
  EXPECT_NEAR(fit.c1_err, std::sqrt(S / D), 1e-12);
  EXPECT_NEAR(fit.c0_err, std::sqrt(Sxx / D), 1e-12);
  EXPECT_EQ(fit.scale, 1);

  // Scatter beyond the error bars scales the errors by sqrt(chi2/dof).
  std::vector<double> y2 = y;
  for (std::size_t i = 0; i < y2.size(); ++i) y2[i] += (i % 2 ? 0.03 : -0.03);
  const st::LineFit s2 = st::fit_line(f, y2, e);
  ASSERT_TRUE(s2.ok);
  EXPECT_GT(s2.scale, 1);
  EXPECT_NEAR(s2.scale, s2.chi2 / s2.dof, 1e-12);

  // One missing error: unweighted; NaN values are left out.
  e[2] = std::nan("");
  y[4] = std::nan("");
  const st::LineFit u = st::fit_line(f, y, e);
  ASSERT_TRUE(u.ok);
  EXPECT_FALSE(u.weighted);
  EXPECT_EQ(u.n, 6);
  EXPECT_NEAR(u.c1, 0.18, 1e-12);
  EXPECT_NEAR(u.c1_err, 0, 1e-12);  // exact data: zero residuals

  EXPECT_FALSE(st::fit_line({0.5}, {0.2}, {0.01}).ok);
  EXPECT_FALSE(st::fit_line({0.5, 0.5}, {0.2, 0.3}, {0.01, 0.01}).ok);
  EXPECT_EQ(st::mu_model("real"), "quadratic");
  EXPECT_EQ(st::mu_model("E_hard_mu_real"), "quadratic");
  EXPECT_EQ(st::mu_model("E_real_mu_soft"), "linear");
}

// --------------------------------------------------------------- slurm

TEST(StudySlurm, RanksPerCaseRunTheTaskUnderSrun) {
  // [slurm] ranks = 3: each array task is 3 Slurm tasks (MPI ranks) running
  // the one case together through srun (docs/cluster.md).
  const std::string dir = fresh_dir("slurm_ranks");
  const std::string p = study_file(dir, "X = [0]\n[slurm]\nranks = 3\ncpus_per_task = 2\n");
  ASSERT_EQ(run_cli("study " + p + " --slurm").code, 0);
  const std::string a = read_file(dir + "/study/slurm/array.sbatch");
  EXPECT_NE(a.find("#SBATCH --ntasks=3\n"), std::string::npos) << a;
  EXPECT_NE(a.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << a;
  EXPECT_NE(a.find("exec srun --ntasks=3 "), std::string::npos) << a;
  EXPECT_EQ(std::system(("bash -n " + dir + "/study/slurm/array.sbatch").c_str()), 0);
  // One rank (the default) keeps the plain exec.
  const std::string q = study_file(dir, "X = [0]\n", "one");
  ASSERT_EQ(run_cli("study " + q + " --out " + dir + "/one --slurm").code, 0);
  const std::string b = read_file(dir + "/one/slurm/array.sbatch");
  EXPECT_NE(b.find("#SBATCH --ntasks=1\n"), std::string::npos) << b;
  EXPECT_EQ(b.find("srun"), std::string::npos) << b;
  EXPECT_NE(load_error("base = \"" + tiny_config() + "\"\nX = [0]\n[slurm]\nranks = 0\n").find("slurm.ranks"),
            std::string::npos);
}

TEST(StudySlurm, ArraySizeEqualsNumberOfCases) {
  const std::string dir = fresh_dir("slurm");
  const std::string p = study_file(dir, "X = [0]\ncases = [\"real\", \"E_real_mu_hard\"]\n[slurm]\ncpus_per_task = 3\n"
                                        "time = \"2:00:00\"\npartition = \"short\"\nsetup = [\"module load hdf5\"]\n");
  const CmdResult r = run_cli("study " + p + " --slurm");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string a = read_file(dir + "/study/slurm/array.sbatch");
  EXPECT_NE(a.find("#SBATCH --array=0-1\n"), std::string::npos) << a;
  EXPECT_NE(a.find("#SBATCH --cpus-per-task=3\n"), std::string::npos) << a;
  EXPECT_NE(a.find("#SBATCH --time=2:00:00\n"), std::string::npos) << a;
  EXPECT_NE(a.find("#SBATCH --partition=short\n"), std::string::npos) << a;
  EXPECT_NE(a.find("module load hdf5\n"), std::string::npos) << a;
  EXPECT_NE(a.find("--case-index \"$SLURM_ARRAY_TASK_ID\""), std::string::npos) << a;
  EXPECT_NE(a.find("--threads \"${SLURM_CPUS_PER_TASK:-1}\""), std::string::npos) << a;
  EXPECT_NE(a.find(fs::absolute(p).string()), std::string::npos) << a;
  const std::string c = read_file(dir + "/study/slurm/collect.sbatch");
  EXPECT_NE(c.find(" --collect"), std::string::npos) << c;
  const std::string sub = read_file(dir + "/study/slurm/submit.sh");
  EXPECT_NE(sub.find("jid=$(sbatch --parsable array.sbatch)"), std::string::npos) << sub;
  EXPECT_NE(sub.find("--dependency=afterany:$jid collect.sbatch"), std::string::npos) << sub;
  for (const char* f : {"array.sbatch", "collect.sbatch", "submit.sh"})
    EXPECT_EQ(std::system(("bash -n " + dir + "/study/slurm/" + f).c_str()), 0) << f;  // valid shell
  EXPECT_TRUE(fs::is_directory(dir + "/study/slurm/logs"));
  // submit.sh against a stand-in sbatch: the array first, then collect depending on it.
  const std::string calls = dir + "/sbatch_calls.txt";
  write_text(dir + "/bin/sbatch", "#!/bin/bash\necho \"$*\" >> " + calls + "\necho \"$(( 1000 + $(wc -l < " + calls +
                                      ") ))\"\n");
  fs::permissions(dir + "/bin/sbatch", fs::perms::owner_all);
  ASSERT_EQ(std::system(("PATH=" + dir + "/bin:$PATH bash " + dir + "/study/slurm/submit.sh > /dev/null").c_str()), 0);
  EXPECT_EQ(read_file(calls), "--parsable array.sbatch\n--parsable --dependency=afterany:1001 collect.sbatch\n");

  // The paper's study: 35 array tasks.
  const CmdResult pr = run_cli("study " + source("configs/study-paper.toml") + " --out " + dir + "/paper --slurm");
  ASSERT_EQ(pr.code, 0) << pr.out;
  EXPECT_NE(read_file(dir + "/paper/slurm/array.sbatch").find("#SBATCH --array=0-34\n"), std::string::npos);
}

// --------------------------------------------------------------- collect

// A finished case directory with the results.json keys collect reads.
void fake_case(const std::string& dir, const std::string& mcase, double X, double mu, double mu_err) {
  json j = {{"filling_height", 0.02},
            {"particles", {{"A", 100}, {"B", 50}, {"total", 150}}},
            {"cell", {{"outer_radius", 0.075}, {"split_radius", 0.0476}, {"omega", 0.52}, {"wedge_angle", 30.0}}},
            {"sample", {{"X", X}, {"case", mcase}, {"seed", 5}}},
            {"wall_seconds", 12.5},
            {"final_state_digest", std::string(1, 'd') + std::to_string(static_cast<int>(X * 100))},
            {"shear_band", {{"z_top", 0.016}, {"R_c", 0.044 - 0.001 * X}, {"R_c_err", 1e-4}, {"W", 0.006 + 0.001 * X},
                            {"W_err", 2e-4}, {"r2", 0.99}, {"valid", true}}},
            {"friction", {{"mu", mu}, {"mu_err", mu_err}, {"n_points", 40}}},
            {"segregation", {{"A", {{"mean_r", 0.04}, {"mean_z", 0.009}}}, {"B", {{"mean_r", 0.0404}, {"mean_z", nullptr}}}}}};
  fs::create_directories(dir);
  write_text(dir + "/results.json", j.dump(2));
  // profile.csv and fields.csv for the figures: an erf band at R_c(z).
  std::string prof = "z[m],R_c[m],R_c_err[m],W[m],W_err[m],r2,valid\n";
  std::string fields = "r[m],z[m],density[kg/m^3],omega[rad/s]\n";
  for (int iz = 0; iz < 12; ++iz) {
    const double z = (iz + 0.5) * 2e-3, Rc = 0.0476 - 0.004 * z / 0.02, W = 0.003 + 0.003 * z / 0.02;
    prof += std::to_string(z) + "," + std::to_string(Rc) + ",1e-4," + std::to_string(W) + ",2e-4,0.99," +
            (z < 0.02 && z > 0.002 ? "1" : "0") + "\n";
    for (int ir = 0; ir < 38; ++ir) {
      const double r = (ir + 0.5) * 2e-3;
      fields += std::to_string(r) + "," + std::to_string(z) + "," + (z < 0.02 ? "600" : "0") + "," +
                std::to_string(0.52 * (0.5 - 0.5 * std::erf((r - Rc) / W))) + "\n";
    }
  }
  write_text(dir + "/profile.csv", prof);
  write_text(dir + "/fields.csv", fields);
}

// Splits study_results.csv into rows of fields (no quoted commas in these tables).
std::vector<std::vector<std::string>> csv_rows(const std::string& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_file(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string x;
    while (std::getline(ls, x, ',')) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.push_back("");
    rows.push_back(f);
  }
  return rows;
}

std::size_t col(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

TEST(StudyCollect, FixtureGivesTablesAndTheFitsOfSpec7) {
  const std::string dir = fresh_dir("collect");
  const std::string p =
      study_file(dir, "X = [0, 0.5, 0.75, 1]\ncases = [\"real\", \"E_real_mu_hard\", \"E_soft_mu_real\"]\n");
  const std::vector<double> X = {0, 0.5, 0.75, 1};
  for (double x : X) {
    char xs[16];
    std::snprintf(xs, sizeof xs, "%g", x);
    fake_case(dir + "/study/cases/real_X" + xs, "real", x, 0.14 + 0.18 * x * x, 0.005);
    fake_case(dir + "/study/cases/E_real_mu_hard_X" + xs, "E_real_mu_hard", x, 0.12 + 0.2 * x, 0.004);
  }
  // E_soft_mu_real: one finished case only, one interrupted (checkpoint, no digest).
  fake_case(dir + "/study/cases/E_soft_mu_real_X0", "E_soft_mu_real", 0, 0.13, 0.005);
  fs::create_directories(dir + "/study/cases/E_soft_mu_real_X0.5/checkpoints");
  write_text(dir + "/study/cases/E_soft_mu_real_X0.5/checkpoints/ckpt_000000000100.h5", "x");
  write_text(dir + "/study/cases/E_soft_mu_real_X0.5/results.json", "{\"filling_height\": 0.02}");

  const CmdResult r = run_cli("study " + p + " --collect --no-plot");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("3 of 12 cases not finished"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("have no"), std::string::npos) << r.out;  // a null is a NaN the run wrote, not a missing key
  const auto rows = csv_rows(dir + "/study/study_results.csv");
  ASSERT_EQ(rows.size(), 13u);
  const auto& h = rows[0];
  EXPECT_EQ(rows[1][col(h, "name")], "real_X0");
  EXPECT_EQ(rows[2][col(h, "X")], "0.5");
  EXPECT_EQ(std::stod(rows[2][col(h, "mu")]), 0.14 + 0.18 * 0.5 * 0.5);
  EXPECT_EQ(std::stod(rows[2][col(h, "W[m]")]), 0.006 + 0.001 * 0.5);
  EXPECT_EQ(rows[2][col(h, "band_valid")], "1");
  EXPECT_EQ(rows[2][col(h, "N_B")], "50");
  EXPECT_EQ(rows[2][col(h, "status")], "finished");
  EXPECT_EQ(rows[2][col(h, "final_state_digest")], "d50");
  EXPECT_EQ(rows[10][col(h, "status")], "interrupted");
  EXPECT_EQ(rows[10][col(h, "H[m]")], "nan");  // an unfinished run's numbers are not results
  EXPECT_EQ(rows[11][col(h, "status")], "not started");

  const json j = io::read_json(dir + "/study/study_results.json");
  ASSERT_EQ(j["cases"].size(), 12u);
  EXPECT_EQ(j["cases"][1]["friction"]["mu"].get<double>(), 0.14 + 0.18 * 0.5 * 0.5);
  EXPECT_TRUE(j["cases"][1]["segregation"]["B"]["mean_z"].is_null());
  EXPECT_TRUE(j["cases"][11]["shear_band"]["W"].is_null());
  ASSERT_EQ(j["fits"].size(), 3u);
  const json& fr = j["fits"][0];
  EXPECT_EQ(fr["case"], "real");
  EXPECT_EQ(fr["model"], "mu = mu_0 + a X^2");
  EXPECT_NEAR(fr["mu_0"].get<double>(), 0.14, 1e-12);
  EXPECT_NEAR(fr["a"].get<double>(), 0.18, 1e-12);
  EXPECT_TRUE(fr["weighted"].get<bool>());
  EXPECT_GT(fr["a_err"].get<double>(), 0);
  const json& fl = j["fits"][1];
  EXPECT_EQ(fl["model"], "mu = mu_0 + a X");
  EXPECT_NEAR(fl["mu_0"].get<double>(), 0.12, 1e-12);
  EXPECT_NEAR(fl["a"].get<double>(), 0.2, 1e-12);
  EXPECT_FALSE(j["fits"][2]["ok"].get<bool>());  // one point
  const auto fits = csv_rows(dir + "/study/study_fits.csv");
  ASSERT_EQ(fits.size(), 4u);
  EXPECT_EQ(fits[1][0], "real");
  EXPECT_TRUE(fs::exists(dir + "/study/study_timing.csv"));

  // The figures, where Debian's matplotlib is there.
  if (std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "no /usr/bin/python3 with matplotlib: figures not checked";
  const CmdResult pl = run_cli("study " + p + " --collect");
  ASSERT_EQ(pl.code, 0) << pl.out;
  for (const char* f : {"W_Rc_real", "W_Rc_cases", "mu", "band_profiles", "omega_maps"}) {
    EXPECT_TRUE(fs::exists(dir + "/study/figures/" + std::string(f) + ".png")) << f << "\n" << pl.out;
    EXPECT_TRUE(fs::exists(dir + "/study/figures/" + std::string(f) + ".pdf")) << f;
  }
  EXPECT_EQ(pl.out.find("failed"), std::string::npos) << pl.out;
}

// The protocol study (issue 27): the real case with 3 seeds, the others with 1,
// and the identical models of X = 0 and X = 1 run once.
TEST(StudyFile, ProtocolSeedsByCaseAndIdenticalModelsRunOnce) {
  const std::string out = fresh_dir("protocol");
  const st::StudySpec s = st::load_study(source("configs/study-protocol.toml"), out);
  const auto cases = st::enumerate_cases(s);
  ASSERT_EQ(cases.size(), 7u * 3 + 4 * 7);  // real: 7 X x 3 seeds; 4 cases x 7 X x 1 seed
  EXPECT_EQ(cases[0].name, "real_X0_s1");
  EXPECT_EQ(cases[2].name, "real_X0_s3");
  EXPECT_EQ(cases[20].name, "real_X1_s3");
  EXPECT_EQ(cases[21].name, "E_soft_mu_real_X0_s1");
  EXPECT_EQ(s.archive, fs::weakly_canonical(source("docs/results/protocol")).string());
  std::vector<std::pair<std::string, std::string>> shared;
  for (const auto& c : cases)
    if (c.same_as >= 0) shared.emplace_back(c.name, cases[static_cast<std::size_t>(c.same_as)].name);
  // SPEC §5: at X = 0 only species A exists, whose material the E_soft and
  // mu_soft cases leave as real; at X = 1 only B, which E_hard and mu_hard leave.
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"E_soft_mu_real_X0_s1", "real_X0_s1"}, {"E_hard_mu_real_X1_s1", "real_X1_s1"},
      {"E_real_mu_soft_X0_s1", "real_X0_s1"}, {"E_real_mu_hard_X1_s1", "real_X1_s1"}};
  EXPECT_EQ(shared, expected);
  // Different models stay apart: A at E = 5 MPa, or A at mu = 0.2.
  const auto cfg = [&](const st::StudyCase& c) { return io::load_config_file(s.base_path, c.overrides); };
  EXPECT_NE(run::model_fingerprint(cfg(cases[0])), run::model_fingerprint(cfg(cases[28])));  // E_hard_mu_real_X0
  EXPECT_NE(run::model_fingerprint(cfg(cases[0])), run::model_fingerprint(cfg(cases[42])));  // E_real_mu_hard_X0
  EXPECT_NE(run::model_fingerprint(cfg(cases[0])), run::model_fingerprint(cfg(cases[1])));   // another seed
  for (const char* f : {"configs/study-protocol-full.toml", "configs/study-protocol-restitution.toml"}) {
    const st::StudySpec o = st::load_study(source(f), out);
    for (const auto& c : st::enumerate_cases(o)) EXPECT_EQ(st::plan_case(o, c, false).action, st::CasePlan::Fresh) << f;
  }
}

TEST(StudyFile, SeedsByCaseMustNameAStudyCase) {
  EXPECT_NE(load_error("base = \"" + tiny_config() + "\"\nX = [0]\ncases = [\"real\"]\n[seeds_by_case]\nE_soft_mu_real = [1]\n")
                .find("seeds_by_case.E_soft_mu_real: 'E_soft_mu_real' is not one of the study's cases"),
            std::string::npos);
  EXPECT_NE(load_error("base = \"" + tiny_config() + "\"\nX = [0]\nreuse_identical = 1\n").find("bad.toml:3: reuse_identical: 1 is an integer, expected true or false"),
            std::string::npos);
}

// Three seeds of one point with block errors: the ensemble mean is the mean of
// the runs' values, its error the larger of the propagated block errors and
// the runs' scatter (docs/analysis.md, "Error bars"); a case whose directory
// is gone is read from the archive, and the archive's tables point into it.
TEST(StudyCollect, EnsemblePoolsSeedsAndTheArchiveReplacesGoneRuns) {
  const std::string dir = fresh_dir("ensemble");
  const std::string p = study_file(dir, "X = [0.5]\nseeds = [1, 2, 3]\narchive = \"" + dir + "/archive\"\n");
  const double W[] = {0.0090, 0.0094, 0.0098}, Wb[] = {1e-4, 1e-4, 1e-4};
  for (int k = 0; k < 3; ++k) {
    const std::string c = dir + "/study/cases/real_X0.5_s" + std::to_string(k + 1);
    fake_case(c, "real", 0.5, 0.19 + 0.01 * k, 0.001);
    json j = io::read_json(c + "/results.json");
    j["shear_band"]["W"] = W[k];
    j["shear_band"]["W_block_err"] = Wb[k];
    j["friction"]["mu_block_err"] = 0.02;
    write_text(c + "/results.json", j.dump(2));
  }
  ASSERT_EQ(run_cli("study " + p + " --collect --no-plot").code, 0);
  const auto rows = csv_rows(dir + "/study/study_ensemble.csv");
  ASSERT_EQ(rows.size(), 2u);
  const auto& h = rows[0];
  EXPECT_EQ(rows[1][col(h, "runs")], "3");
  EXPECT_NEAR(std::stod(rows[1][col(h, "W")]), 0.0094, 1e-15);
  // Scatter: sd 0.0004 / sqrt 3 = 2.31e-4 > propagated sqrt(3e-8)/3 = 5.77e-5.
  EXPECT_NEAR(std::stod(rows[1][col(h, "W_err_blocks")]), std::sqrt(3e-8) / 3, 1e-15);
  EXPECT_NEAR(std::stod(rows[1][col(h, "W_err")]), 0.0004 / std::sqrt(3.0), 1e-15);
  // mu: scatter sd 0.01 / sqrt 3 = 0.00577 < propagated 0.02 / sqrt 3 = 0.01155.
  EXPECT_NEAR(std::stod(rows[1][col(h, "mu_err")]), 0.02 / std::sqrt(3.0), 1e-15);

  // Nothing was archived by collect itself (the scheduler archives a run as it
  // finishes); archive the three, then lose the run directories.
  const st::StudySpec s = st::load_study(p);
  for (const auto& c : st::enumerate_cases(s)) st::archive_case(s, c);
  const std::string before = read_file(dir + "/study/study_results.csv");
  fs::remove_all(dir + "/study");
  ASSERT_EQ(run_cli("study " + p + " --collect --no-plot").code, 0);
  EXPECT_EQ(read_file(dir + "/study/study_results.csv"), before);
  EXPECT_EQ(read_file(dir + "/archive/study_results.csv"), before);
  const json j = io::read_json(dir + "/archive/study_results.json");
  EXPECT_EQ(j["cases"][0]["dir"], "cases/real_X0.5_s1");
  const CmdResult l = run_cli("study " + p + " --list");
  EXPECT_NE(l.out.find("finished (archive)"), std::string::npos) << l.out;
}

TEST(StudyCollect, AReusedPointPoolsEverySeedOfItsModel) {
  // E_soft_mu_real at X = 0 is real's model at X = 0 (all particles soft,
  // SPEC §5): its one listed seed reuses real_X0_s1, and its ensemble is all
  // three of real's seeds there, not that one run.
  const std::string dir = fresh_dir("reused_point");
  const std::string p = study_file(dir, "X = [0]\ncases = [\"real\", \"E_soft_mu_real\"]\nseeds = [1]\n"
                                        "[seeds_by_case]\nreal = [1, 2, 3]\n");
  const double W[] = {0.0080, 0.0084, 0.0091};
  for (int k = 0; k < 3; ++k) {
    const std::string c = dir + "/study/cases/real_X0_s" + std::to_string(k + 1);
    fake_case(c, "real", 0, 0.13, 0.002);
    json j = io::read_json(c + "/results.json");
    j["shear_band"]["W"] = W[k];
    write_text(c + "/results.json", j.dump(2));
  }
  ASSERT_EQ(run_cli("study " + p + " --collect --no-plot").code, 0);
  const auto rows = csv_rows(dir + "/study/study_ensemble.csv");
  ASSERT_EQ(rows.size(), 3u);
  const auto& h = rows[0];
  for (std::size_t r = 1; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r][col(h, "runs")], "3") << rows[r][col(h, "case")];
    EXPECT_NEAR(std::stod(rows[r][col(h, "W")]), (0.0080 + 0.0084 + 0.0091) / 3, 1e-15);
  }
  EXPECT_EQ(rows[1][col(h, "W_err")], rows[2][col(h, "W_err")]);
}

// --------------------------------------------------------------- slow: real runs

// Two samples of tiny.toml's soft-only cell (the friction-varying cases would
// overload its soft particles at its time step).
const char* kTinyStudy = "X = [0]\nseeds = [5, 6]\nset = [\"run.lambda_end=0.3\", "
                         "\"analysis.lambda_window=[0.1, 0.3]\"]\n";

// Every row of study_results.csv equals its case's results.json.
void expect_rows_match_results(const std::string& study_dir, std::size_t n) {
  const auto rows = csv_rows(study_dir + "/study_results.csv");
  ASSERT_EQ(rows.size(), n + 1);
  const auto& h = rows[0];
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::string name = rows[i][col(h, "name")];
    const json res = io::read_json(study_dir + "/cases/" + name + "/results.json");
    EXPECT_EQ(rows[i][col(h, "status")], "finished");
    EXPECT_EQ(rows[i][col(h, "final_state_digest")], res["final_state_digest"].get<std::string>());
    // The study's axes reached the run.
    EXPECT_EQ(rows[i][col(h, "case")], res["sample"]["case"].get<std::string>());
    EXPECT_EQ(std::stol(rows[i][col(h, "seed")]), res["sample"]["seed"].get<long>());
    EXPECT_EQ(std::stod(rows[i][col(h, "X")]), res["sample"]["X"].get<double>());
    auto num = [&](const std::string& column, const json& v) {
      const std::string cell = rows[i][col(h, column)];
      if (v.is_null()) {
        EXPECT_EQ(cell, "nan") << column;
      } else {
        EXPECT_EQ(std::stod(cell), v.get<double>()) << column << " of " << name;
      }
    };
    num("N_A", res["particles"]["A"]);
    num("H[m]", res["filling_height"]);
    if (res.contains("shear_band")) {
      num("W[m]", res["shear_band"]["W"]);
      num("W_err[m]", res["shear_band"]["W_err"]);
      num("R_c[m]", res["shear_band"]["R_c"]);
      num("R_c_err[m]", res["shear_band"]["R_c_err"]);
      num("z_top[m]", res["shear_band"]["z_top"]);
    }
    if (res.contains("friction")) {
      num("mu", res["friction"]["mu"]);
      num("mu_err", res["friction"]["mu_err"]);
    }
  }
}

TEST(StudySlow, InterruptedLocalRunResumesAndCollects) {
  const std::string dir = fresh_dir("local");
  const std::string p = study_file(dir, kTinyStudy);
  const std::string c0 = dir + "/study/cases/real_X0_s5", c1 = dir + "/study/cases/real_X0_s6";
  const std::string log = dir + "/first.log";
  const pid_t pid = spawn_cli({"study", p, "--jobs", "1", "--threads", "1", "--no-plot"}, log);
  // Once the first case finished and the second is shearing (its results.json
  // is written at the end of its preparation), stop the study.
  ASSERT_TRUE(wait_for_file(c1 + "/results.json", pid, 300)) << read_file(log);
  EXPECT_FALSE(digest_of(c0).empty()) << read_file(log);
  kill(pid, SIGTERM);
  const int code = wait_exit(pid);
  const std::string out1 = read_file(log);
  if (code == 0) GTEST_SKIP() << "the study finished before the signal (machine too fast)";
  EXPECT_EQ(code, 130) << out1;
  EXPECT_NE(out1.find("interrupted"), std::string::npos) << out1;
  EXPECT_NE(out1.find("ETA"), std::string::npos) << out1;  // the study-level progress
  EXPECT_TRUE(digest_of(c1).empty());
  EXPECT_EQ(st::case_state(c1), st::CaseState::Interrupted);  // the child wrote its checkpoint
  EXPECT_FALSE(fs::exists(dir + "/study/study_results.csv"));
  const std::string first_results = read_file(c0 + "/results.json");

  // Rerun: the finished case is skipped, the interrupted one resumed.
  const CmdResult r = run_cli("study " + p + " --jobs 1 --threads 1 --no-plot");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 finished, 1 to resume, 0 to start"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(c0 + "/results.json"), first_results);
  EXPECT_NE(read_file(c1 + "/log.txt").find("resuming from"), std::string::npos);
  EXPECT_FALSE(digest_of(c1).empty());
  expect_rows_match_results(dir + "/study", 2);
  const json j = io::read_json(dir + "/study/study_results.json");
  EXPECT_EQ(j["study"]["n_finished"], 2);

  // A third run has nothing to do.
  const CmdResult again = run_cli("study " + p + " --no-plot");
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("all 2 cases"), std::string::npos) << again.out;
}

TEST(StudySlow, CaseIndexTasksThenCollectGiveTheLocalTables) {
  const std::string dir = fresh_dir("byhand");
  const std::string p = study_file(dir, kTinyStudy);
  // The local run: both cases at once.
  const CmdResult local = run_cli("study " + p + " --out " + dir + "/local --jobs 2 --threads 1 --no-plot");
  ASSERT_EQ(local.code, 0) << local.out;
  EXPECT_NE(local.out.find("2 at once x 1 thread"), std::string::npos) << local.out;
  // The Slurm way, by hand: the array script's command for tasks 0 and 1, then collect.
  ASSERT_EQ(run_cli("study " + p + " --out " + dir + "/slurm --slurm").code, 0);
  EXPECT_NE(read_file(dir + "/slurm/slurm/array.sbatch").find("#SBATCH --array=0-1\n"), std::string::npos);
  // Each task as Slurm would run it: the array script with the task's environment.
  for (int k : {1, 0}) {
    const std::string cmd = "SLURM_ARRAY_TASK_ID=" + std::to_string(k) + " SLURM_CPUS_PER_TASK=1 bash " + dir +
                            "/slurm/slurm/array.sbatch > " + dir + "/task" + std::to_string(k) + ".log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << read_file(dir + "/task" + std::to_string(k) + ".log");
  }
  EXPECT_NE(read_file(dir + "/task1.log").find("case 1/2 real_X0_s6: starting"), std::string::npos)
      << read_file(dir + "/task1.log");
  const CmdResult redo = run_cli("study " + p + " --out " + dir + "/slurm --case-index 0");
  EXPECT_EQ(redo.code, 0) << redo.out;
  EXPECT_NE(redo.out.find("nothing to do"), std::string::npos) << redo.out;
  const CmdResult col = run_cli("study " + p + " --out " + dir + "/slurm --collect --no-plot");
  ASSERT_EQ(col.code, 0) << col.out;
  for (const char* f : {"study_results.csv", "study_results.json", "study_fits.csv"})
    EXPECT_EQ(read_file(dir + "/slurm/" + f), read_file(dir + "/local/" + f)) << f;
  expect_rows_match_results(dir + "/slurm", 2);
}

}  // namespace
}  // namespace shz::test

// A case's child gets the thread count it was given and no thread binding
// (several cases bound to the same places would all start on the first
// CPUs, docs/study.md); everything else passes through.
TEST(StudyLocal, ChildEnvironmentSetsThreadsAndDropsBinding) {
  setenv("OMP_PROC_BIND", "true", 1);
  setenv("OMP_PLACES", "cores", 1);
  setenv("GOMP_CPU_AFFINITY", "0-1", 1);
  setenv("OMP_NUM_THREADS", "7", 1);
  setenv("SHZ_TEST_PASSES_THROUGH", "yes", 1);
  const std::vector<std::string> env = shz::study::child_env(3);
  unsetenv("OMP_PROC_BIND");
  unsetenv("OMP_PLACES");
  unsetenv("GOMP_CPU_AFFINITY");
  unsetenv("OMP_NUM_THREADS");
  unsetenv("SHZ_TEST_PASSES_THROUGH");
  const auto count = [&](const std::string& prefix) {
    return std::count_if(env.begin(), env.end(), [&](const std::string& e) { return e.rfind(prefix, 0) == 0; });
  };
  EXPECT_EQ(count("OMP_PROC_BIND="), 0);
  EXPECT_EQ(count("OMP_PLACES="), 0);
  EXPECT_EQ(count("GOMP_CPU_AFFINITY="), 0);
  EXPECT_EQ(count("OMP_NUM_THREADS="), 1);
  EXPECT_NE(std::find(env.begin(), env.end(), "OMP_NUM_THREADS=3"), env.end());
  EXPECT_NE(std::find(env.begin(), env.end(), "SHZ_TEST_PASSES_THROUGH=yes"), env.end());
}
