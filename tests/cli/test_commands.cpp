// `contact` and `info` from the command line.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"

namespace shz::test {
namespace {

TEST(ContactCommand, ReproducesPadeRestitutionAndHertzTime) {
  for (const char* pair : {"A,A", "B,B", "A,B"}) {
    const CmdResult r = run_cli(std::string("contact --species ") + pair + " --speed 0.0248 --json");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto j = nlohmann::json::parse(r.out);
    // SPEC §8a oracle: the simulated e equals the Mueller–Poeschel Pade within 1 %.
    EXPECT_NEAR(j["e"].get<double>(), j["theory"]["e_pade"].get<double>(), 0.01 * j["theory"]["e_pade"].get<double>());
    // With A_n = 4.1e-6 s the damped contact lasts < 1 % longer than elastic Hertz.
    EXPECT_NEAR(j["contact_time"].get<double>(), j["theory"]["contact_time_hertz_elastic"].get<double>(),
                0.01 * j["theory"]["contact_time_hertz_elastic"].get<double>());
  }
}

TEST(ContactCommand, TargetRestitutionGivesThatRestitution) {
  const CmdResult r = run_cli("contact --species B,B --speed 0.0248 --target-e 0.7 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["e"].get<double>(), 0.70, 0.005);
  // SPEC §1 note: e = 0.70 for B-B at omega_o R_s needs A_n ~ 3.9e-5 s.
  EXPECT_NEAR(j["A_n"].get<double>(), 3.9e-5, 0.05 * 3.9e-5);
}

TEST(InfoCommand, ReportsCountsAndTimeStep) {
  const CmdResult r = run_cli("info " + tiny_config() + " --json --no-calibration");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["particles"]["B"].get<long>(), 0);
  EXPECT_GT(j["particles"]["A"].get<long>(), 500);
  // X = 0: only the soft species, so dt = 0.15 x its Rayleigh time.
  EXPECT_NEAR(j["dt"].get<double>(), 0.15 * j["rayleigh_time"]["A"].get<double>(), 1e-15);
}

TEST(InfoCommand, PaperPresetHasTable1Counts) {
  const CmdResult r = run_cli("info " + std::string(SHZ_SOURCE_DIR) + "/configs/paper.toml --json --no-calibration");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["particles"]["A"].get<long>(), 9757);  // Table 1, X = 0.5
  EXPECT_EQ(j["particles"]["B"].get<long>(), 9917);
}

}  // namespace
}  // namespace shz::test

namespace shz::test {
namespace {

TEST(AnalyzeSlow, ReproducesOnTheFlyFieldsAndChangesWithWidth) {
  const std::string dir = fresh_dir("analyze");
  ASSERT_EQ(run_cli("run " + tiny_config() + " --out " + dir + " --quiet --threads 1").code, 0);
  const std::string fields = read_file(dir + "/fields.csv"), profile = read_file(dir + "/profile.csv");
  ASSERT_FALSE(fields.empty());
  // Same settings, same stored samples, same order: identical bytes.
  const CmdResult same = run_cli("analyze " + dir);
  ASSERT_EQ(same.code, 0) << same.out;
  EXPECT_EQ(read_file(dir + "/fields.csv"), fields);
  EXPECT_EQ(read_file(dir + "/profile.csv"), profile);
  // Another kernel width gives other fields.
  const CmdResult wide = run_cli("analyze " + dir + " --set analysis.width=2mm");
  ASSERT_EQ(wide.code, 0) << wide.out;
  EXPECT_NE(read_file(dir + "/fields.csv"), fields);
  // The width is recorded, in metres, where results.json keeps the analysis settings.
  EXPECT_EQ(nlohmann::json::parse(read_file(dir + "/results.json"))["analysis"]["width"].get<double>(), 0.002);
  // Only analysis keys may change.
  EXPECT_EQ(run_cli("analyze " + dir + " --set cell.omega=1").code, 2);
}

}  // namespace
}  // namespace shz::test
