#pragma once
// The wall contacts of one force evaluation, one wall at a time, W particles
// at a time on SIMD packs (engine/wall_kernel_impl.hpp), as the pair loop
// does for pairs: first the overlap of every particle of a range with the
// wall, the touching ones listed in particle order (SIMD compress); then the
// contact geometry and the contact law for the listed ones, packed. One
// contact at a time, the law is a long chain of dependent square roots and
// divisions; W independent contacts at once hide that latency. Every width
// gives the bits of FloorPlane/AxialCylinder::touch and wall_contact
// (geometry/walls.hpp, contact/contact_law.hpp): the same operations in the
// same order, no fused multiply-add.
#include <array>
#include <cstdint>
#include <vector>

#include "contact/pair_params.hpp"
#include "core/vec3.hpp"
#include "engine/pair_kernel.hpp"
#include "engine/particles.hpp"
#include "geometry/walls.hpp"

namespace shz {

// The contacts of one wall with a range of particles, and their results.
struct WallContacts {
  enum Out { FX = 0, FY, FZ, TX, TY, TZ, HX, HY, HZ, PX, PY };
  static constexpr int kOut = PY + 1;
  static constexpr int kPad = 8;  // the widest pack: room past the end
  long n = 0;                          // contacts
  std::vector<std::int32_t> particle;  // their particles, ascending
  // Force and torque on the particle, new tangential spring, the contact
  // point's x and y (for the disk torque).
  std::array<std::vector<double>, kOut> out;
  std::size_t bytes() const {
    std::size_t b = particle.capacity() * sizeof(std::int32_t);
    for (const auto& o : out) b += o.capacity() * sizeof(double);
    return b;
  }
};

struct WallKernelArgs {
  const WallSet* walls = nullptr;
  int wall = 0;  // index in walls: floors first, then cylinders
  // particles (engine/particles.hpp) and this wall's springs
  const Vec3* x = nullptr;
  const Vec3* v = nullptr;
  const Vec3* w = nullptr;
  const double* radius = nullptr;
  const std::uint8_t* motion = nullptr;  // only Motion::Free particles touch walls
  const std::int32_t* species = nullptr;
  const Vec3* history = nullptr;
  // wall parameters of species s at table[s]
  const PairParams* table = nullptr;
  int n_species = 0;
  double dt = 0;  // tangential spring increment
  long p0 = 0, p1 = 0;  // the particle range
  WallContacts* out = nullptr;
};

using WallKernelFn = void (*)(const WallKernelArgs&);
// The wall kernel of the same width as pair kernel k (resolved, not Auto).
WallKernelFn wall_kernel_function(PairKernel k);

// fn on particles [p0, p1) of p against every wall, out[w] for wall w
// (table: the pair table's wall parameters; springs advanced by dt).
void wall_contacts(WallKernelFn fn, const WallSet& walls, const Particles& p, const PairTable& table, double dt,
                   long p0, long p1, std::array<WallContacts, kMaxWalls>& out);
// Seconds per call of wall_contacts over all of p, split over the current
// thread team as the engine splits it, replayed `reps` times; nothing written.
double wall_contacts_seconds(WallKernelFn fn, const WallSet& walls, const Particles& p, const PairTable& table,
                             double dt, int reps);

void wall_forces_w1(const WallKernelArgs& g);
void wall_forces_w2(const WallKernelArgs& g);
void wall_forces_w4(const WallKernelArgs& g);
void wall_forces_w8(const WallKernelArgs& g);

}  // namespace shz
