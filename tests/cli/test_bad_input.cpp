// Bad input: a clear one-line error naming the key, exit code 2, nothing written.
#include <gtest/gtest.h>

#include "cli_harness.hpp"

namespace shz::test {
namespace {

namespace fs = std::filesystem;

struct BadCase {
  const char* set;
  const char* key_in_message;
};

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, RejectedBeforeAnythingIsWritten) {
  const BadCase c = GetParam();
  const std::string dir = fresh_dir("bad");
  const CmdResult r = run_cli("run " + tiny_config() + " --out " + dir + " --set '" + c.set + "'");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find(c.key_in_message), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir)) << "a run directory was created for invalid input";
}

INSTANTIATE_TEST_SUITE_P(
    Classes, BadInput,
    ::testing::Values(BadCase{"sample.X=1.5", "sample.X"}, BadCase{"cell.split_radius=0.05", "cell.split_radius"},
                      BadCase{"species.A.youngs_modulus=-5", "species.A.youngs_modulus"},
                      BadCase{"species.B.density=0", "species.B.density"},
                      BadCase{"species.A.poisson_ratio=0.5", "species.A.poisson_ratio"},
                      BadCase{"species.B.friction=-0.1", "species.B.friction"},
                      BadCase{"cell.wedge_angle=7", "cell.wedge_angle"},
                      BadCase{"cell.wedge_angle=0", "cell.wedge_angle"},
                      BadCase{"run.lambda_end=nan", "run.lambda_end"},
                      BadCase{"cell.outer_radius=\"5 kPa\"", "cell.outer_radius"},
                      BadCase{"cell.outer_radus=0.05", "cell.outer_radius"},  // suggestion
                      BadCase{"cell.inner_radius=0.001", "cell.inner_radius"}));  // too small for the wedge

TEST(BadInputFile, UnknownKeyInFileNamesLineAndSuggestion) {
  const std::string dir = fresh_dir("badfile");
  fs::create_directories(dir);
  const std::string cfg = dir + "/bad.toml";
  {
    std::ofstream f(cfg);
    f << "[cell]\nouter_radius = \"75 mm\"\nsplit_radus = \"40 mm\"\n";
  }
  const CmdResult r = run_cli("run " + cfg + " --out " + dir + "/run");
  EXPECT_EQ(r.code, 2);
  // The file and line of the key (line 3), the key as written, the suggestion.
  EXPECT_NE(r.out.find(cfg + ":3: unknown key 'cell.split_radus' (did you mean 'cell.split_radius'?)"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists(dir + "/run"));
}

TEST(BadInputFile, ExistingRunIsNotOverwrittenWithoutForce) {
  const std::string dir = fresh_dir("exists");
  fs::create_directories(dir);
  { std::ofstream(dir + "/results.json") << "{\"keep\": true}\n"; }
  const CmdResult r = run_cli("run " + tiny_config() + " --out " + dir);
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("--force"), std::string::npos) << r.out;
  EXPECT_EQ(read_file(dir + "/results.json"), "{\"keep\": true}\n");
}

TEST(BadInputFile, UnknownSpeciesInContactCommand) {
  const CmdResult r = run_cli("contact --species A,C --speed 0.02");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--species: unknown species 'C' (expected A or B)"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace shz::test
