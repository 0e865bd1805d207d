// Google Benchmark micro-benchmarks of the engine's two inner loops, each in
// every width this CPU runs:
//  - BM_PairKernel/<width>/particles:<N>/prefetch:<0|1>: the pair loop
//    (engine/pair_kernel.hpp) over a whole Verlet list, scattering into the
//    particles' accumulators as on one thread, without and with the
//    particles' prefetch (the engine turns it on from 32 768 particles on);
//    counters: pairs/s, seconds per pair, the fraction of listed pairs that
//    touch;
//  - BM_CandidateFilter/<width>/<N>: the neighbour search's candidate test
//    (engine/candidate_filter.hpp) for every particle over its 3x3x3 stencil
//    of binned items; counters: particles/s, items tested per particle.
// N = 4 000 … 256 000 particles (4 L^3, L = 10 … 40): from a bed whose
// particles' data fit in a 1 MiB second-level cache to one far beyond the
// last level.
//
// The bed is synthetic, so that it is built in well under a second and is
// the same on every machine: a face-centred cubic packing of spheres of
// radius 1.5 mm +- 1 %, nearest neighbours 0.3 % closer than a diameter,
// positions jittered by +- 0.05 % of a diameter, in the engine's order (in
// slabs up to ~70 000 particles, along a Morton curve above:
// engine/locality_order.hpp); random velocities (+-1 mm/s) and spins
// (+-1 rad/s). Its list holds the nearest neighbours: 6 per particle inside
// the bed, 5.4-5.9 with its surface (half-list; a settled shear-cell bed
// holds 4.4), ~3/4 of them touching (as there). Material B of SPEC §1 (E 5
// MPa, nu 0.4, mu 0.2), dt 1e-5 s.
//
// Usage: build/bench_kernels [Google Benchmark options], e.g.
//   build/bench_kernels --benchmark_filter=PairKernel/avx512
// The shear-cell workloads are timed by `shearzone bench` and
// `bench_shear_cell` instead.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "contact/pair_params.hpp"
#include "core/rng.hpp"
#include "core/vec3.hpp"
#include "engine/candidate_filter.hpp"
#include "engine/cell_grid.hpp"
#include "engine/locality_order.hpp"
#include "engine/pair_kernel.hpp"
#include "io/runtime_env.hpp"

