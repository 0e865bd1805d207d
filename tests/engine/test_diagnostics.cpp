// Diagnostics of a state (engine/diagnostics.hpp) on hand-built states
// whose numbers follow from their definitions.
#include <gtest/gtest.h>

#include <limits>

#include "engine/diagnostics.hpp"

namespace shz {
namespace {

// Two free spheres of radius 1 mm and density 1000 kg/m^3 on a floor at z =
// 0, overlapping it by 0.1 and 0.2 mm, pressed together by 0.3 mm (one pair);
// a glued rotating sphere with a disk torque.
EngineState two_on_a_floor(WallSet& walls) {
  walls.floors.push_back(FloorPlane{});
  EngineState s;
  s.p.add(0, 0, 1e-3, 1000, {0, 0, 0.9e-3});
  s.p.add(1, 0, 1e-3, 1000, {1.7e-3, 0, 0.8e-3});
  s.p.add(2, 0, 1e-3, 1000, {0, 5e-3, 0.9e-3});
  s.p.motion[2] = static_cast<std::uint8_t>(Motion::GluedRotating);
  s.p.v[0] = {0.1, 0, 0};
  s.p.w[1] = {0, 0, 20};
  s.p.v[2] = {5, 5, 5};  // glued: no kinetic energy counted
  s.pairs.a = {0};
  s.pairs.b = {1};
  s.pairs.image = {0};
  s.pairs.history = {Vec3{}};
  s.pairs.resize_results();
  s.pairs.overlap = {0.3e-3};
  s.disk_torque = {0.0, 0.0, 1.5e-3};
  return s;
}

TEST(Diagnostics, StatsFollowFromTheirDefinitions) {
  WallSet walls;
  const EngineState s = two_on_a_floor(walls);
  const EngineStats st = state_stats(s, walls);
  const double m = 1000 * 4.0 / 3.0 * 3.14159265358979323846 * 1e-9;
  const double I = 0.4 * m * 1e-6;
  // 1/2 m v^2 of particle 0 + 1/2 I w^2 of particle 1 (the glued one not counted).
  EXPECT_NEAR(st.kinetic_energy, 0.5 * m * 0.01 + 0.5 * I * 400, 1e-12 * (0.5 * m * 0.01));
  EXPECT_EQ(st.free_particles, 2);
  EXPECT_EQ(st.contacts, 3);  // two with the floor, one pair
  // The largest of 0.1 / 2, 0.2 / 2 (floor) and 0.3 / 2 (pair), in mm per mm.
  EXPECT_NEAR(st.max_overlap_over_d, 0.15, 1e-12);
  EXPECT_EQ(st.disk_torque, 1.5e-3);
}

TEST(Diagnostics, HealthNamesTheFirstParticleInTrouble) {
  WallSet walls;
  EngineState s = two_on_a_floor(walls);
  s.time = 0.25;
  s.steps = 12;
  EXPECT_TRUE(state_health(s, 0.2, 0.1, 0.1).ok);
  // The pair overlaps 0.15 d: over a limit of 0.1 d, named by particle 0.
  const HealthReport over = state_health(s, 0.1, 0.1, 0.1);
  EXPECT_FALSE(over.ok);
  EXPECT_EQ(over.particle_id, 0);
  EXPECT_NE(over.message.find("overlap 0.15 d between particles 0 and 1"), std::string::npos) << over.message;
  EXPECT_NE(over.message.find("at t = 0.25 s (step 12)"), std::string::npos) << over.message;
  // Particle 1 out of the cylinder of radius 1.5 mm (the glued one may be anywhere).
  const HealthReport out = state_health(s, 0.2, 1.5e-3, 0.1);
  EXPECT_EQ(out.particle_id, 1);
  EXPECT_EQ(out.message.rfind("particle escaped the cell", 0), 0u) << out.message;
  s.p.w[2].z = std::numeric_limits<double>::quiet_NaN();
  const HealthReport nan = state_health(s, 0.2, 0.1, 0.1);
  EXPECT_EQ(nan.particle_id, 2);
  EXPECT_EQ(nan.message.rfind("non-finite position/velocity", 0), 0u) << nan.message;
}

// The bytes of a state whose arrays are exactly as long as they need be:
// per particle 8 (id) + 4 (species) + 1 (motion) + 4 x 8 (radius, mass,
// inverse mass and inertia) + 5 x 24 (x, v, w, f, t) + kMaxWalls x 24 (wall
// springs) + 24 (x_ref) + 8 (disk torque) + 24 per wall (its force); per
// pair 4 + 4 + 1 (a, b, image) + 3 x 24 (spring, force, n x f_t) + 8 (overlap).
TEST(Diagnostics, StateBytesCountEveryArray) {
  WallSet walls;
  EngineState s = two_on_a_floor(walls);
  s.x_ref = s.p.x;
  s.wall_force[0].assign(3, Vec3{});
  auto fit = [](auto& v) { v.shrink_to_fit(); };
  Particles& p = s.p;
  fit(p.id), fit(p.species), fit(p.motion), fit(p.radius), fit(p.mass), fit(p.inv_mass), fit(p.inv_inertia);
  fit(p.x), fit(p.v), fit(p.w), fit(p.f), fit(p.t);
  for (auto& h : p.wall_history) fit(h);
  fit(s.disk_torque), fit(s.x_ref), fit(s.pairs.history), fit(s.pairs.force), fit(s.pairs.nxf);
  const std::size_t per_particle = 8 + 4 + 1 + 4 * 8 + 5 * 24 + kMaxWalls * 24 + 24 + 8 + 24;
  const std::size_t per_pair = 4 + 4 + 1 + 3 * 24 + 8;
  EXPECT_EQ(state_bytes(s), 3 * per_particle + per_pair);
}

}  // namespace
}  // namespace shz
