// Numerical health: a time step far too large for the stiffness makes the run
// stop with exit 1, a message naming a particle and the likely cause, and a
// diagnostic checkpoint.
#include <gtest/gtest.h>

#include "cli_harness.hpp"

namespace shz::test {
namespace {

TEST(HealthSlow, TooLargeTimeStepStopsWithDiagnostic) {
  const std::string dir = fresh_dir("health");
  // Rayleigh time of A is 9.2e-4 s: dt = 2e-3 s is > 2 t_R, contacts explode.
  const CmdResult r = run_cli("run " + tiny_config() + " --out " + dir + " --quiet --threads 1 --set run.dt=2e-3");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("particle"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("time step"), std::string::npos) << r.out;
  EXPECT_TRUE(std::filesystem::exists(dir + "/checkpoints/diagnostic.h5"));
  EXPECT_TRUE(digest_of(dir).empty());
}

}  // namespace
}  // namespace shz::test
