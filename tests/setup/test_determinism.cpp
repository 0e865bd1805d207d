// Same seed and config -> bit-identical state for any thread count, through
// insertion, settling, gluing and shearing in a periodic wedge.
#include <gtest/gtest.h>
#include <omp.h>

#include "contact/restitution_theory.hpp"
#include "core/rng.hpp"
#include "paper_sample.hpp"
#include "setup/insertion.hpp"
#include "setup/materials.hpp"
#include "setup/preparation.hpp"
#include "setup/shear_cell.hpp"

namespace shz {
namespace {

std::string small_run(int threads, std::uint64_t seed) {
  omp_set_num_threads(threads);
  const auto sp = test::paper_species();
  CellParams cp;
  cp.outer_radius = 0.03;
  cp.split_radius = 0.02;
  cp.wedge_angle_deg = 90;
  const double cutoff = 3.24e-3 * 1.1;
  const ShearCell cell = make_shear_cell(cp, cutoff);
  Rng rng(seed);
  InsertionResult ins = insert_random(cell, sp, SampleCounts{150, 150}, 0.3, rng);
  EngineConfig ec;
  ec.dt = 0.15 * rayleigh_time(sp[1]);
  ec.skin = 0.1 * 3.24e-3;
  const PairTable table = build_pair_table(sp, ContactParams{}, WallMaterialParams{}, 0.0248);
  Engine e(std::move(ins.particles), cell.walls(), cell.wedge, table, ec);
  e.set_damping(settling_damping_rate(9.81, 0.1));
  e.run(3000);
  glue_floor_layer(e, cell, 0.05);
  e.set_damping(0);
  cell.set_disk_omega(e, 0.52);
  e.run(2000);
  return e.digest();
}

TEST(Determinism, SameDigestForOneAndTwoThreads) {
  const std::string one = small_run(1, 3);
  const std::string two = small_run(2, 3);
  EXPECT_EQ(one, two);
  EXPECT_NE(one, small_run(2, 4));  // and the digest does see the state
}

}  // namespace
}  // namespace shz
