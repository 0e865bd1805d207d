#include "run/snapshot_builder.hpp"

#include <algorithm>
#include <numeric>

namespace shz::run {

namespace {
std::vector<std::int32_t> id_order(const Particles& p) {
  std::vector<std::int32_t> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return p.id[a] < p.id[b]; });
  return order;
}
}  // namespace

ParticleSample particle_sample(const Engine& e, std::vector<std::int64_t>* ids) {
  const Particles& p = e.particles();
  const auto order = id_order(p);
  ParticleSample s;
  s.x.reserve(p.size());
  for (int i : order) {
    s.x.push_back(p.x[i]);
    s.v.push_back(p.v[i]);
    s.w.push_back(p.w[i]);
    s.radius.push_back(p.radius[i]);
    s.mass.push_back(p.mass[i]);
    s.species.push_back(p.species[i]);
    s.fixed.push_back(p.motion[i]);
    if (ids) ids->push_back(p.id[i]);
  }
  return s;
}

Snapshot make_snapshot(const Engine& e, double lambda) {
  Snapshot snap;
  snap.time = e.time();
  snap.lambda = lambda;
  snap.particles = particle_sample(e);
  const Particles& p = e.particles();
  std::vector<std::int32_t> rank(p.size());
  const auto order = id_order(p);
  for (std::size_t k = 0; k < order.size(); ++k) rank[order[k]] = static_cast<std::int32_t>(k);
  ContactSample& c = snap.contacts;
  e.for_each_contact([&](int i, int j, const Vec3& f, const Vec3& a, const Vec3& b) {
    c.force.push_back(f);
    c.a.push_back(a);
    c.b.push_back(b);
    c.i.push_back(rank[i]);
    c.j.push_back(j < 0 ? -1 : rank[j]);
  });
  return snap;
}

}  // namespace shz::run
