#include "engine/pair_search.hpp"

#include <omp.h>

#include <cmath>

#include "engine/cell_grid.hpp"

namespace shz {

namespace {
constexpr std::uint8_t kFree = static_cast<std::uint8_t>(Motion::Free);
}  // namespace

void wrap_into_wedge(Particles& p, const Wedge& wedge, std::vector<std::int8_t>& wrap) {
  const std::size_t n = p.size();
  wrap.assign(n, 0);
  if (!wedge.periodic()) return;
  // A particle well inside a sector narrower than pi (both faces farther
  // than 1e-9 (|x| + |y|)) can only have wrap_count 0: its atan2 is skipped.
  const double c = std::cos(wedge.angle), sn = std::sin(wedge.angle);
  const bool narrow = wedge.angle < kPi;
  // Every particle on its own: the same bits on any number of threads.
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& xi = p.x[i];
    const double tol = 1e-9 * (std::abs(xi.x) + std::abs(xi.y));
    if (narrow && xi.y > tol && sn * xi.x - c * xi.y > tol) continue;
    const int k = wedge.wrap_count(xi);
    if (k == 0) continue;
    const RotZ r = wedge.rotation(k);
    p.x[i] = r(p.x[i]);
    p.v[i] = r(p.v[i]);
    p.w[i] = r(p.w[i]);
    p.f[i] = r(p.f[i]);
    p.t[i] = r(p.t[i]);
    for (auto& hw : p.wall_history) hw[i] = r(hw[i]);
    wrap[i] = static_cast<std::int8_t>(k);
  }
}

void wedge_images(const std::vector<Vec3>& x, const Wedge& wedge, double cut, WedgeImages& out) {
  out.x.clear();
  out.src.clear();
  out.turn.clear();
  if (!wedge.periodic()) return;
  const RotZ plus = wedge.rotation(+1), minus = wedge.rotation(-1);
  const double c = std::cos(wedge.angle), sn = std::sin(wedge.angle);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Vec3& xi = x[i];
    const double d0 = xi.y;                  // distance to the face theta = 0
    const double d1 = sn * xi.x - c * xi.y;  // distance to the face theta = alpha
    const double r2 = xi.x * xi.x + xi.y * xi.y;
    if (d0 < cut || r2 < cut * cut) {
      out.x.push_back(plus(xi));
      out.src.push_back(static_cast<std::int32_t>(i));
      out.turn.push_back(1);
    }
    if (d1 < cut || r2 < cut * cut) {
      out.x.push_back(minus(xi));
      out.src.push_back(static_cast<std::int32_t>(i));
      out.turn.push_back(-1);
    }
  }
}

void search_pairs(const Particles& p, const WedgeImages& images, double cell, double skin, CandidateFilterFn filter,
                  PairList& list, const CellGrid* grid) {
  const std::size_t n = p.size();
  // The cells in slabs, as the particles are sorted (engine/locality_order.hpp):
  // the binned items then lie in memory about as the particles do, and each
  // particle's stencil reads runs of them near the previous particle's.
  CellGrid g = grid ? *grid : CellGrid::around(p.x, images.x, cell);
  g.axes = g.axes_by_length();
  std::vector<std::int32_t> start, items, cells, fill;
  g.bin(p.x, images.x, start, items, cells, fill);

  // Per particle in index order; the threads' buffers over contiguous
  // chunks concatenate to the same list for any thread count.
  const int nth = omp_get_max_threads();
  std::vector<std::vector<std::int32_t>> buf_a(nth), buf_b(nth);
  std::vector<std::vector<std::int8_t>> buf_k(nth);
  const long ln = static_cast<long>(n);
  const long n_items = static_cast<long>(items.size());
  // The items in bin order with what the candidate test reads of them: a
  // stencil row is then one contiguous run of each array.
  BinnedItems binned;
  binned.resize(static_cast<std::size_t>(n_items));
  const BinnedView bv(binned);
  const std::size_t old_size = list.size();
#pragma omp parallel num_threads(nth)
  {
#pragma omp for schedule(static)
    for (long t = 0; t < n_items; ++t) {
      const int e = items[t];
      const bool is_img = e >= ln;
      const int j = is_img ? images.src[e - ln] : e;
      const Vec3& x = is_img ? images.x[e - ln] : p.x[j];
      binned.x[t] = x.x;
      binned.y[t] = x.y;
      binned.z[t] = x.z;
      binned.radius[t] = p.radius[j];
      binned.id[t] = p.id[j];
      binned.j[t] = j;
      binned.image[t] = is_img ? images.turn[e - ln] : std::int8_t{0};
      binned.free[t] = p.motion[j] == kFree ? 1 : 0;
    }
    const int tid = omp_get_thread_num();
    const int tn = omp_get_num_threads();
    const long lo = ln * tid / tn, hi = ln * (tid + 1) / tn;
    // Filled here and moved to buf_* at the end: the threads' vector headers
    // share a cache line there, and every push_back writes its own.
    std::vector<std::int32_t> ba, bb;
    std::vector<std::int8_t> bk;
    // The last list's size is a good guess: candidates change little per rebuild.
    const std::size_t guess = old_size * 11 / (10 * static_cast<std::size_t>(tn)) + 16;
    ba.reserve(guess);
    bb.reserve(guess);
    bk.reserve(guess);
    std::vector<std::int32_t> sel;
    CandidateQuery cq;
    cq.skin = skin;
    for (long i = lo; i < hi; ++i) {
      const Vec3 xi = p.x[i];
      cq.x = xi.x;
      cq.y = xi.y;
      cq.z = xi.z;
      cq.radius = p.radius[i];
      cq.free = p.motion[i] == kFree;
      cq.id = p.id[i];
      cq.i = static_cast<std::int32_t>(i);
      int runs[18], total = 0;
      const int n_runs = g.stencil_runs(start.data(), g.cx(xi.x), g.cy(xi.y), g.cz(xi.z), runs, &total);
      if (sel.size() < static_cast<std::size_t>(total + kSelPad)) sel.resize(static_cast<std::size_t>(total + kSelPad));
      const int m = filter(bv, cq, runs, n_runs, sel.data());
      for (int u = 0; u < m; ++u) {
        const int t = sel[static_cast<std::size_t>(u)];
        // a = smaller id (history frame), b = partner.
        if (bv.image[t] == 0 && cq.id > bv.id[t]) {
          ba.push_back(bv.j[t]);
          bb.push_back(cq.i);
          bk.push_back(0);
        } else {
          ba.push_back(cq.i);
          bb.push_back(bv.j[t]);
          bk.push_back(bv.image[t]);
        }
      }
    }
    buf_a[tid] = std::move(ba);
    buf_b[tid] = std::move(bb);
    buf_k[tid] = std::move(bk);
  }
  // The new list reuses the old one's storage.
  std::size_t total = 0;
  for (int t = 0; t < nth; ++t) total += buf_a[t].size();
  list.a.clear();
  list.b.clear();
  list.image.clear();
  list.a.reserve(total);
  list.b.reserve(total);
  list.image.reserve(total);
  for (int t = 0; t < nth; ++t) {
    list.a.insert(list.a.end(), buf_a[t].begin(), buf_a[t].end());
    list.b.insert(list.b.end(), buf_b[t].begin(), buf_b[t].end());
    list.image.insert(list.image.end(), buf_k[t].begin(), buf_k[t].end());
  }
}

}  // namespace shz
