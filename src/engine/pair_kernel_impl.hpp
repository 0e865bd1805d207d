#pragma once
// The pair loop for W pairs at a time (engine/pair_kernel.hpp). Included by
// the pair_kernel_*.cpp files only, each compiled for its instruction set.
//
// Per group of W consecutive pairs: the particles' data are copied lane by
// lane into small arrays (wedge images rotated on the way, exactly as the
// scalar code rotates them), loaded as packs, and the separation computed;
// a group with no touching pair stops there. Otherwise the contact law runs
// on all W lanes and the results are written back lane by lane, in pair
// order, so that scattered sums are added in the same order for every W.
//
// Double arithmetic outside the packs is written out by component so that
// these translation units emit no out-of-line copies of shared inline
// functions compiled for a wider instruction set than the rest of the
// program (the linker could pick such a copy for every caller).
#include <algorithm>
#include <type_traits>

#include "contact/contact_law.hpp"
#include "engine/pair_kernel.hpp"

namespace shz {
namespace pair_kernel_detail {

template <class T>
inline T load_lanes(const double* p) {
  if constexpr (std::is_same_v<T, double>) return *p;
  else return T::load(p);
}
template <class T>
inline void store_lanes(const T& v, double* p) {
  if constexpr (std::is_same_v<T, double>) *p = v;
  else v.store(p);
}

// W values per field, lane l of field f at [f][l].
template <int W, int F>
struct Lanes {
  alignas(64) double v[F][W];
  template <class T> T get(int f) const { return load_lanes<T>(v[f]); }
  template <class T> TVec3<T> get3(int f) const { return {get<T>(f), get<T>(f + 1), get<T>(f + 2)}; }
  template <class T> void put(int f, const T& x) { store_lanes(x, v[f]); }
  template <class T> void put3(int f, const TVec3<T>& x) { put(f, x.x); put(f + 1, x.y); put(f + 2, x.z); }
  void set3(int f, int l, const Vec3& x) { v[f][l] = x.x; v[f + 1][l] = x.y; v[f + 2][l] = x.z; }
  // x turned by r (r.c, r.s), as RotZ::operator() computes it
  void set3_rotated(int f, int l, const RotZ& r, const Vec3& x) {
    v[f][l] = r.c * x.x - r.s * x.y;
    v[f + 1][l] = r.s * x.x + r.c * x.y;
    v[f + 2][l] = x.z;
  }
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

  PackedPairs(const PairKernelArgs& g, const std::int32_t* pa, const std::int32_t* pb, const std::int8_t* pk) {
    a = T::load_index(pa);
    b = T::load_index(pb);
    a3 = a + a + a;
    b3 = b + b + b;
    const T k = T::from_bytes(pk), zero(0.0);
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
  // History of pairs q + l, l < m (the last repeated past m: no read past the list).
  PairMotion<T> motion(const PairKernelArgs& g, long q, int m) const {
    PairMotion<T> mo;
    mo.va = at(g.v, a3);
    mo.wa = at(g.w, a3);
    mo.vb = turned(at(g.v, b3));
    mo.wb = turned(at(g.w, b3));
    Index l3;
    for (int l = 0; l < W; ++l) l3[l] = 3 * (l < m ? l : m - 1);
    mo.history = at(g.history + q, l3);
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

template <int W, class T>
void pair_forces(const PairKernelArgs& g, long q0, long q1) {
  enum { XI = 0, FO = 1, NX = 4, HI = 7, RA = 10, RB = 11, kOut = 12 };
  for (long q = q0; q < q1; q += W) {
    const int m = static_cast<int>(std::min<long>(W, q1 - q));  // active lanes
    PairInputs<T> in;
    // Packs: the lanes' pairs (past the end: copies of the last one).
    [[maybe_unused]] std::int32_t ta[W], tb[W];
    [[maybe_unused]] std::int8_t tk[W];
    const std::int32_t* pa = g.a + q;
    const std::int32_t* pb = g.b + q;
    const std::int8_t* pk = g.image + q;
    if constexpr (W == 1) {
      in = load_inputs(g, q);
    } else {
      if (m < W) {
        for (int l = 0; l < W; ++l) {
          const long p = q + std::min(l, m - 1);
          ta[l] = g.a[p];
          tb[l] = g.b[p];
          tk[l] = g.image[p];
        }
        pa = ta;
        pb = tb;
        pk = tk;
      }
    }
    [[maybe_unused]] const auto lanes = [&] {
      if constexpr (W == 1) return 0;
      else return PackedPairs<W, T>(g, pa, pb, pk);
    }();
    if constexpr (W > 1) in = lanes.inputs(g);
    const TSeparation<T> sep = separation(in.xa, in.xb, in.Ra, in.Rb);
    Lanes<W, kOut> out;
    out.put(XI, sep.xi);
    bool any = false;
    for (int l = 0; l < m; ++l) any |= out.v[XI][l] > 0;
    if (!any) {
      // Apart: xi, and zeros where the pair touched at the last evaluation
      // (see the invariant in PairList).
      for (int l = 0; l < m; ++l) {
        const long p = q + l;
        if (g.overlap[p] >= 0) {
          g.force[p] = {};
          g.nxf[p] = {};
          g.history[p] = {};
        }
        g.overlap[p] = out.v[XI][l];
      }
      continue;
    }
    PairMotion<T> mo;
    if constexpr (W == 1) mo = load_motion(g, q);
    else mo = lanes.motion(g, q, m);
    const TContactKinematics<T> kin = sphere_kinematics(sep, mo.va, mo.wa, in.Ra, mo.vb, mo.wb, in.Rb);
    const TContactForce<T> c = contact_force(kin, mo.pp, mo.history, g.dt);
    out.put3(FO, c.force);
    out.put3(NX, cross(kin.n, c.f_t));
    out.put3(HI, c.history);
    out.put(RA, in.Ra);
    out.put(RB, in.Rb);
    for (int l = 0; l < m; ++l) {
      const long p = q + l;
      const double xi = out.v[XI][l];
      if (!(xi > 0)) {
        if (g.overlap[p] >= 0) {
          g.force[p] = {};
          g.nxf[p] = {};
          g.history[p] = {};
        }
        g.overlap[p] = xi;
        continue;
      }
      const double fx = out.v[FO][l], fy = out.v[FO + 1][l], fz = out.v[FO + 2][l];
      const double nx = out.v[NX][l], ny = out.v[NX + 1][l], nz = out.v[NX + 2][l];
      g.overlap[p] = xi;
      g.force[p] = {fx, fy, fz};
      g.nxf[p] = {nx, ny, nz};
      g.history[p] = {out.v[HI][l], out.v[HI + 1][l], out.v[HI + 2][l]};
      if (g.scatter_force == nullptr) continue;
      // Force on a, minus it on b; torques -R (n x f_t) on both; b's turned
      // back into its own frame when it meets a through a wedge image.
      const int a = g.a[p], b = g.b[p], k = g.image[p];
      Vec3* sf = g.scatter_force;
      Vec3* st = g.scatter_torque;
      const double ra = -out.v[RA][l], rb = -out.v[RB][l];
      if (g.scatter_all || (g.first[a] >= q0 && g.last[a] < q1)) {
        sf[a].x += fx; sf[a].y += fy; sf[a].z += fz;
        st[a].x += ra * nx; st[a].y += ra * ny; st[a].z += ra * nz;
      }
      if (g.scatter_all || (g.first[b] >= q0 && g.last[b] < q1)) {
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
  }
}

}  // namespace pair_kernel_detail
}  // namespace shz
