#include "engine/engine_state.hpp"

#include <algorithm>
#include <stdexcept>

#include "core/hash.hpp"

namespace shz {

namespace {
void put_vec3(DataBundle& b, const std::string& name, const std::vector<Vec3>& v) {
  auto& d = b.f64[name];
  d.resize(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    d[3 * i] = v[i].x;
    d[3 * i + 1] = v[i].y;
    d[3 * i + 2] = v[i].z;
  }
}
std::vector<Vec3> get_vec3(const DataBundle& b, const std::string& name) {
  const auto& d = b.doubles(name);
  std::vector<Vec3> v(d.size() / 3);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return v;
}
template <class T, class U>
std::vector<T> cast_vec(const std::vector<U>& u) {
  return std::vector<T>(u.begin(), u.end());
}
std::uint64_t pair_key(std::int64_t ia, std::int64_t ib) {
  return (static_cast<std::uint64_t>(ia) << 32) | static_cast<std::uint64_t>(ib);
}
std::string wall_key(const char* what, int wi) { return std::string("engine/") + what + std::to_string(wi); }
}  // namespace

DataBundle save_state(const EngineState& s, const WallSet& walls, double damping, double dt) {
  static_assert(sizeof(Vec3) == 3 * sizeof(double));
  const Particles& p = s.p;
  DataBundle b;
  b.i64["engine/id"] = p.id;
  b.i64["engine/species"] = cast_vec<std::int64_t>(p.species);
  b.u8["engine/motion"] = p.motion;
  b.f64["engine/radius"] = p.radius;
  b.f64["engine/mass"] = p.mass;
  b.f64["engine/inv_mass"] = p.inv_mass;
  b.f64["engine/inv_inertia"] = p.inv_inertia;
  put_vec3(b, "engine/x", p.x);
  put_vec3(b, "engine/v", p.v);
  put_vec3(b, "engine/w", p.w);
  put_vec3(b, "engine/f", p.f);
  put_vec3(b, "engine/t", p.t);
  for (int wi = 0; wi < kMaxWalls; ++wi) put_vec3(b, wall_key("wall_history_", wi), p.wall_history[wi]);
  put_vec3(b, "engine/x_ref", s.x_ref);
  b.i64["engine/pair_a"] = cast_vec<std::int64_t>(s.pairs.a);
  b.i64["engine/pair_b"] = cast_vec<std::int64_t>(s.pairs.b);
  b.i64["engine/pair_image"] = cast_vec<std::int64_t>(s.pairs.image);
  put_vec3(b, "engine/pair_history", s.pairs.history);
  put_vec3(b, "engine/pair_force", s.pairs.force);
  put_vec3(b, "engine/pair_nxf", s.pairs.nxf);
  b.f64["engine/pair_overlap"] = s.pairs.overlap;
  b.f64["engine/disk_torque"] = s.disk_torque;
  for (int wi = 0; wi < kMaxWalls; ++wi) put_vec3(b, wall_key("wall_force_", wi), s.wall_force[wi]);
  std::vector<double> omega;
  for (const auto& fl : walls.floors) {
    omega.push_back(fl.omega_inner);
    omega.push_back(fl.omega_outer);
  }
  for (const auto& c : walls.cylinders) omega.push_back(c.omega);
  b.f64["engine/wall_omega"] = omega;
  b.f64["engine/scalars"] = {s.glued_omega, s.time, damping, dt};
  b.i64["engine/counters"] = {s.steps, s.rebuilds, s.need_rebuild ? 1 : 0, s.have_forces ? 1 : 0};
  return b;
}

void restore_state(const DataBundle& b, EngineState& out, WallSet& walls, double& damping, double& dt) {
  EngineState s;
  Particles& p = s.p;
  p.id = b.ints("engine/id");
  p.species = cast_vec<std::int32_t>(b.ints("engine/species"));
  p.motion = b.bytes("engine/motion");
  p.radius = b.doubles("engine/radius");
  p.mass = b.doubles("engine/mass");
  p.inv_mass = b.doubles("engine/inv_mass");
  p.inv_inertia = b.doubles("engine/inv_inertia");
  p.x = get_vec3(b, "engine/x");
  p.v = get_vec3(b, "engine/v");
  p.w = get_vec3(b, "engine/w");
  p.f = get_vec3(b, "engine/f");
  p.t = get_vec3(b, "engine/t");
  for (int wi = 0; wi < kMaxWalls; ++wi) p.wall_history[wi] = get_vec3(b, wall_key("wall_history_", wi));
  const std::size_t n = p.id.size();
  if (p.x.size() != n || p.radius.size() != n || p.motion.size() != n)
    throw std::runtime_error("engine state: inconsistent particle arrays");
  s.x_ref = get_vec3(b, "engine/x_ref");
  PairList& pl = s.pairs;
  pl.a = cast_vec<std::int32_t>(b.ints("engine/pair_a"));
  pl.b = cast_vec<std::int32_t>(b.ints("engine/pair_b"));
  pl.image = cast_vec<std::int8_t>(b.ints("engine/pair_image"));
  pl.history = get_vec3(b, "engine/pair_history");
  pl.force = get_vec3(b, "engine/pair_force");
  // Checkpoints written before n x f_t was stored carry the torques instead,
  // which are never read back (the next step recomputes every pair): zeros do.
  if (b.f64.count("engine/pair_nxf")) pl.nxf = get_vec3(b, "engine/pair_nxf");
  else pl.nxf.assign(pl.a.size(), Vec3{});
  pl.overlap = b.doubles("engine/pair_overlap");
  for (std::size_t q = 0; q < pl.a.size(); ++q)
    if (pl.a[q] < 0 || pl.b[q] < 0 || static_cast<std::size_t>(pl.a[q]) >= n || static_cast<std::size_t>(pl.b[q]) >= n)
      throw std::runtime_error("engine state: pair index out of range");
  const std::size_t np = pl.a.size();
  if (pl.b.size() != np || pl.image.size() != np || pl.history.size() != np || pl.force.size() != np ||
      pl.nxf.size() != np || pl.overlap.size() != np)
    throw std::runtime_error("engine state: inconsistent pair arrays");
  s.disk_torque = b.doubles("engine/disk_torque");
  for (int wi = 0; wi < kMaxWalls; ++wi) s.wall_force[wi] = get_vec3(b, wall_key("wall_force_", wi));
  for (int wi = 0; wi < walls.count(); ++wi)
    if (s.wall_force[wi].size() != n) s.wall_force[wi].assign(n, Vec3{});
  const auto& omega = b.doubles("engine/wall_omega");
  const auto& sc = b.doubles("engine/scalars");
  const auto& ct = b.ints("engine/counters");
  if (omega.size() < 2 * walls.floors.size() + walls.cylinders.size() || sc.size() < 4 || ct.size() < 4)
    throw std::runtime_error("engine state: missing wall speeds, scalars or counters");
  std::size_t k = 0;
  for (auto& fl : walls.floors) {
    fl.omega_inner = omega[k++];
    fl.omega_outer = omega[k++];
  }
  for (auto& c : walls.cylinders) c.omega = omega[k++];
  s.glued_omega = sc[0];
  s.time = sc[1];
  damping = sc[2];
  dt = sc[3];
  s.steps = ct[0];
  s.rebuilds = ct[1];
  s.need_rebuild = ct[2] != 0;
  s.have_forces = ct[3] != 0;
  out = std::move(s);
}

std::string state_digest(const EngineState& s, int n_walls) {
  const Particles& p = s.p;
  const std::size_t n = p.size();
  std::vector<std::int32_t> by_id(n);
  for (std::size_t i = 0; i < n; ++i) by_id[i] = static_cast<std::int32_t>(i);
  std::sort(by_id.begin(), by_id.end(), [&](int u, int v) { return p.id[u] < p.id[v]; });
  // A particle's wedge wrap depends only on where it is, so the lab-frame
  // state is already canonical.
  Fnv1a h;
  h.add_value(s.steps);
  for (int i : by_id) {
    h.add_value(p.id[i]);
    h.add_value(p.x[i]);
    h.add_value(p.v[i]);
    h.add_value(p.w[i]);
    for (int wi = 0; wi < n_walls; ++wi) h.add_value(p.wall_history[wi][i]);
  }
  std::vector<std::pair<std::uint64_t, Vec3>> hist;
  for (std::size_t q = 0; q < s.pairs.size(); ++q)
    if (!(s.pairs.history[q] == Vec3{}))
      hist.emplace_back(pair_key(p.id[s.pairs.a[q]], p.id[s.pairs.b[q]]), s.pairs.history[q]);
  std::sort(hist.begin(), hist.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
  for (const auto& [k, v] : hist) {
    h.add_value(k);
    h.add_value(v);
  }
  return h.hex();
}

}  // namespace shz
