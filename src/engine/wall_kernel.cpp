#include "engine/wall_kernel.hpp"

#include <omp.h>

#include <stdexcept>

namespace shz {

WallKernelFn wall_kernel_function(PairKernel k) {
  switch (k) {
    case PairKernel::Scalar: return wall_forces_w1;
    case PairKernel::SSE2: return wall_forces_w2;
    case PairKernel::AVX2: return wall_forces_w4;
    case PairKernel::AVX512: return wall_forces_w8;
    default: throw std::invalid_argument("wall kernel: resolve the pair kernel first");
  }
}

void wall_contacts(WallKernelFn fn, const WallSet& walls, const Particles& p, const PairTable& table, double dt,
                   long p0, long p1, std::array<WallContacts, kMaxWalls>& out) {
  WallKernelArgs a;
  a.walls = &walls;
  a.x = p.x.data();
  a.v = p.v.data();
  a.w = p.w.data();
  a.radius = p.radius.data();
  a.motion = p.motion.data();
  a.species = p.species.data();
  a.table = table.size() > 0 ? &table.wall(0) : nullptr;
  a.n_species = table.size();
  a.dt = dt;
  a.p0 = p0;
  a.p1 = p1;
  for (int wi = 0; wi < walls.count(); ++wi) {
    a.wall = wi;
    a.history = p.wall_history[wi].data();
    a.out = &out[wi];
    fn(a);
  }
}

double wall_contacts_seconds(WallKernelFn fn, const WallSet& walls, const Particles& p, const PairTable& table,
                             double dt, int reps) {
  // Into scratch lists; the sum keeps the compiler from dropping the work.
  const long n = static_cast<long>(p.size());
  std::vector<std::array<WallContacts, kMaxWalls>> scratch(static_cast<std::size_t>(omp_get_max_threads()));
  double sink = 0;
  const double t0 = omp_get_wtime();
  for (int r = 0; r < reps; ++r) {
#pragma omp parallel reduction(+ : sink)
    {
      const int tid = omp_get_thread_num(), tn = omp_get_num_threads();
      std::array<WallContacts, kMaxWalls>& wc = scratch[tid];
      wall_contacts(fn, walls, p, table, dt, n * tid / tn, n * (tid + 1) / tn, wc);
      for (int wi = 0; wi < walls.count(); ++wi)
        for (long e = 0; e < wc[wi].n; ++e) sink += wc[wi].out[WallContacts::FZ][e] + wc[wi].out[WallContacts::TZ][e];
    }
  }
  const double t = omp_get_wtime() - t0;
  volatile double keep = sink;
  (void)keep;
  return reps > 0 ? t / reps : 0.0;
}

}  // namespace shz