namespace {

using namespace shz;

constexpr double kRadius = 1.5e-3;
constexpr double kSkin = 0.1 * 2 * kRadius * 1.01;  // the engine's default skin: 0.1 of the largest diameter

struct Bed {
  std::vector<Vec3> x, v, w, f, t;
  std::vector<double> radius;
  std::vector<std::int32_t> species;
  std::vector<std::int64_t> id;
  // the Verlet list, in generator order (a: the smaller index)
  std::vector<std::int32_t> a, b;
  std::vector<std::int8_t> image;
  std::vector<Vec3> history, force, nxf;
  std::vector<double> overlap;
  double cut = 0;  // cell size of the neighbour search: 2 R_max + skin
  // the neighbour search's grid, its binning (CellGrid::bin) and its items
  CellGrid grid;
  std::vector<std::int32_t> start, items;
  BinnedItems binned;
};

// The particles of the bed of edge L (4 L^3) and back.
constexpr long bed_size(long edge) { return 4 * edge * edge * edge; }
int lattice_edge(long n) { return static_cast<int>(std::lround(std::cbrt(static_cast<double>(n) / 4))); }

// The candidate test's query for particle i of the bed.
CandidateQuery query_of(const Bed& bed, std::size_t i) {
  CandidateQuery q;
  q.x = bed.x[i].x;
  q.y = bed.x[i].y;
  q.z = bed.x[i].z;
  q.radius = bed.radius[i];
  q.skin = kSkin;
  q.id = bed.id[i];
  q.i = static_cast<std::int32_t>(i);
  return q;
}

// The FCC bed of 4 L^3 particles described at the top.
Bed make_bed(int L) {
  Bed bed;
  Rng rng(20261217);
  const double d = 2 * kRadius;
  const double spacing = d * (1 - 3e-3);     // nearest-neighbour distance
  const double a = spacing * 1.4142135623730951;  // cube edge of the FCC cell
  const double basis[4][3] = {{0, 0, 0}, {0.5, 0.5, 0}, {0.5, 0, 0.5}, {0, 0.5, 0.5}};
  std::vector<Vec3> x;
  for (int i = 0; i < L; ++i)
    for (int j = 0; j < L; ++j)
      for (int k = 0; k < L; ++k)
        for (const auto& o : basis)
          x.push_back({(i + o[0]) * a + rng.uniform(-5e-4, 5e-4) * d, (j + o[1]) * a + rng.uniform(-5e-4, 5e-4) * d,
                       (k + o[2]) * a + rng.uniform(-5e-4, 5e-4) * d});
  const std::size_t n = x.size();
  double r_max = 0;
  std::vector<double> r(n);
  for (double& ri : r) {
    ri = kRadius * rng.uniform(0.99, 1.01);
    r_max = std::max(r_max, ri);
  }
  bed.cut = 2 * r_max + kSkin;
  std::vector<std::int32_t> order;
  locality_order(x, CellGrid::around(x, bed.cut), order);
  for (std::size_t k = 0; k < n; ++k) {
    bed.x.push_back(x[static_cast<std::size_t>(order[k])]);
    bed.radius.push_back(r[static_cast<std::size_t>(order[k])]);
    bed.v.push_back({rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)});
    bed.w.push_back({rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    bed.id.push_back(static_cast<std::int64_t>(k));
  }
  bed.f.assign(n, {});
  bed.t.assign(n, {});
  bed.species.assign(n, 0);
  // The binned items of the neighbour search (Engine::rebuild: no images,
  // every particle free).
  bed.grid = CellGrid::around(bed.x, bed.cut);
  bed.grid.axes = bed.grid.axes_by_length();  // as Engine::rebuild
  bed.grid.bin(bed.x, bed.start, bed.items);
  bed.binned.resize(bed.items.size());
  for (std::size_t s = 0; s < bed.items.size(); ++s) {
    const auto j = static_cast<std::size_t>(bed.items[s]);
    bed.binned.x[s] = bed.x[j].x;
    bed.binned.y[s] = bed.x[j].y;
    bed.binned.z[s] = bed.x[j].z;
    bed.binned.radius[s] = bed.radius[j];
    bed.binned.id[s] = bed.id[j];
    bed.binned.j[s] = static_cast<std::int32_t>(j);
    bed.binned.image[s] = 0;
    bed.binned.free[s] = 1;
  }
  // The list: the candidate test's pairs of each particle (within R_i + R_j
  // + skin, listed by the smaller index), in index order.
  const BinnedView bv(bed.binned);
  std::vector<std::int32_t> sel;
  for (std::size_t i = 0; i < n; ++i) {
    const CandidateQuery q = query_of(bed, i);
    int runs[18], total = 0;
    const int n_runs = bed.grid.stencil_runs(bed.start.data(), bed.grid.cx(q.x), bed.grid.cy(q.y),
                                             bed.grid.cz(q.z), runs, &total);
    sel.resize(static_cast<std::size_t>(total));
    const int m = filter_candidates_scalar(bv, q, runs, n_runs, sel.data());
    std::vector<std::int32_t> partners;
    for (int u = 0; u < m; ++u) partners.push_back(bv.j[sel[static_cast<std::size_t>(u)]]);
    std::sort(partners.begin(), partners.end());
    for (std::int32_t j : partners) {
      bed.a.push_back(static_cast<std::int32_t>(i));
      bed.b.push_back(j);
    }
  }
  const std::size_t np = bed.a.size();
  bed.image.assign(np, 0);
  bed.history.assign(np, {});
  bed.force.assign(np, {});
  bed.nxf.assign(np, {});
  bed.overlap.assign(np, 0.0);  // a fresh list: unknown (PairList)
  return bed;
}

// One bed per size, built on first use and kept for every width.
Bed& bed_of(int L) {
  static std::vector<std::pair<int, Bed>> beds;
  for (auto& [l, bed] : beds)
    if (l == L) return bed;
  beds.emplace_back(L, make_bed(L));
  return beds.back().second;
}

void BM_PairKernel(benchmark::State& st, PairKernel kernel) {
  Bed& bed = bed_of(lattice_edge(st.range(0)));
  const Material B{5e6, 0.4, 0.2};
  const PairParams pp = make_pair_params(B, B, 4.1e-6);
  PairKernelArgs g;
  g.a = bed.a.data();
  g.b = bed.b.data();
  g.image = bed.image.data();
  g.force = bed.force.data();
  g.nxf = bed.nxf.data();
  g.history = bed.history.data();
  g.overlap = bed.overlap.data();
  g.x = bed.x.data();
  g.v = bed.v.data();
  g.w = bed.w.data();
  g.radius = bed.radius.data();
  g.species = bed.species.data();
  g.n_particles = static_cast<long>(bed.x.size());
  g.prefetch = st.range(1) != 0;  // the engine times both ways on its bed (engine/prefetch_tuner.hpp)
  g.table = &pp;
  g.n_species = 1;
  g.dt = 1e-5;
  g.scatter_force = bed.f.data();
  g.scatter_torque = bed.t.data();
  g.scatter_all = true;
  g.store_results = false;  // as every step of a run but its last
  const PairKernelFn fn = pair_kernel_function(kernel);
  const long np = static_cast<long>(bed.a.size());
  fn(g, 0, np);  // the first evaluation clears the fresh list's unknown overlaps
  for (auto _ : st) {
    fn(g, 0, np);
    benchmark::ClobberMemory();
  }
  long touching = 0;
  for (double xi : bed.overlap) touching += xi > 0 ? 1 : 0;
  st.SetItemsProcessed(st.iterations() * np);
  st.counters["pairs_per_particle"] = static_cast<double>(np) / static_cast<double>(bed.x.size());
  st.counters["touching_fraction"] = static_cast<double>(touching) / static_cast<double>(np);
  // seconds per pair (printed with an SI prefix: 5.2n is 5.2 ns)
  st.counters["time_per_pair"] = benchmark::Counter(
      static_cast<double>(np), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_CandidateFilter(benchmark::State& st, CandidateFilterFn filter) {
  Bed& bed = bed_of(lattice_edge(st.range(0)));
  const std::size_t n = bed.x.size();
  const CellGrid& g = bed.grid;
  const BinnedView bv(bed.binned);
  std::vector<std::int32_t> sel(1024);
  long tested = 0, passed = 0;
  for (auto _ : st) {
    tested = passed = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const CandidateQuery q = query_of(bed, i);
      int runs[18], total = 0;
      const int n_runs = g.stencil_runs(bed.start.data(), g.cx(q.x), g.cy(q.y), g.cz(q.z), runs, &total);
      if (sel.size() < static_cast<std::size_t>(total + kSelPad)) sel.resize(static_cast<std::size_t>(total + kSelPad));
      passed += filter(bv, q, runs, n_runs, sel.data());
      tested += total;
    }
    benchmark::DoNotOptimize(passed);
  }
  st.SetItemsProcessed(st.iterations() * static_cast<long>(n));
  st.counters["items_per_particle"] = static_cast<double>(tested) / static_cast<double>(n);
  st.counters["pairs_per_particle"] = static_cast<double>(passed) / static_cast<double>(n);
}

// Beds of 4 L^3 particles for these L.
constexpr long kEdges[] = {10, 13, 16, 20, 25, 30, 40};
void sizes(benchmark::internal::Benchmark* b) {
  for (long edge : kEdges) b->Arg(bed_size(edge));
}

void register_all() {
  for (PairKernel k : {PairKernel::Scalar, PairKernel::SSE2, PairKernel::AVX2, PairKernel::AVX512}) {
    if (!pair_kernel_supported(k)) continue;
    auto* b = benchmark::RegisterBenchmark((std::string("BM_PairKernel/") + pair_kernel_name(k)).c_str(), BM_PairKernel, k);
    b->ArgNames({"particles", "prefetch"})->Unit(benchmark::kMillisecond);
    // the particles' prefetch (PairKernelArgs::prefetch) exists for the packed widths only
    for (long edge : kEdges)
      for (int pf : {0, 1})
        if (pf == 0 || k != PairKernel::Scalar) b->Args({bed_size(edge), pf});
  }
  benchmark::RegisterBenchmark("BM_CandidateFilter/scalar", BM_CandidateFilter, &filter_candidates_scalar)
      ->Apply(sizes)
      ->Unit(benchmark::kMillisecond);
  if (pair_kernel_supported(PairKernel::AVX2) && filter_candidates_w4_built())
    benchmark::RegisterBenchmark("BM_CandidateFilter/avx2", BM_CandidateFilter, &filter_candidates_w4)
        ->Apply(sizes)
        ->Unit(benchmark::kMillisecond);
  if (pair_kernel_supported(PairKernel::AVX512) && filter_candidates_w8_built())
    benchmark::RegisterBenchmark("BM_CandidateFilter/avx512", BM_CandidateFilter, &filter_candidates_w8)
        ->Apply(sizes)
        ->Unit(benchmark::kMillisecond);
}

}  // namespace

int main(int argc, char** argv) {
  shz::io::reexec_with_runtime_defaults(argv);  // as the shearzone binary (io/runtime_env.hpp)
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
