#pragma once
// The pair loop (engine/pair_kernel.hpp). Included by the pair_kernel*.cpp
// files only, each compiled for its instruction set.
//
// Doubles (W = 1): one pair at a time, apart pairs skipped after the
// separation. Packs (W > 1): blocks of 16 W pairs; first the separation of
// every pair of the block, W at a time, with the particles' data loaded by
// gathers (wedge images turned per lane exactly as the scalar code turns
// them), apart pairs finished there; then the contact law on the block's
// touching pairs, packed W at a time. Results are written back lane by
// lane, in pair order, so that scattered sums are added in the same order
// for every W.
//
// Double arithmetic outside the packs is written out by component so that
// these translation units emit no out-of-line copies of shared inline
// functions compiled for a wider instruction set than the rest of the
// program (the linker could pick such a copy for every caller).
#include <algorithm>

#include "contact/contact_law.hpp"
#include "engine/pair_kernel.hpp"

namespace shz {
namespace pair_kernel_detail {

// W values per field, lane l of field f at [f][l] (packs only).
template <int W, int F>
struct Lanes {
  alignas(64) double v[F][W];
  template <class T> void put3(int f, const TVec3<T>& x) { x.x.store(v[f]); x.y.store(v[f + 1]); x.z.store(v[f + 2]); }
};

template <class T>
struct PairParamsLanes {
  T E_star, G_star, mu, A_n, A_t;
};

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
// are read with gathers from the Vec3 arrays (3 doubles per particle).
template <int W, class T>  // T: Pack<W> (core/simd_pack.hpp)
struct PackedPairs {
  using Index = typename T::Index;
  Index a, b, a3, b3;
  typename T::Mask straight;  // per lane: image == 0
  T c, s;                     // per lane: the rotation that meets a (image lanes)

