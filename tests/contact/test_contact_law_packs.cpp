// The contact law on SIMD packs (core/simd_pack.hpp, SSE2: in every x86-64
// build) gives, lane by lane, the bits of the law on doubles: for random
// contacts and for the edge cases the law treats apart (zero history,
// history along the normal, sliding, a receding contact whose viscous term
// would pull).
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "contact/contact_law.hpp"
#include "core/rng.hpp"

#if defined(__SSE2__)
#include "core/simd_pack.hpp"

namespace shz {
namespace {

struct Case {
  ContactKinematics k;
  PairParams pp;
  Vec3 h;
};

bool same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(ContactLawPacks, LanesEqualTheScalarLaw) {
  Rng rng(11);
  std::vector<Case> cases;
  for (int i = 0; i < 400; ++i) {
    Case c;
    Vec3 n{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
    c.k.n = n * (1.0 / norm(n));
    c.k.xi = rng.uniform(1e-7, 1e-4);
    c.k.R_star = rng.uniform(5e-4, 2e-3);
    c.k.v_c = {rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5)};
    c.pp = make_pair_params({rng.uniform(5e4, 5e6), 0.45, rng.uniform(0.0, 0.5)}, {5e6, 0.45, 0.2}, 4.1e-6);
    c.h = {rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3), rng.uniform(-1e-3, 1e-3)};
    switch (i % 5) {
      case 1: c.h = {}; break;                            // fresh contact
      case 2: c.h = c.k.n * 1e-3; break;                  // history along n
      case 3: c.k.v_c = c.k.n * 2.0; c.k.xi = 1e-6; break;  // receding fast: f_n clamps at 0
      case 4: c.h = c.h * 1e3; break;                     // far beyond the Coulomb cap: slides
      default: break;
    }
    cases.push_back(c);
  }
  int sliding = 0, clamped = 0;
  for (std::size_t i = 0; i + 1 < cases.size(); i += 2) {
    using P = Pack<2>;
    auto pk = [&](auto get) {
      P r;
      r.v[0] = get(cases[i]);
      r.v[1] = get(cases[i + 1]);
      return r;
    };
    TContactKinematics<P> k;
    k.n = {pk([](const Case& c) { return c.k.n.x; }), pk([](const Case& c) { return c.k.n.y; }),
           pk([](const Case& c) { return c.k.n.z; })};
    k.xi = pk([](const Case& c) { return c.k.xi; });
    k.R_star = pk([](const Case& c) { return c.k.R_star; });
    k.v_c = {pk([](const Case& c) { return c.k.v_c.x; }), pk([](const Case& c) { return c.k.v_c.y; }),
             pk([](const Case& c) { return c.k.v_c.z; })};
    struct {
      P E_star, G_star, mu, A_n, A_t;
    } pp{pk([](const Case& c) { return c.pp.E_star; }), pk([](const Case& c) { return c.pp.G_star; }),
         pk([](const Case& c) { return c.pp.mu; }), pk([](const Case& c) { return c.pp.A_n; }),
         pk([](const Case& c) { return c.pp.A_t; })};
    const TVec3<P> h{pk([](const Case& c) { return c.h.x; }), pk([](const Case& c) { return c.h.y; }),
                     pk([](const Case& c) { return c.h.z; })};
    const TContactForce<P> f = contact_force(k, pp, h, 1e-5);
    for (int l = 0; l < 2; ++l) {
      const Case& c = cases[i + l];
      const ContactForce s = contact_force(c.k, c.pp, c.h, 1e-5);
      sliding += s.sliding;
      clamped += s.f_n == 0;
      EXPECT_TRUE(same(f.f_n.v[l], s.f_n)) << i + l;
      EXPECT_TRUE(same(f.force.x.v[l], s.force.x) && same(f.force.y.v[l], s.force.y) &&
                  same(f.force.z.v[l], s.force.z)) << i + l;
      EXPECT_TRUE(same(f.f_t.x.v[l], s.f_t.x) && same(f.f_t.y.v[l], s.f_t.y) && same(f.f_t.z.v[l], s.f_t.z))
          << i + l;
      EXPECT_TRUE(same(f.history.x.v[l], s.history.x) && same(f.history.y.v[l], s.history.y) &&
                  same(f.history.z.v[l], s.history.z)) << i + l;
      EXPECT_EQ(f.sliding.m[l] != 0, s.sliding) << i + l;
    }
  }
  // The edge cases were reached (every fifth case slides, every fifth clamps).
  EXPECT_GE(sliding, 80);
  EXPECT_GE(clamped, 40);
}

}  // namespace
}  // namespace shz
#endif
