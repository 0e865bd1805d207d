#pragma once
// Particle storage in structure-of-arrays form. Every per-particle quantity is
// its own contiguous array so that loops touch only what they need; the
// arrays are permuted together when particles are re-sorted by cell.
// Indices change on re-sorting; `id` is the persistent identity used for
// contact histories, output and the state digest.
#include <array>
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"
#include "geometry/walls.hpp"

namespace shz {

// Motion of a particle: integrated, or glued to a rigid body.
enum class Motion : std::uint8_t { Free = 0, GluedRotating = 1, GluedStatic = 2 };

struct Particles {
  std::vector<std::int64_t> id;
  std::vector<std::int32_t> species;
  std::vector<std::uint8_t> motion;   // Motion
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  std::vector<Vec3> x, v, w;          // position, velocity, angular velocity
  std::vector<Vec3> f, t;             // force and torque of the current step
  std::array<std::vector<Vec3>, kMaxWalls> wall_history;  // elastic tangential force per wall

  std::size_t size() const { return id.size(); }

  void add(std::int64_t pid, int sp, double R, double density, const Vec3& pos) {
    const double m = density * (4.0 / 3.0) * 3.14159265358979323846 * R * R * R;
    id.push_back(pid);
    species.push_back(sp);
    motion.push_back(static_cast<std::uint8_t>(Motion::Free));
    radius.push_back(R);
    mass.push_back(m);
    inv_mass.push_back(1.0 / m);
    inv_inertia.push_back(1.0 / (0.4 * m * R * R));  // solid sphere, (2/5) m R^2
    x.push_back(pos);
    v.push_back({});
    w.push_back({});
    f.push_back({});
    t.push_back({});
    for (auto& h : wall_history) h.push_back({});
  }

  // Room for n particles in every array (a set built particle by particle
  // holds no more than it needs).
  void reserve(std::size_t n);
  // n particles in every array (new ones value-initialised: zero).
  void resize(std::size_t n);

  // Reorder every array by `order` (new index k takes old index order[k]).
  void permute(const std::vector<std::int32_t>& order);
};

}  // namespace shz
