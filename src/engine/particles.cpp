#include "engine/particles.hpp"

namespace shz {

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<std::int32_t>& order, std::vector<T>& tmp) {
  tmp.resize(a.size());
  for (std::size_t k = 0; k < order.size(); ++k) tmp[k] = a[order[k]];
  a.swap(tmp);
}
}  // namespace

namespace {
// f(array) for every per-particle array of p.
template <class F>
void each_array(Particles& p, F&& f) {
  f(p.id);
  f(p.species);
  f(p.motion);
  for (auto* a : {&p.radius, &p.mass, &p.inv_mass, &p.inv_inertia}) f(*a);
  for (auto* a : {&p.x, &p.v, &p.w, &p.f, &p.t}) f(*a);
  for (auto& h : p.wall_history) f(h);
}
}  // namespace

void Particles::reserve(std::size_t n) {
  each_array(*this, [n](auto& a) { a.reserve(n); });
}

void Particles::resize(std::size_t n) {
  each_array(*this, [n](auto& a) { a.resize(n); });
}

void Particles::permute(const std::vector<std::int32_t>& order) {
  std::vector<std::int64_t> ti; apply(id, order, ti);
  std::vector<std::int32_t> ts; apply(species, order, ts);
  std::vector<std::uint8_t> tm; apply(motion, order, tm);
  std::vector<double> td;
  apply(radius, order, td); apply(mass, order, td); apply(inv_mass, order, td); apply(inv_inertia, order, td);
  std::vector<Vec3> tv;
  apply(x, order, tv); apply(v, order, tv); apply(w, order, tv); apply(f, order, tv); apply(t, order, tv);
  for (auto& h : wall_history) apply(h, order, tv);
}

}  // namespace shz
