#pragma once
// The pair loop (engine/pair_kernel.hpp). Included by the pair_kernel*.cpp
// files only, each compiled for its instruction set.
//
// Doubles (W = 1): one pair at a time, apart pairs skipped after the
// separation. Packs (W > 1): first the separation of W consecutive pairs,
// with the particles' data loaded by gathers (wedge images turned per lane
// exactly as the scalar code turns them) and the pairs' old histories by
// contiguous loads; apart pairs are finished there, touching ones queued
// (SIMD compress: contiguous, in pair order). Then the contact law on the
// queue, W at a time, whenever 16 W are queued and at the end. Results are
// written back lane by lane, in pair order, so that scattered sums are added
// in the same order for every W.
//
// Double arithmetic outside the packs is written out by component so that
// these translation units emit no out-of-line copies of shared inline
// functions compiled for a wider instruction set than the rest of the
// program (the linker could pick such a copy for every caller).
#include <algorithm>

#include "contact/contact_law.hpp"
#include "engine/pair_kernel.hpp"
#include "engine/param_lanes.hpp"

namespace shz {
namespace pair_kernel_detail {

// The particles' data of W pairs, as the contact law takes them: b's
// vectors already turned through the pair's wedge image.
template <class T>
struct PairInputs {
  TVec3<T> xa, xb;
  T Ra, Rb;
};
template <class T>
struct PairMotion {
  TVec3<T> va, wa, vb, wb, history;
  PairParamsLanes<T> pp;
};

// Plain doubles: pair p.
inline PairInputs<double> load_inputs(const PairKernelArgs& g, long p) {
  const int a = g.a[p], b = g.b[p], k = g.image[p];
  PairInputs<double> in;
  in.xa = g.x[a];
  in.xb = g.x[b];
  if (k != 0) {
    const RotZ& r = k > 0 ? g.rot_plus : g.rot_minus;
    in.xb = r(in.xb);
  }
  in.Ra = g.radius[a];
  in.Rb = g.radius[b];
  return in;
}
inline PairMotion<double> load_motion(const PairKernelArgs& g, long p) {
  const int a = g.a[p], b = g.b[p], k = g.image[p];
  PairMotion<double> mo;
  mo.va = g.v[a];
  mo.wa = g.w[a];
  mo.vb = g.v[b];
  mo.wb = g.w[b];
  if (k != 0) {
    const RotZ& r = k > 0 ? g.rot_plus : g.rot_minus;
    mo.vb = r(mo.vb);
    mo.wb = r(mo.wb);
  }
  mo.history = g.history[p];
  const PairParams& pp = g.table[g.species[a] * g.n_species + g.species[b]];
  mo.pp = {pp.E_star, pp.G_star, pp.mu, pp.A_n, pp.A_t};
  return mo;
}

// Packs: the W pairs whose a, b and image are given, lane by lane. Vectors
// are read from the Vec3 arrays (3 doubles per particle) by gather_xyz
// (core/simd_pack.hpp), with the indices in memory.
template <int W, class T>  // T: Pack<W> (core/simd_pack.hpp)
struct PackedPairs {
  using Index = typename T::Index;
  Index a, b;
  typename T::Mask straight;  // per lane: image == 0
  bool any_image;             // some lane meets a through a wedge image
  T c, s;                     // per lane: the rotation that meets a (image lanes)

