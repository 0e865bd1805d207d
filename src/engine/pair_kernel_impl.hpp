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

template <int W, class T>
void pair_forces(const PairKernelArgs& g, long q0, long q1) {
  enum { XA = 0, XB = 3, RA = 6, RB = 7, kGeom = 8 };
  enum { VA = 0, WA = 3, VB = 6, WB = 9, H = 12, E = 15, G = 16, MU = 17, AN = 18, AT = 19, kMotion = 20 };
  enum { XI = 0, FO = 1, NX = 4, HI = 7, kOut = 10 };
  for (long q = q0; q < q1; q += W) {
    const int m = static_cast<int>(std::min<long>(W, q1 - q));  // active lanes; the rest repeat the last
    Lanes<W, kGeom> geo;
    for (int l = 0; l < W; ++l) {
      const long p = q + std::min(l, m - 1);
      const int a = g.a[p], b = g.b[p], k = g.image[p];
      geo.set3(XA, l, g.x[a]);
      if (k == 0) geo.set3(XB, l, g.x[b]);
      else geo.set3_rotated(XB, l, k > 0 ? g.rot_plus : g.rot_minus, g.x[b]);
      geo.v[RA][l] = g.radius[a];
      geo.v[RB][l] = g.radius[b];
    }
    const T Ra = geo.template get<T>(RA), Rb = geo.template get<T>(RB);
    const TSeparation<T> sep = separation(geo.template get3<T>(XA), geo.template get3<T>(XB), Ra, Rb);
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
    Lanes<W, kMotion> mot;
    for (int l = 0; l < W; ++l) {
      const long p = q + std::min(l, m - 1);
      const int a = g.a[p], b = g.b[p], k = g.image[p];
      mot.set3(VA, l, g.v[a]);
      mot.set3(WA, l, g.w[a]);
      if (k == 0) {
        mot.set3(VB, l, g.v[b]);
        mot.set3(WB, l, g.w[b]);
      } else {
        const RotZ& r = k > 0 ? g.rot_plus : g.rot_minus;
        mot.set3_rotated(VB, l, r, g.v[b]);
        mot.set3_rotated(WB, l, r, g.w[b]);
      }
      mot.set3(H, l, g.history[p]);
      const PairParams& pp = g.table[g.species[a] * g.n_species + g.species[b]];
      mot.v[E][l] = pp.E_star;
      mot.v[G][l] = pp.G_star;
      mot.v[MU][l] = pp.mu;
      mot.v[AN][l] = pp.A_n;
      mot.v[AT][l] = pp.A_t;
    }
    const TContactKinematics<T> kin =
        sphere_kinematics(sep, mot.template get3<T>(VA), mot.template get3<T>(WA), Ra, mot.template get3<T>(VB),
                          mot.template get3<T>(WB), Rb);
    const PairParamsLanes<T> pp{mot.template get<T>(E), mot.template get<T>(G), mot.template get<T>(MU),
                                mot.template get<T>(AN), mot.template get<T>(AT)};
    const TContactForce<T> c = contact_force(kin, pp, mot.template get3<T>(H), g.dt);
    out.put3(FO, c.force);
    out.put3(NX, cross(kin.n, c.f_t));
    out.put3(HI, c.history);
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
      const double ra = -geo.v[RA][l], rb = -geo.v[RB][l];
      sf[a].x += fx; sf[a].y += fy; sf[a].z += fz;
      st[a].x += ra * nx; st[a].y += ra * ny; st[a].z += ra * nz;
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

}  // namespace pair_kernel_detail
}  // namespace shz