  // a, b: the lanes' particles; k: their images (-1, 0, +1) as doubles.
  PackedPairs(const PairKernelArgs& g, const Index& pa, const Index& pb, const T& k) : a(pa), b(pb) {
    a3 = a + a + a;
    b3 = b + b + b;
    const T zero(0.0);
    const auto plus = k > zero;
    straight = k == zero;
    c = select(plus, T(g.rot_plus.c), T(g.rot_minus.c));
    s = select(plus, T(g.rot_plus.s), T(g.rot_minus.s));
  }
  TVec3<T> at(const Vec3* base, const Index& i3) const {
    const double* d = &base[0].x;
    return {T::gather(d, i3), T::gather(d + 1, i3), T::gather(d + 2, i3)};
  }
  // As RotZ::operator() computes it, for image lanes; the rest unchanged.
  TVec3<T> turned(const TVec3<T>& u) const {
    const TVec3<T> r{c * u.x - s * u.y, s * u.x + c * u.y, u.z};
    return {select(straight, u.x, r.x), select(straight, u.y, r.y), u.z};
  }
  PairInputs<T> inputs(const PairKernelArgs& g) const {
    return {at(g.x, a3), turned(at(g.x, b3)), T::gather(g.radius, a), T::gather(g.radius, b)};
  }
  // q: the lanes' pairs (for the history).
  PairMotion<T> motion(const PairKernelArgs& g, const Index& q) const {
    PairMotion<T> mo;
    mo.va = at(g.v, a3);
    mo.wa = at(g.w, a3);
    mo.vb = turned(at(g.v, b3));
    mo.wb = turned(at(g.w, b3));
    mo.history = at(g.history, q + q + q);
    static_assert(sizeof(PairParams) == 5 * sizeof(double), "PairParams: five doubles, gathered by field");
    const double* t = &g.table[0].E_star;
    if (g.n_species == 1) {
      mo.pp = {T(t[0]), T(t[1]), T(t[2]), T(t[3]), T(t[4])};
    } else {
      const Index sp = T::gather(g.species, a) * g.n_species + T::gather(g.species, b);
      const Index s5 = sp * 5;
      mo.pp = {T::gather(t, s5), T::gather(t + 1, s5), T::gather(t + 2, s5), T::gather(t + 3, s5),
               T::gather(t + 4, s5)};
    }
    return mo;
  }
};

// Where a pair's results go: apart (xi, and zeros where the pair touched at
// the last evaluation, see the invariant in PairList), or touching (the
// contact law's results, and the scatter).
inline void store_apart(const PairKernelArgs& g, long p, double xi) {
  if (g.overlap[p] >= 0) {
    g.force[p] = {};
    g.nxf[p] = {};
    g.history[p] = {};
  }
  g.overlap[p] = xi;
}
// f: force on a; nx: n x f_t; h: new history; ra, rb: the radii.
inline void store_touching(const PairKernelArgs& g, long q0, long q1, long p, double xi, double fx, double fy,
                           double fz, double nx, double ny, double nz, double hx, double hy, double hz, double Ra,
                           double Rb) {
  g.overlap[p] = xi;
  g.history[p] = {hx, hy, hz};
  if (g.scatter_force == nullptr) {
    g.force[p] = {fx, fy, fz};
    g.nxf[p] = {nx, ny, nz};
    return;
  }
  // Force on a, minus it on b; torques -R (n x f_t) on both; b's turned
  // back into its own frame when it meets a through a wedge image.
  const int a = g.a[p], b = g.b[p], k = g.image[p];
  const bool to_a = g.scatter_all || (g.first[a] >= q0 && g.last[a] < q1);
  const bool to_b = g.scatter_all || (g.first[b] >= q0 && g.last[b] < q1);
  if (g.store_results || !(to_a && to_b)) {
    g.force[p] = {fx, fy, fz};
    g.nxf[p] = {nx, ny, nz};
  }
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
    store_touching(g, q0, q1, q, sep.xi, c.force.x, c.force.y, c.force.z, nxf.x, nxf.y, nxf.z, c.history.x,
                   c.history.y, c.history.z, in.Ra, in.Rb);
  }
}

// W pairs at a time, in blocks: first the separation of every pair of the
// block (apart ones are done then), then the contact law on the touching
// pairs only, packed W at a time, in pair order.
template <int W, class T>
void pair_forces_packed(const PairKernelArgs& g, long q0, long q1) {
  using Index = typename T::Index;
  constexpr int B = 16 * W;  // pairs per block
  enum { DX = 0, DY, DZ, DIST, XI, RA, RB, IMG, kSep };
  enum { FO = 0, NX = 3, HI = 6, kOut = 9 };
  Lanes<B, kSep> blk;                     // separations of the block, by pair
  alignas(64) std::int32_t touching[B + W];  // block positions of touching pairs
  Lanes<W, kOut> out;
  for (long qb = q0; qb < q1; qb += B) {
    const int nb = static_cast<int>(std::min<long>(B, q1 - qb));
    for (int j = 0; j < nb; j += W) {
      const int m = std::min(W, nb - j);  // lanes past m repeat the last pair
      std::int32_t ta[W], tb[W];
      std::int8_t tk[W];
      const std::int32_t* pa = g.a + qb + j;
      const std::int32_t* pb = g.b + qb + j;
      const std::int8_t* pk = g.image + qb + j;
      if (m < W) {
        for (int l = 0; l < W; ++l) {
          const long p = qb + j + std::min(l, m - 1);
          ta[l] = g.a[p];
          tb[l] = g.b[p];
          tk[l] = g.image[p];
        }
        pa = ta;
        pb = tb;
        pk = tk;
      }
      const T k = T::from_bytes(pk);
      const PackedPairs<W, T> lanes(g, T::load_index(pa), T::load_index(pb), k);
      const PairInputs<T> in = lanes.inputs(g);
      const TSeparation<T> sep = separation(in.xa, in.xb, in.Ra, in.Rb);
      sep.d.x.store(blk.v[DX] + j);
      sep.d.y.store(blk.v[DY] + j);
      sep.d.z.store(blk.v[DZ] + j);
      sep.dist.store(blk.v[DIST] + j);
      sep.xi.store(blk.v[XI] + j);
      in.Ra.store(blk.v[RA] + j);
      in.Rb.store(blk.v[RB] + j);
      k.store(blk.v[IMG] + j);
    }
    int nt = 0;
    for (int j = 0; j < nb; ++j) {
      const double xi = blk.v[XI][j];
      if (xi > 0) touching[nt++] = j;
      else store_apart(g, qb + j, xi);
    }
    if (nt == 0) continue;
    for (int l = 0; l < W; ++l) touching[nt + l] = touching[nt - 1];
    for (int t = 0; t < nt; t += W) {
      const int m = std::min(W, nt - t);
      const Index j = T::load_index(touching + t);
      const Index q = j + static_cast<std::int32_t>(qb);
      const PackedPairs<W, T> lanes(g, T::gather(g.a, q), T::gather(g.b, q), T::gather(blk.v[IMG], j));
      TSeparation<T> sep;
      sep.d = {T::gather(blk.v[DX], j), T::gather(blk.v[DY], j), T::gather(blk.v[DZ], j)};
      sep.dist = T::gather(blk.v[DIST], j);
      sep.xi = T::gather(blk.v[XI], j);
      const T Ra = T::gather(blk.v[RA], j), Rb = T::gather(blk.v[RB], j);
      const PairMotion<T> mo = lanes.motion(g, q);
      const TContactKinematics<T> kin = sphere_kinematics(sep, mo.va, mo.wa, Ra, mo.vb, mo.wb, Rb);
      const TContactForce<T> c = contact_force(kin, mo.pp, mo.history, g.dt);
      out.put3(FO, c.force);
      out.put3(NX, cross(kin.n, c.f_t));
      out.put3(HI, c.history);
      for (int l = 0; l < m; ++l) {
        const int jl = touching[t + l];
        store_touching(g, q0, q1, qb + jl, blk.v[XI][jl], out.v[FO][l], out.v[FO + 1][l], out.v[FO + 2][l],
                       out.v[NX][l], out.v[NX + 1][l], out.v[NX + 2][l], out.v[HI][l], out.v[HI + 1][l],
                       out.v[HI + 2][l], blk.v[RA][jl], blk.v[RB][jl]);
      }
    }
  }
}

template <int W, class T>
void pair_forces(const PairKernelArgs& g, long q0, long q1) {
  if constexpr (W == 1) pair_forces_scalar(g, q0, q1);
  else pair_forces_packed<W, T>(g, q0, q1);
}

}  // namespace pair_kernel_detail
}  // namespace shz
