// Config loading: defaults, presets, units, every class of bad input, --set
// overrides, and the resolved-TOML round trip that resume relies on.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

#include "io/config_loader.hpp"

using namespace shz;
using namespace shz::io;

namespace {

const std::string kSrc = SHZ_SOURCE_DIR;

SimConfig load(const std::string& text, const std::vector<std::string>& ov = {}) {
  return load_config_string(text, "test.toml", ov);
}

// The ConfigError message, or "" when the text loads.
std::string error_of(const std::string& text, const std::vector<std::string>& ov = {}) {
  try {
    load(text, ov);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(Config, EmptyTextGivesPaperDefaults) {
  const SimConfig c = load("");
  EXPECT_EQ(c.source, "test.toml");
  EXPECT_EQ(c.cell.outer_radius, 0.075);
  EXPECT_EQ(c.cell.split_radius, 0.0476);
  EXPECT_EQ(c.cell.wedge_angle_deg, 360);
  EXPECT_EQ(c.cell.inner_radius, -1);
  EXPECT_EQ(c.cell.omega, 0.52);
  EXPECT_EQ(c.cell.floor, FloorType::Rough);
  EXPECT_EQ(c.cell.gravity, 9.81);
  EXPECT_FALSE(c.walls.youngs_modulus || c.walls.poisson_ratio || c.walls.friction);
  EXPECT_EQ(c.contact.A_n, 4.1e-6);
  EXPECT_FALSE(c.contact.restitution || c.contact.restitution_speed);
  EXPECT_EQ(c.sample.material_case, MaterialCase::Real);
  EXPECT_EQ(c.run.lambda_end, 104);
  EXPECT_EQ(c.run.dt, 0);
  ASSERT_EQ(c.species.size(), 2u);
  const Species& a = c.species[0];
  const Species& b = c.species[1];
  EXPECT_EQ(a.name, "A");
  EXPECT_EQ(a.diameter, 0.0025);
  EXPECT_EQ(a.polydispersity, 0.08);
  EXPECT_EQ(a.density, 1017);
  EXPECT_EQ(a.material.youngs_modulus, 50e3);
  EXPECT_EQ(a.material.poisson_ratio, 0.4);
  EXPECT_EQ(a.material.friction, 0.005);
  EXPECT_EQ(b.name, "B");
  EXPECT_EQ(b.diameter, 0.003);
  EXPECT_EQ(b.polydispersity, 0.08);
  EXPECT_EQ(b.density, 1017);
  EXPECT_EQ(b.material.youngs_modulus, 5e6);
  EXPECT_EQ(b.material.poisson_ratio, 0.4);
  EXPECT_EQ(b.material.friction, 0.2);
  EXPECT_TRUE(config_differences(c, default_sim_config()).empty());
}

TEST(Config, PaperPresetLoads) {
  const SimConfig c = load_config_file(kSrc + "/configs/paper.toml");
  EXPECT_EQ(c.source, kSrc + "/configs/paper.toml");
  EXPECT_EQ(c.cell.outer_radius, 0.075);
  EXPECT_EQ(c.cell.split_radius, 0.0476);
  EXPECT_EQ(c.cell.wedge_angle_deg, 360);
  EXPECT_EQ(c.cell.omega, 0.52);
  EXPECT_EQ(c.sample.X, 0.5);
  EXPECT_EQ(c.species[0].material.youngs_modulus, 50e3);
  EXPECT_EQ(c.species[1].material.youngs_modulus, 5e6);
  EXPECT_EQ(c.species[1].diameter, 0.003);
  EXPECT_EQ(c.output.snapshot_interval, 2.0);
  EXPECT_EQ(c.checkpoint.interval_s, 600);
  EXPECT_EQ(c.analysis.width, 0.00125);
  EXPECT_EQ(c.analysis.lambda_window_begin, 80);
  EXPECT_EQ(c.analysis.lambda_window_end, 100);
  EXPECT_EQ(c.analysis.z_top, 0.016);
  // The paper file restates the physics defaults: only run-control choices differ.
  for (const auto& k : config_differences(c, default_sim_config()))
    EXPECT_TRUE(k.rfind("output.", 0) == 0 || k.rfind("checkpoint.", 0) == 0 || k.rfind("analysis.", 0) == 0 ||
                k == "sample.X")
        << k;
}

TEST(Config, QuickPresetLoadsAndIsEmbedded) {
  const SimConfig file = load_config_file(kSrc + "/configs/quick.toml");
  EXPECT_EQ(file.cell.wedge_angle_deg, 30);
  EXPECT_EQ(file.run.lambda_end, 2.0);  // configs/quick.toml
  EXPECT_EQ(file.analysis.samples, 50);
  const SimConfig embedded = load_default_config();
  EXPECT_EQ(embedded.source, "<quick preset>");
  EXPECT_TRUE(config_differences(file, embedded).empty());
  EXPECT_EQ(load_default_config({"run.lambda_end=5"}).run.lambda_end, 5);
}

TEST(Config, ResolvedTomlRoundTripsExactly) {
  std::vector<SimConfig> configs = {load(""), load_config_file(kSrc + "/configs/paper.toml"), load_default_config()};
  configs.push_back(load(R"(
[cell]
inner_radius = "10 mm"
floor = "smooth"
omega = "-3 rpm"
wedge_angle = 45
[walls]
youngs_modulus = "1 MPa"
poisson_ratio = 0.3
friction = 0.1
[sample]
count_A = 100
count_B = 0
seed = 123456789012
case = "E_real_mu_hard"
[contact]
restitution = 0.7
restitution_speed = "24.8 mm/s"
[run]
dt = "1 us"
threads = 4
[analysis]
kernel = "heaviside"
z_top = "auto"
)"));
  for (const SimConfig& c : configs) {
    const std::string text = resolved_config_toml(c);
    const SimConfig back = load(text);
    EXPECT_TRUE(config_differences(c, back).empty()) << text;
    EXPECT_EQ(resolved_config_toml(back), text);
    EXPECT_TRUE(same_bits(c.cell.outer_radius, back.cell.outer_radius));
    EXPECT_TRUE(same_bits(c.cell.omega, back.cell.omega));
    EXPECT_TRUE(same_bits(c.contact.A_n, back.contact.A_n));
    EXPECT_TRUE(same_bits(c.species[1].material.youngs_modulus, back.species[1].material.youngs_modulus));
    EXPECT_EQ(c.walls.friction, back.walls.friction);
    EXPECT_EQ(c.contact.restitution_speed, back.contact.restitution_speed);
    EXPECT_EQ(c.sample.seed, back.sample.seed);
    EXPECT_EQ(c.sample.material_case, back.sample.material_case);
    // Every key is present, and no unit strings remain.
    for (const auto& k : config_keys()) {
      const std::string leaf = k.substr(k.rfind('.') + 1);
      EXPECT_TRUE(contains(text, "\n" + leaf + " = ")) << k;
    }
    for (const char* unit : {"mm\"", "kPa", "rad/s\"", "rpm"}) EXPECT_FALSE(contains(text, unit)) << unit;
  }
}

TEST(Config, RoundTripKeepsEveryBitOfArbitraryDoubles) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> exponent(-12, 12);
  for (int i = 0; i < 500; ++i) {
    SimConfig c = default_sim_config();
    const double outer = std::pow(10.0, exponent(rng));
    c.cell.outer_radius = outer;
    c.cell.split_radius = outer * std::uniform_real_distribution<double>(0.01, 0.99)(rng);
    c.species[0].material.youngs_modulus = std::pow(10.0, exponent(rng) + 10);
    c.cell.omega = -std::pow(10.0, exponent(rng));
    const SimConfig back = load(resolved_config_toml(c));
    ASSERT_TRUE(same_bits(c.cell.outer_radius, back.cell.outer_radius)) << outer;
    ASSERT_TRUE(same_bits(c.cell.split_radius, back.cell.split_radius));
    ASSERT_TRUE(same_bits(c.species[0].material.youngs_modulus, back.species[0].material.youngs_modulus));
    ASSERT_TRUE(same_bits(c.cell.omega, back.cell.omega));
  }
  // %.17g text, as another tool would print it, reads back bit-exactly too.
  char buf[64];
  std::snprintf(buf, sizeof buf, "[cell]\nomega = %.17g\n", 0.1 + 0.2);
  EXPECT_TRUE(same_bits(load(buf).cell.omega, 0.1 + 0.2));
  // -0.0 must not collapse to +0.0 through an integer literal.
  SimConfig z = default_sim_config();
  z.cell.omega = -0.0;
  EXPECT_TRUE(std::signbit(load(resolved_config_toml(z)).cell.omega));
}

TEST(Config, UnitsInTheFile) {
  const SimConfig c = load(R"(
[cell]
outer_radius = "7.5 cm"
split_radius = 0.04
omega = "5 rpm"
gravity = "9.80665 m/s^2"
[species.A]
diameter = "2mm"
density = "1.1 g/cm^3"
youngs_modulus = "0.1 MPa"
[contact]
A_n = "41 us"
[checkpoint]
interval_s = "10 min"
)");
  EXPECT_EQ(c.cell.outer_radius, 0.075);
  EXPECT_EQ(c.cell.split_radius, 0.04);
  EXPECT_DOUBLE_EQ(c.cell.omega, 5 * 2 * 3.14159265358979323846 / 60);
  EXPECT_EQ(c.cell.gravity, 9.80665);
  EXPECT_EQ(c.species[0].diameter, 0.002);
  EXPECT_EQ(c.species[0].density, 1100);
  EXPECT_EQ(c.species[0].material.youngs_modulus, 1e5);
  EXPECT_EQ(c.contact.A_n, 4.1e-5);
  EXPECT_EQ(c.checkpoint.interval_s, 600);
}

TEST(Config, KeywordsAndChoices) {
  const SimConfig c = load(R"(
[cell]
inner_radius = "auto"
floor = "smooth"
[walls]
friction = "auto"
[sample]
count_A = "auto"
count_B = -1
[contact]
restitution = "none"
restitution_speed = "auto"
[run]
dt = "auto"
[analysis]
kernel = "lucy"
z_top = "auto"
)");
  EXPECT_EQ(c.cell.inner_radius, -1);
  EXPECT_EQ(c.cell.floor, FloorType::Smooth);
  EXPECT_FALSE(c.walls.friction);
  EXPECT_EQ(c.sample.count_A, -1);
  EXPECT_EQ(c.sample.count_B, -1);
  EXPECT_FALSE(c.contact.restitution);
  EXPECT_EQ(c.run.dt, 0);
  EXPECT_EQ(c.analysis.kernel, KernelType::Lucy);
  EXPECT_EQ(c.analysis.z_top, -1);
  EXPECT_EQ(load("analysis.kernel = \"heaviside\"").analysis.kernel, KernelType::Heaviside);
}

TEST(Config, MaterialCasesMapToTheEnum) {
  const std::pair<const char*, MaterialCase> cases[] = {{"real", MaterialCase::Real},
                                                        {"E_soft_mu_real", MaterialCase::ESoftMuReal},
                                                        {"E_hard_mu_real", MaterialCase::EHardMuReal},
                                                        {"E_real_mu_soft", MaterialCase::ERealMuSoft},
                                                        {"E_real_mu_hard", MaterialCase::ERealMuHard}};
  for (const auto& [name, value] : cases) {
    EXPECT_EQ(load(std::string("[sample]\ncase = \"") + name + "\"\n").sample.material_case, value) << name;
    // Storing the case does not change the species: setup applies it.
    EXPECT_EQ(load(std::string("[sample]\ncase = \"") + name + "\"\n").species[0].material.youngs_modulus, 50e3);
  }
}

TEST(Config, DottedKeysAndInlineTablesAreTheSameKeys) {
  const SimConfig c = load("cell.outer_radius = \"80 mm\"\nspecies.B = { friction = 0.3 }\n");
  EXPECT_EQ(c.cell.outer_radius, 0.08);
  EXPECT_EQ(c.species[1].material.friction, 0.3);
}

TEST(Config, UnknownKeySuggestsTheNearest) {
  const std::string e = error_of("[cell]\nouter_radius = 0.075\nouter_radus = 0.07\n");
  EXPECT_TRUE(contains(e, "test.toml:3")) << e;
  EXPECT_TRUE(contains(e, "unknown key 'cell.outer_radus' (did you mean 'cell.outer_radius'?)")) << e;

  EXPECT_TRUE(contains(error_of("[cel]\nomega = 1\n"), "(did you mean 'cell.omega'?)"));
  EXPECT_TRUE(contains(error_of("[species.C]\ndiameter = 0.002\n"), "unknown key 'species.C.diameter'"));
  EXPECT_TRUE(contains(error_of("[species.a]\nfriction = 0.1\n"), "did you mean 'species.A.friction'"));
  EXPECT_TRUE(contains(error_of("[run]\nlamda_end = 5\n"), "did you mean 'run.lambda_end'"));
  // Right name, wrong table.
  EXPECT_TRUE(contains(error_of("[run]\nsplit_radius = 0.04\n"), "did you mean 'cell.split_radius'"));
  EXPECT_TRUE(contains(error_of("[nonsense]\n"), "unknown key 'nonsense'"));
  EXPECT_TRUE(contains(error_of("verbose = true\n"), "unknown key 'verbose'"));
  // No far-fetched suggestion.
  EXPECT_FALSE(contains(error_of("zzzzzzzzzzzzzz = 1\n"), "did you mean"));
}

TEST(Config, SectionMustBeATable) {
  const std::string e = error_of("cell = 5\n");
  EXPECT_TRUE(contains(e, "test.toml:1: cell: 5 is an integer, expected a table")) << e;
  EXPECT_TRUE(contains(error_of("[[species]]\n"), "species"));
  EXPECT_TRUE(contains(error_of("[species]\nA = 3\n"), "species.A"));
}

TEST(Config, FirstProblemInFileOrderIsReported) {
  // toml++ iterates tables alphabetically; the message must follow the file.
  const std::string e = error_of("[run]\nlambda_end = \"x\"\n[analysis]\nwidht = 1\n");
  EXPECT_TRUE(contains(e, "test.toml:2: run.lambda_end")) << e;
}

TEST(Config, SyntaxErrorNamesLineAndColumn) {
  const std::string e = error_of("[cell]\nouter_radius = 0.075\nsplit_radius = = 3\n");
  EXPECT_TRUE(contains(e, "test.toml:3:")) << e;
  EXPECT_TRUE(contains(e, "TOML syntax error")) << e;
  EXPECT_FALSE(contains(e, "\n")) << e;
  EXPECT_TRUE(contains(error_of("[cell\n"), "test.toml:1:"));
  EXPECT_TRUE(contains(error_of("[cell]\nomega = 1\nomega = 2\n"), "test.toml:3:"));
}

// Every class of bad value: message has the location, the dotted key and the
// value as written.
struct Bad {
  const char* toml;
  const char* key;
  const char* value;
};

TEST(Config, BadValuesNameKeyAndValue) {
  const Bad cases[] = {
      // wrong type
      {"[cell]\nouter_radius = true", "cell.outer_radius", "true"},
      {"[cell]\nouter_radius = [1, 2]", "cell.outer_radius", "[ 1, 2 ]"},
      {"[cell]\nfloor = 1", "cell.floor", "1"},
      {"[sample]\nseed = 1.5", "sample.seed", "1.5"},
      {"[sample]\nseed = \"7\"", "sample.seed", "'7'"},
      {"[analysis]\nlambda_window = 80", "analysis.lambda_window", "80"},
      {"[analysis]\nlambda_window = [80]", "analysis.lambda_window", "[ 80 ]"},
      {"[analysis]\nlambda_window = [80, \"x\"]", "analysis.lambda_window", "80"},
      {"[analysis]\nsamples = 1979-05-27", "analysis.samples", "1979-05-27"},
      // wrong unit / malformed unit string / bad choice
      {"[cell]\nouter_radius = \"50 kPa\"", "cell.outer_radius", "'50 kPa' is a pressure, expected a length"},
      {"[species.A]\nyoungs_modulus = \"50 mm\"", "species.A.youngs_modulus", "'50 mm' is a length"},
      {"[cell]\nouter_radius = \"75 furlong\"", "cell.outer_radius", "'75 furlong'"},
      {"[sample]\nX = \"0.5 mm\"", "sample.X", "'0.5 mm'"},
      {"[cell]\nfloor = \"rouhg\"", "cell.floor", "'rouhg' is not one of \"rough\", \"smooth\" (did you mean \"rough\"?)"},
      {"[sample]\ncase = \"E_soft\"", "sample.case", "'E_soft'"},
      {"[analysis]\nkernel = \"Gauss\"", "analysis.kernel", "'Gauss'"},
      {"[run]\ndt = \"automatic\"", "run.dt", "'automatic'"},
      // non-finite
      {"[cell]\nomega = inf", "cell.omega", "inf"},
      {"[cell]\nomega = nan", "cell.omega", "nan"},
      {"[run]\nlambda_end = -inf", "run.lambda_end", "-inf"},
      {"[analysis]\nlambda_window = [0, inf]", "analysis.lambda_window", "inf"},
      {"[cell]\nouter_radius = \"1e400 m\"", "cell.outer_radius", "1e400"},
      // ranges
      {"[sample]\nX = 1.5", "sample.X", "1.5"},
      {"[sample]\nX = -0.1", "sample.X", "-0.1"},
      {"[cell]\nouter_radius = 0", "cell.outer_radius", "0"},
      {"[cell]\nsplit_radius = \"80 mm\"", "cell.split_radius", "'80 mm' (= 0.08 m) must be less than cell.outer_radius"},
      {"[cell]\nouter_radius = \"40 mm\"", "cell.outer_radius", "must be greater than cell.split_radius"},
      {"[cell]\nsplit_radius = -0.01", "cell.split_radius", "-0.01"},
      {"[cell]\ninner_radius = \"50 mm\"", "cell.inner_radius", "'50 mm'"},
      {"[cell]\ninner_radius = -0.001", "cell.inner_radius", "-0.001"},
      {"[cell]\nwedge_angle = 0", "cell.wedge_angle", "0"},
      {"[cell]\nwedge_angle = 400", "cell.wedge_angle", "400"},
      {"[cell]\nwedge_angle = 7", "cell.wedge_angle", "7"},
      {"[cell]\nwedge_angle = 270", "cell.wedge_angle", "270"},
      {"[cell]\nwedge_angle = -30", "cell.wedge_angle", "-30"},
      {"[cell]\ngravity = -9.81", "cell.gravity", "-9.81"},
      {"[walls]\nyoungs_modulus = 0", "walls.youngs_modulus", "0"},
      {"[walls]\npoisson_ratio = 0.5", "walls.poisson_ratio", "0.5"},
      {"[walls]\nfriction = -1", "walls.friction", "-1"},
      {"[sample]\nseed = -1", "sample.seed", "-1"},
      {"[sample]\ncount_A = -2", "sample.count_A", "-2"},
      {"[sample]\ncount_A = 0\ncount_B = 0", "sample.count_", "0"},
      {"[prepare]\ninsert_packing = 0.7", "prepare.insert_packing", "0.7"},
      {"[prepare]\nsettle_energy = 0", "prepare.settle_energy", "0"},
      {"[prepare]\nsettle_max_time = 0", "prepare.settle_max_time", "0"},
      {"[prepare]\nsettle_min_time = 20", "prepare.settle_min_time", "20"},
      {"[prepare]\nglue_gap = -0.1", "prepare.glue_gap", "-0.1"},
      {"[species.A]\ndiameter = 0", "species.A.diameter", "0"},
      {"[species.B]\ndiameter = \"-3 mm\"", "species.B.diameter", "'-3 mm'"},
      {"[species.A]\npolydispersity = 0.5", "species.A.polydispersity", "0.5"},
      {"[species.A]\npolydispersity = -0.01", "species.A.polydispersity", "-0.01"},
      {"[species.B]\ndensity = 0", "species.B.density", "0"},
      {"[species.B]\nyoungs_modulus = -5", "species.B.youngs_modulus", "-5"},
      {"[species.A]\npoisson_ratio = 0.5", "species.A.poisson_ratio", "0.5"},
      {"[species.A]\npoisson_ratio = -0.1", "species.A.poisson_ratio", "-0.1"},
      {"[species.B]\nfriction = -0.2", "species.B.friction", "-0.2"},
      {"[contact]\nA_n = -1e-6", "contact.A_n", "-1e-06"},
      {"[contact]\nrestitution = 0", "contact.restitution", "0"},
      {"[contact]\nrestitution = 1.1", "contact.restitution", "1.1"},
      {"[contact]\nrestitution_speed = 0", "contact.restitution_speed", "0"},
      {"[run]\nlambda_end = 0", "run.lambda_end", "0"},
      {"[run]\ndt = 0", "run.dt", "0"},
      {"[run]\ndt = \"-1 us\"", "run.dt", "'-1 us'"},
      {"[run]\ndt_fraction = 0.6", "run.dt_fraction", "0.6"},
      {"[run]\ndt_fraction = 0", "run.dt_fraction", "0"},
      {"[run]\nskin = 0", "run.skin", "0"},
      {"[run]\nthreads = -1", "run.threads", "-1"},
      {"[run]\nthreads = 99999999999", "run.threads", "99999999999"},
      {"[run]\nmax_overlap = 1", "run.max_overlap", "1"},
      {"[output]\nsnapshot_interval = -1", "output.snapshot_interval", "-1"},
      {"[output]\ntimeseries_interval = 0", "output.timeseries_interval", "0"},
      {"[output]\nsettle_snapshot_interval = -0.1", "output.settle_snapshot_interval", "-0.1"},
      {"[checkpoint]\ninterval_s = 0", "checkpoint.interval_s", "0"},
      {"[checkpoint]\nkeep = 0", "checkpoint.keep", "0"},
      {"[analysis]\nwidth = 0", "analysis.width", "0"},
      {"[analysis]\ngrid = \"-1 mm\"", "analysis.grid", "'-1 mm'"},
      {"[analysis]\nlambda_window = [100, 80]", "analysis.lambda_window", "[ 100, 80 ]"},
      {"[analysis]\nlambda_window = [-1, 80]", "analysis.lambda_window", "[ -1, 80 ]"},
      {"[analysis]\nsamples = 0", "analysis.samples", "0"},
      {"[analysis]\nz_top = -0.01", "analysis.z_top", "-0.01"},
  };
  for (const auto& bad : cases) {
    const std::string e = error_of(std::string("# comment line\n") + bad.toml + "\n");
    ASSERT_FALSE(e.empty()) << "accepted: " << bad.toml;
    EXPECT_TRUE(contains(e, "test.toml:")) << e;
    EXPECT_TRUE(contains(e, bad.key)) << e;
    EXPECT_TRUE(contains(e, bad.value)) << bad.toml << " -> " << e;
    EXPECT_FALSE(contains(e, "\n")) << e;
  }
}

TEST(Config, ErrorNamesTheLineOfTheValue) {
  EXPECT_TRUE(contains(error_of("\n\n[sample]\n\nX = 2\n"), "test.toml:5: sample.X: 2 must be in [0, 1]"));
}

TEST(Config, GoodEdgeValuesAreAccepted) {
  for (const char* ok : {"[sample]\nX = 0", "[sample]\nX = 1", "[cell]\nwedge_angle = 180", "[cell]\nwedge_angle = 120",
                         "[cell]\nwedge_angle = 22.5", "[cell]\nwedge_angle = 360.0", "[cell]\nomega = 0",
                         "[cell]\nomega = -0.52", "[cell]\ninner_radius = 0", "[contact]\nA_n = 0",
                         "[contact]\nrestitution = 1", "[run]\ndt_fraction = 0.5", "[output]\nsnapshot_interval = 0",
                         "[sample]\ncount_A = 0", "[species.A]\npolydispersity = 0", "[cell]\ngravity = 0"}) {
    EXPECT_EQ(error_of(ok), "") << ok;
  }
}

TEST(Config, OverridesApplyAfterTheFile) {
  const std::string base = "[cell]\nouter_radius = \"75 mm\"\n";
  EXPECT_EQ(load(base, {"cell.outer_radius=50mm"}).cell.outer_radius, 0.05);
  EXPECT_EQ(load(base, {"cell.outer_radius=\"50 mm\""}).cell.outer_radius, 0.05);
  EXPECT_EQ(load(base, {"cell.outer_radius=50 mm"}).cell.outer_radius, 0.05);
  EXPECT_EQ(load(base, {"cell.outer_radius = 0.06"}).cell.outer_radius, 0.06);
  EXPECT_EQ(load(base, {"cell.floor=smooth"}).cell.floor, FloorType::Smooth);
  EXPECT_EQ(load(base, {"run.lambda_end=10", "run.lambda_end=12"}).run.lambda_end, 12);
  EXPECT_EQ(load(base, {"run.dt=auto"}).run.dt, 0);
  EXPECT_EQ(load(base, {"sample.seed=42"}).sample.seed, 42u);
  EXPECT_EQ(load(base, {"species.B.friction=0.5"}).species[1].material.friction, 0.5);
  const SimConfig w = load(base, {"analysis.lambda_window=[1.5, 3]"});
  EXPECT_EQ(w.analysis.lambda_window_begin, 1.5);
  EXPECT_EQ(w.analysis.lambda_window_end, 3);
  // Validation sees the merged config: the file alone is fine.
  const std::string e = error_of(base, {"cell.split_radius=0.08"});
  EXPECT_TRUE(contains(e, "--set 'cell.split_radius=0.08'")) << e;
  EXPECT_TRUE(contains(e, "cell.split_radius: 0.08 must be less than cell.outer_radius")) << e;
  // ... and an override can fix a file value that was out of range.
  EXPECT_EQ(load("[sample]\nX = 2\n", {"sample.X=0.25"}).sample.X, 0.25);
}

TEST(Config, BadOverridesAreErrors) {
  const std::string unknown = error_of("", {"cell.outer_radus=5"});
  EXPECT_TRUE(contains(unknown, "test.toml: --set 'cell.outer_radus=5'")) << unknown;
  EXPECT_TRUE(contains(unknown, "unknown key 'cell.outer_radus' (did you mean 'cell.outer_radius'?)")) << unknown;
  EXPECT_TRUE(contains(error_of("", {"cell.outer_radius"}), "expected section.key=value"));
  EXPECT_TRUE(contains(error_of("", {"cell=5"}), "unknown key 'cell'"));
  const std::string unit = error_of("", {"cell.outer_radius=50 kPa"});
  EXPECT_TRUE(contains(unit, "--set")) << unit;
  EXPECT_TRUE(contains(unit, "cell.outer_radius: '50 kPa' is a pressure, expected a length")) << unit;
  EXPECT_TRUE(contains(error_of("", {"sample.X=true"}), "sample.X: true is a boolean"));
  EXPECT_TRUE(contains(error_of("", {"cell.floor="}), "cell.floor: '' is not one of"));
  EXPECT_FALSE(contains(error_of("", {"cell.floor=a\nb"}), "\n"));
}

TEST(Config, DifferencesNameChangedKeys) {
  const SimConfig a = load_default_config();
  EXPECT_TRUE(config_differences(a, a).empty());
  const SimConfig b = load_default_config({"run.lambda_end=6"});
  EXPECT_EQ(config_differences(a, b), std::vector<std::string>{"run.lambda_end"});
  SimConfig c = a;
  c.source = "elsewhere";  // not a key
  c.species[1].material.friction = 0.25;
  c.walls.friction = 0.1;
  EXPECT_EQ(config_differences(a, c), (std::vector<std::string>{"walls.friction", "species.B.friction"}));
  SimConfig broken = a;
  broken.species.pop_back();
  EXPECT_THROW(config_differences(a, broken), ConfigError);
  EXPECT_THROW(resolved_config_toml(broken), ConfigError);
}

TEST(Config, KeysAreUniqueAndDocumented) {
  const auto keys = config_keys();
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size());
  EXPECT_EQ(keys.size(), 57u);  // the schema in io/config_schema.cpp; update with docs/config.md
  for (const char* k : {"cell.outer_radius", "cell.inner_radius", "walls.friction", "sample.case", "prepare.glue_gap",
                        "species.A.diameter", "species.B.friction", "contact.restitution_speed", "run.max_overlap",
                        "output.settle_snapshot_interval", "checkpoint.keep", "analysis.lambda_window",
                        "analysis.z_top"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  // docs/config.md has a table row for every key (species keys once, as species.X.*).
  const std::string doc = read(kSrc + "/docs/config.md");
  ASSERT_FALSE(doc.empty());
  for (const auto& k : keys) {
    std::string shown = k;
    if (k.rfind("species.", 0) == 0) shown = "species.X." + k.substr(10);
    EXPECT_TRUE(contains(doc, "`" + shown + "`")) << k;
  }
}

TEST(Config, FileErrors) {
  EXPECT_THROW(load_config_file(kSrc + "/configs/does-not-exist.toml"), ConfigError);
  EXPECT_THROW(load_config_file(kSrc + "/configs"), ConfigError);
  try {
    load_config_file("/nonexistent/x.toml");
  } catch (const ConfigError& e) {
    EXPECT_TRUE(contains(e.what(), "/nonexistent/x.toml"));
  }
}
