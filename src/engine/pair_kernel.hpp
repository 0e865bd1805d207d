#pragma once
// The pair loop of a force evaluation: for pairs [q0, q1) of the Verlet
// list, the overlap, and for touching pairs the contact law
// (contact/contact_law.hpp), stored per pair; optionally added straight into
// per-particle force and torque accumulators (one thread, see Engine).
//
// It comes in several widths: W pairs per step of the loop, the contact law
// on SIMD packs of W doubles. Every width gives the same bits (IEEE
// operations in the same order, no fused multiply-add), so the choice is a
// matter of speed only and is made at run time from what the CPU supports.
#include <cstdint>
#include <string>

#include "contact/pair_params.hpp"
#include "core/vec3.hpp"

namespace shz {

enum class PairKernel { Auto, Scalar, SSE2, AVX2, AVX512 };

struct PairKernelArgs {
  // pair list (engine/pair_list.hpp)
  const std::int32_t* a = nullptr;
  const std::int32_t* b = nullptr;
  const std::int8_t* image = nullptr;
  Vec3* force = nullptr;
  Vec3* nxf = nullptr;
  Vec3* history = nullptr;
  double* overlap = nullptr;
  // particles (engine/particles.hpp)
  const Vec3* x = nullptr;
  const Vec3* v = nullptr;
  const Vec3* w = nullptr;
  const double* radius = nullptr;
  const std::int32_t* species = nullptr;
  long n_particles = 0;   // length of the particle arrays (bounds the prefetch)
  bool prefetch = false;  // prefetch particles' data ahead of the loop (packed widths only)
  // pair parameters of species (i, j) at table[i * n_species + j]
  const PairParams* table = nullptr;
  int n_species = 0;
  RotZ rot_plus, rot_minus;  // wedge image +1 / -1
  double dt = 0;             // tangential spring increment
  // Scatter targets (force, torque per particle; added to) or null. Only
  // the particles [own_lo, own_hi) are scattered to (the calling thread's
  // own, engine/thread_ownership.hpp); scatter_all: every particle (one thread).
  Vec3* scatter_force = nullptr;
  Vec3* scatter_torque = nullptr;
  long own_lo = 0, own_hi = 0;
  bool scatter_all = false;
  // Whether force and nxf are written for every touching pair. When false
  // (and the pairs are scattered) they are not written at all; the stale
  // values are never read (Engine::run stores them on the last step of
  // every run).
  bool store_results = true;
};

using PairKernelFn = void (*)(const PairKernelArgs&, long q0, long q1);

// Whether this CPU (and this build) can run the kernel; Auto always can.
bool pair_kernel_supported(PairKernel k);
// The widest supported kernel for Auto, else k itself.
PairKernel resolve_pair_kernel(PairKernel k);
// The function for k; throws std::invalid_argument if it is not supported.
PairKernelFn pair_kernel_function(PairKernel k);
const char* pair_kernel_name(PairKernel k);
// "auto", "scalar", "sse2", "avx2", "avx512"; throws std::invalid_argument
// naming the value and the choices otherwise.
PairKernel parse_pair_kernel(const std::string& name);
// parse_pair_kernel, and also rejects (std::invalid_argument, naming the
// value) a kernel that pair_kernel_supported says this CPU cannot run.
PairKernel parse_supported_pair_kernel(const std::string& name);

// One instantiation per width, each in its own translation unit compiled for
// its instruction set (pair_kernel_*.cpp).
void pair_forces_w1(const PairKernelArgs& g, long q0, long q1);
void pair_forces_w2(const PairKernelArgs& g, long q0, long q1);
void pair_forces_w4(const PairKernelArgs& g, long q0, long q1);
void pair_forces_w8(const PairKernelArgs& g, long q0, long q1);
// Whether that translation unit was compiled for its instruction set.
bool pair_forces_w2_built();
bool pair_forces_w4_built();
bool pair_forces_w8_built();

}  // namespace shz