  // a, b: the lanes' particles; k: their images (-1, 0, +1) as doubles.
  PackedPairs(const PairKernelArgs& g, const Index& pa, const Index& pb, const T& k) : a(pa), b(pb) {
    const T zero(0.0);
    const auto plus = k > zero;
    straight = k == zero;
    any_image = T::greater_bits(k * k, zero) != 0;
    c = select(plus, T(g.rot_plus.c), T(g.rot_minus.c));
    s = select(plus, T(g.rot_plus.s), T(g.rot_minus.s));
  }
  // As RotZ::operator() computes it, for image lanes; the rest unchanged
  // (and no arithmetic at all for packs without image lanes: every pack of
  // a full cell, most packs of a wedge).
  TVec3<T> turned(const TVec3<T>& u) const {
    if (!any_image) return u;
    const TVec3<T> r{c * u.x - s * u.y, s * u.x + c * u.y, u.z};
    return {select(straight, u.x, r.x), select(straight, u.y, r.y), u.z};
  }
  PairInputs<T> inputs(const PairKernelArgs& g, const std::int32_t* ia, const std::int32_t* ib) const {
    return {at(g.x, ia), turned(at(g.x, ib)), T::gather(g.radius, a), T::gather(g.radius, b)};
  }
  static TVec3<T> at(const Vec3* base, const std::int32_t* idx) {
    TVec3<T> u;
    T::gather_xyz(&base[0].x, idx, u.x, u.y, u.z);
    return u;
  }
  // The lanes' motion (ia, ib: the lanes' a and b in memory; pp: the pair
  // parameters by species pair); history not filled (the caller has it).
  PairMotion<T> motion(const PairKernelArgs& g, const std::int32_t* ia, const std::int32_t* ib,
                       const ParamLookup<W, T>& pp) const {
    PairMotion<T> mo;
    mo.va = at(g.v, ia);
    mo.wa = at(g.w, ia);
    mo.vb = turned(at(g.v, ib));
    mo.wb = turned(at(g.w, ib));
    mo.pp = pp.single() ? pp.broadcast() : pp(T::gather(g.species, a) * g.n_species + T::gather(g.species, b));
    return mo;
  }
};

// With PairKernelArgs::prefetch, the data of the particle this far ahead of
// a pack's first a (in index order) are prefetched, once per pack. Why: a
// particle's data are first read, as b, by its lowest-index neighbour, often
// hundreds of indices earlier, and the hardware prefetchers do not follow
// the gathers. In slabs a pair's particles are up to about two slabs apart
// (engine/locality_order.hpp): 2048 covers that, at ~270 KiB of particle
// data (docs/performance.md, "The pair loop").
inline constexpr long kPrefetchAhead = 2048;
// Always inlined: GCC 12 finds a function of nothing but prefetches free of
// side effects and deletes its calls before it would inline it.
template <int W>
[[gnu::always_inline]] inline void prefetch_particle(const PairKernelArgs& g, long i) {
  if (i >= g.n_particles) return;
  __builtin_prefetch(&g.x[i]);
  __builtin_prefetch(&g.v[i]);
  __builtin_prefetch(&g.w[i]);
  __builtin_prefetch(&g.radius[i]);
  if (g.n_species > 1) __builtin_prefetch(&g.species[i]);
  if (g.scatter_force != nullptr) {
    __builtin_prefetch(&g.scatter_force[i], 1);
    __builtin_prefetch(&g.scatter_torque[i], 1);
  }
}

// Where a pair's results go: apart (xi, and zeros where the pair touched at
// the last evaluation, see the invariant in PairList), or touching (the
// contact law's results, and the scatter; the caller stores xi).
inline void clear_results(const PairKernelArgs& g, long p) {
  g.force[p] = {};
  g.nxf[p] = {};
  g.history[p] = {};
}
inline void store_apart(const PairKernelArgs& g, long p, double xi) {
  if (g.overlap[p] >= 0) clear_results(g, p);
  g.overlap[p] = xi;
}
// Whether particle i is one the caller scatters to.
inline bool owned(const PairKernelArgs& g, long i) { return g.scatter_all || (i >= g.own_lo && i < g.own_hi); }
// Force f on a, minus it on b; torques -R (n x f_t) on both, b's turned back
// into its own frame when it meets a through a wedge image; each only where
// to_a / to_b.
inline void scatter_pair(const PairKernelArgs& g, bool to_a, bool to_b, int a, int b, int k, double fx, double fy,
                         double fz, double nx, double ny, double nz, double Ra, double Rb) {
  Vec3* sf = g.scatter_force;
  Vec3* st = g.scatter_torque;
  const double ra = -Ra, rb = -Rb;
  if (to_a) {
    sf[a].x += fx; sf[a].y += fy; sf[a].z += fz;
    st[a].x += ra * nx; st[a].y += ra * ny; st[a].z += ra * nz;
  }
  if (to_b) {
    const double tx = rb * nx, ty = rb * ny, tz = rb * nz;
    if (k == 0) {
      sf[b].x -= fx; sf[b].y -= fy; sf[b].z -= fz;
      st[b].x += tx; st[b].y += ty; st[b].z += tz;
    } else {
      const RotZ& r = k > 0 ? g.rot_minus : g.rot_plus;
      sf[b].x -= r.c * fx - r.s * fy; sf[b].y -= r.s * fx + r.c * fy; sf[b].z -= fz;
      st[b].x += r.c * tx - r.s * ty; st[b].y += r.s * tx + r.c * ty; st[b].z += tz;
    }
  }
}
// Pair p of particles a, b and image k; f: force on a; nx: n x f_t; h: new
// history; Ra, Rb: the radii.
inline void store_touching(const PairKernelArgs& g, long p, int a, int b, int k, double fx, double fy, double fz,
                           double nx, double ny, double nz, double hx, double hy, double hz, double Ra, double Rb) {
  g.history[p] = {hx, hy, hz};
  if (g.scatter_force == nullptr || g.store_results) {
    g.force[p] = {fx, fy, fz};
    g.nxf[p] = {nx, ny, nz};
  }
  if (g.scatter_force == nullptr) return;
  scatter_pair(g, owned(g, a), owned(g, b), a, b, k, fx, fy, fz, nx, ny, nz, Ra, Rb);
}

// One pair at a time, on doubles.
inline void pair_forces_scalar(const PairKernelArgs& g, long q0, long q1) {
  for (long q = q0; q < q1; ++q) {
    const PairInputs<double> in = load_inputs(g, q);
    const TSeparation<double> sep = separation(in.xa, in.xb, in.Ra, in.Rb);
    if (!(sep.xi > 0)) {
      store_apart(g, q, sep.xi);
      continue;
    }
    const PairMotion<double> mo = load_motion(g, q);
    const ContactKinematics kin = sphere_kinematics(sep, mo.va, mo.wa, in.Ra, mo.vb, mo.wb, in.Rb);
    const ContactForce c = contact_force(kin, mo.pp, mo.history, g.dt);
    const Vec3 nxf = cross(kin.n, c.f_t);
    g.overlap[q] = sep.xi;
    store_touching(g, q, g.a[q], g.b[q], g.image[q], c.force.x, c.force.y, c.force.z, nxf.x, nxf.y, nxf.z,
                   c.history.x, c.history.y, c.history.z, in.Ra, in.Rb);
  }
}

// The touching pairs that the separation pass found, queued in pair order
// with what the contact law needs of that pass: stored contiguously (SIMD
// compress), so that the law's pass loads W of them at once instead of
// gathering them lane by lane.
template <int W>
struct TouchingQueue {
  static constexpr int kBatch = 16 * W;  // the law runs once this many are queued
  static constexpr int kCap = kBatch + 2 * W;  // + one pack's compress + the padding of the last pack
  enum { DX = 0, DY, DZ, DIST, XI, RA, RB, IMG, HX, HY, HZ, kFields };
  alignas(64) double v[kFields][kCap];
  alignas(64) std::int32_t q[kCap], a[kCap], b[kCap];
  int n = 0;
  void copy(int to, int from) {
    for (int f = 0; f < kFields; ++f) v[f][to] = v[f][from];
    q[to] = q[from];
    a[to] = a[from];
    b[to] = b[from];
  }
};

// The contact law on queue entries [0, count) (count: a multiple of W; real
// entries end at `real`, those past it repeat the last one), results written
// back lane by lane in pair order; then entries [count, n) move to the front.
// The law runs on every pack first and the scalar write-back follows in a
// loop of its own: interleaved, each pack's write-back waited for its law's
// chain of square roots and divisions and filled the reorder window, so the
// next pack's law could not start meanwhile.
template <int W, class T>
void law_on_queue(const PairKernelArgs& g, TouchingQueue<W>& tq, const ParamLookup<W, T>& pp, int count,
                  int real) {
  using Q = TouchingQueue<W>;
  enum { FO = 0, NX = 3, HI = 6, kOut = 9 };
  static_assert(Q::kCap % W == 0, "queue capacity: whole packs");
  alignas(64) double out[kOut][Q::kCap];
  for (int t = 0; t < count; t += W) {
    const PackedPairs<W, T> lanes(g, T::load_index(tq.a + t), T::load_index(tq.b + t), T::load(tq.v[Q::IMG] + t));
    TSeparation<T> sep;
    sep.d = {T::load(tq.v[Q::DX] + t), T::load(tq.v[Q::DY] + t), T::load(tq.v[Q::DZ] + t)};
    sep.dist = T::load(tq.v[Q::DIST] + t);
    sep.xi = T::load(tq.v[Q::XI] + t);
    const T Ra = T::load(tq.v[Q::RA] + t), Rb = T::load(tq.v[Q::RB] + t);
    PairMotion<T> mo = lanes.motion(g, tq.a + t, tq.b + t, pp);
    mo.history = {T::load(tq.v[Q::HX] + t), T::load(tq.v[Q::HY] + t), T::load(tq.v[Q::HZ] + t)};
    const TContactKinematics<T> kin = sphere_kinematics(sep, mo.va, mo.wa, Ra, mo.vb, mo.wb, Rb);
    const TContactForce<T> c = contact_force(kin, mo.pp, mo.history, g.dt);
    const TVec3<T> nxf = cross(kin.n, c.f_t);
    c.force.x.store(out[FO] + t); c.force.y.store(out[FO + 1] + t); c.force.z.store(out[FO + 2] + t);
    nxf.x.store(out[NX] + t); nxf.y.store(out[NX + 1] + t); nxf.z.store(out[NX + 2] + t);
    c.history.x.store(out[HI] + t); c.history.y.store(out[HI + 1] + t); c.history.z.store(out[HI + 2] + t);
  }
  for (int e = 0; e < std::min(count, real); ++e)
    store_touching(g, tq.q[e], tq.a[e], tq.b[e], static_cast<int>(tq.v[Q::IMG][e]), out[FO][e],
                   out[FO + 1][e], out[FO + 2][e], out[NX][e], out[NX + 1][e], out[NX + 2][e], out[HI][e],
                   out[HI + 1][e], out[HI + 2][e], tq.v[Q::RA][e], tq.v[Q::RB][e]);
  const int rest = tq.n - count;
  for (int r = 0; r < rest; ++r) tq.copy(r, count + r);
  tq.n = std::max(rest, 0);
}

// W pairs at a time: the separation (apart pairs are done then), the touching
// ones queued; the contact law on the queue, W at a time, in pair order,
// whenever a batch is full and at the end.
template <int W, class T>
void pair_forces_packed(const PairKernelArgs& g, long q0, long q1) {
  using Index = typename T::Index;
  using Q = TouchingQueue<W>;
  Q tq;
  const ParamLookup<W, T> pp(g.table, g.n_species * g.n_species);
  const T zero(0.0);
  alignas(64) static constexpr std::int32_t kLanes[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  const Index lane_index = T::load_index(kLanes);
  for (long qb = q0; qb < q1; qb += W) {
    const int m = static_cast<int>(std::min<long>(W, q1 - qb));  // lanes past m repeat the last pair
    std::int32_t ta[W], tb[W];
    std::int8_t tk[W];
    const std::int32_t* pa = g.a + qb;
    const std::int32_t* pb = g.b + qb;
    const std::int8_t* pk = g.image + qb;
    if (m < W) {
      for (int l = 0; l < W; ++l) {
        const long p = qb + std::min(l, m - 1);
        ta[l] = g.a[p];
        tb[l] = g.b[p];
        tk[l] = g.image[p];
      }
      pa = ta;
      pb = tb;
      pk = tk;
    }
    if (g.prefetch) prefetch_particle<W>(g, static_cast<long>(pa[0]) + kPrefetchAhead);
    const T k = T::from_bytes(pk);
    const Index ia = T::load_index(pa), ib = T::load_index(pb);
    const PackedPairs<W, T> lanes(g, ia, ib, k);
    const PairInputs<T> in = lanes.inputs(g, pa, pb);
    const TSeparation<T> sep = separation(in.xa, in.xb, in.Ra, in.Rb);
    const unsigned valid = (1u << m) - 1u;
    const unsigned touch = T::greater_bits(sep.xi, zero) & valid;
    // Every lane's overlap, and store_apart's clearing of the pairs that are
    // apart now and touched at the last evaluation (overlap >= 0): rare, so
    // a branch that is nearly always skipped, instead of one per apart pair.
    if (m == W) {
      unsigned ended = ~touch & valid & T::greater_equal_bits(T::load(g.overlap + qb), zero);
      sep.xi.store(g.overlap + qb);
      for (; ended != 0; ended &= ended - 1u) clear_results(g, qb + __builtin_ctz(ended));
    } else {
      alignas(64) double xi[W];
      sep.xi.store(xi);
      for (int l = 0; l < m; ++l) {
        if ((touch >> l) & 1u) g.overlap[qb + l] = xi[l];
        else store_apart(g, qb + l, xi[l]);
      }
    }
    if (touch == 0) continue;
    const int n = tq.n;
    sep.d.x.compress_store(tq.v[Q::DX] + n, touch);
    sep.d.y.compress_store(tq.v[Q::DY] + n, touch);
    sep.d.z.compress_store(tq.v[Q::DZ] + n, touch);
    sep.dist.compress_store(tq.v[Q::DIST] + n, touch);
    sep.xi.compress_store(tq.v[Q::XI] + n, touch);
    in.Ra.compress_store(tq.v[Q::RA] + n, touch);
    in.Rb.compress_store(tq.v[Q::RB] + n, touch);
    k.compress_store(tq.v[Q::IMG] + n, touch);
    // The old histories of the W pairs: contiguous, so loaded here at once
    // rather than gathered for the touching ones later.
    TVec3<T> h;
    if (m == W) {
      T::load_xyz(&g.history[qb].x, h.x, h.y, h.z);
    } else {
      std::int32_t hq[W];
      for (int l = 0; l < W; ++l) hq[l] = static_cast<std::int32_t>(qb + std::min(l, m - 1));
      h = lanes.at(g.history, hq);
    }
    h.x.compress_store(tq.v[Q::HX] + n, touch);
    h.y.compress_store(tq.v[Q::HY] + n, touch);
    h.z.compress_store(tq.v[Q::HZ] + n, touch);
    T::compress_store(tq.q + n, touch, lane_index + static_cast<std::int32_t>(qb));
    T::compress_store(tq.a + n, touch, ia);
    T::compress_store(tq.b + n, touch, ib);
    tq.n = n + __builtin_popcount(touch);
    if (tq.n >= Q::kBatch) law_on_queue<W, T>(g, tq, pp, tq.n / W * W, tq.n);
  }
  if (tq.n == 0) return;
  // The last pack: entries past the queue's end repeat its last one.
  const int real = tq.n, padded = (real + W - 1) / W * W;
  for (int e = real; e < padded; ++e) tq.copy(e, real - 1);
  law_on_queue<W, T>(g, tq, pp, padded, real);
}

template <int W, class T>
void pair_forces(const PairKernelArgs& g, long q0, long q1) {
  if constexpr (W == 1) pair_forces_scalar(g, q0, q1);
  else pair_forces_packed<W, T>(g, q0, q1);
}

}  // namespace pair_kernel_detail
}  // namespace shz
