#include "analysis/snapshot_bundle.hpp"

#include <stdexcept>

namespace shz {

namespace {
void put(DataBundle& b, const std::string& k, const std::vector<Vec3>& v) {
  auto& d = b.f64[k];
  d.resize(3 * v.size());
  for (std::size_t i = 0; i < v.size(); ++i) { d[3 * i] = v[i].x; d[3 * i + 1] = v[i].y; d[3 * i + 2] = v[i].z; }
}
std::vector<Vec3> get(const DataBundle& b, const std::string& k, std::size_t n) {
  const auto& d = b.doubles(k);
  if (d.size() != 3 * n) throw std::runtime_error("snapshot: '" + k + "' has the wrong length");
  std::vector<Vec3> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = {d[3 * i], d[3 * i + 1], d[3 * i + 2]};
  return v;
}
template <class T, class U> std::vector<T> conv(const std::vector<U>& u) { return std::vector<T>(u.begin(), u.end()); }
}  // namespace

DataBundle snapshot_to_bundle(const Snapshot& s) {
  DataBundle b;
  b.f64["time"] = {s.time};
  b.f64["lambda"] = {s.lambda};
  const ParticleSample& p = s.particles;
  put(b, "particles/x", p.x);
  put(b, "particles/v", p.v);
  put(b, "particles/w", p.w);
  b.f64["particles/radius"] = p.radius;
  b.f64["particles/mass"] = p.mass;
  b.i64["particles/species"] = conv<std::int64_t>(p.species);
  b.u8["particles/fixed"] = p.fixed;
  const ContactSample& c = s.contacts;
  put(b, "contacts/force", c.force);
  put(b, "contacts/a", c.a);
  put(b, "contacts/b", c.b);
  b.i64["contacts/i"] = conv<std::int64_t>(c.i);
  b.i64["contacts/j"] = conv<std::int64_t>(c.j);
  b.attrs["format"] = "shearzone-snapshot-1";
  return b;
}

Snapshot snapshot_from_bundle(const DataBundle& b) {
  Snapshot s;
  s.time = b.doubles("time").at(0);
  s.lambda = b.doubles("lambda").at(0);
  ParticleSample& p = s.particles;
  p.radius = b.doubles("particles/radius");
  const std::size_t n = p.radius.size();
  p.x = get(b, "particles/x", n);
  p.v = get(b, "particles/v", n);
  p.w = get(b, "particles/w", n);
  p.mass = b.doubles("particles/mass");
  p.species = conv<std::int32_t>(b.ints("particles/species"));
  p.fixed = b.bytes("particles/fixed");
  if (p.mass.size() != n || p.species.size() != n || p.fixed.size() != n)
    throw std::runtime_error("snapshot: particle arrays of different lengths");
  ContactSample& c = s.contacts;
  c.i = conv<std::int32_t>(b.ints("contacts/i"));
  c.j = conv<std::int32_t>(b.ints("contacts/j"));
  const std::size_t m = c.i.size();
  c.force = get(b, "contacts/force", m);
  c.a = get(b, "contacts/a", m);
  c.b = get(b, "contacts/b", m);
  for (std::size_t k = 0; k < m; ++k)
    if (c.i[k] < 0 || static_cast<std::size_t>(c.i[k]) >= n || c.j[k] < -1 || c.j[k] >= static_cast<long>(n))
      throw std::runtime_error("snapshot: contact index out of range");
  return s;
}

}  // namespace shz
