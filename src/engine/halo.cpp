#include "engine/halo.hpp"

#include <algorithm>

namespace shz {

void Halo::Member::clear() {
  for (auto* v : {&imported, &import_from, &import_slot, &exported}) v->clear();
  for (auto* v : {&ex[0], &ev[0], &ew[0], &ex[1], &ev[1], &ew[1]}) v->clear();
  base = 0;
}

void Halo::clear(int members) {
  member_.resize(static_cast<std::size_t>(members));
  for (Member& f : member_) f.clear();
  size_ = 0;
  forget();
}

void Halo::build(long n, const std::function<int(std::int32_t)>& owner) {
  const int tn = members();
  n_ = n;
  size_ = 0;
  forget();
  for (int k = 0; k < tn; ++k) {
    Member& f = member_[k];
    std::sort(f.imported.begin(), f.imported.end());
    f.imported.erase(std::unique(f.imported.begin(), f.imported.end()), f.imported.end());
    f.base = size_;
    size_ += static_cast<long>(f.imported.size());
  }
  for (int k = 0; k < tn; ++k)
    for (std::int32_t i : member_[k].imported) member_[owner(i)].exported.push_back(i);
  for (Member& f : member_) {
    std::sort(f.exported.begin(), f.exported.end());
    f.exported.erase(std::unique(f.exported.begin(), f.exported.end()), f.exported.end());
    for (int buffer = 0; buffer < 2; ++buffer) {
      f.ex[buffer].resize(f.exported.size());
      f.ev[buffer].resize(f.exported.size());
      f.ew[buffer].resize(f.exported.size());
    }
  }
  for (Member& f : member_) {
    f.import_from.resize(f.imported.size());
    f.import_slot.resize(f.imported.size());
    for (std::size_t e = 0; e < f.imported.size(); ++e) {
      const std::int32_t i = f.imported[e];
      const int o = owner(i);
      const auto& ex = member_[o].exported;
      f.import_from[e] = o;
      f.import_slot[e] = static_cast<std::int32_t>(std::lower_bound(ex.begin(), ex.end(), i) - ex.begin());
    }
  }
}

std::int32_t Halo::tail_index(int m, std::int32_t i) const {
  const Member& f = member_[m];
  const auto it = std::lower_bound(f.imported.begin(), f.imported.end(), i);
  return static_cast<std::int32_t>(n_ + f.base + (it - f.imported.begin()));
}

// Kept across the steps of a run rather than grown and trimmed at every
// step: the growth zero-fills the tail on the master thread, and the
// importers' first writes would then take those lines from its cache
// (docs/performance-history.md, "Exports without a barrier").
void Halo::grow_tail(Particles& p) {
  const std::size_t n = p.size(), need = n + static_cast<std::size_t>(size_);
  if (p.x.size() == need) return;
  // Reserved with room, so that a growth neither reallocates nor (as a plain
  // resize past the capacity would) doubles the capacity.
  const std::size_t room = need + need / 256 + 64;
  auto fit = [&](auto& v) {
    if (v.capacity() < need) v.reserve(room);
    v.resize(need);
  };
  fit(p.x);
  fit(p.v);
  fit(p.w);
  fit(p.radius);
  fit(p.species);
  tail_static_ = false;
}

void Halo::trim_tail(Particles& p) {
  const std::size_t n = p.size();
  if (p.x.size() == n) return;
  p.x.resize(n);
  p.v.resize(n);
  p.w.resize(n);
  p.radius.resize(n);
  p.species.resize(n);
  tail_static_ = false;
}

void Halo::export_from(int m, const Particles& p) {
  Member& f = member_[m];
  const Vec3* x = p.x.data();
  const Vec3* v = p.v.data();
  const Vec3* w = p.w.data();
  Vec3* ex = f.ex[buffer_].data();
  Vec3* ev = f.ev[buffer_].data();
  Vec3* ew = f.ew[buffer_].data();
  for (std::size_t k = 0; k < f.exported.size(); ++k) {
    const std::int32_t i = f.exported[k];
    ex[k] = x[i];
    ev[k] = v[i];
    ew[k] = w[i];
  }
}

void Halo::import_into(int m, Particles& p) const {
  const Member& f = member_[m];
  const long n = static_cast<long>(p.size());
  const int buffer = buffer_;
  Vec3* x = p.x.data();
  Vec3* v = p.v.data();
  Vec3* w = p.w.data();
  double* radius = p.radius.data();
  std::int32_t* species = p.species.data();
  for (std::size_t e = 0; e < f.imported.size(); ++e) {
    const Member& src = member_[f.import_from[e]];
    const std::int32_t k = f.import_slot[e];
    const long j = n + f.base + static_cast<long>(e);
    x[j] = src.ex[buffer][k];
    v[j] = src.ev[buffer][k];
    w[j] = src.ew[buffer][k];
  }
  if (tail_static_) return;
  for (std::size_t e = 0; e < f.imported.size(); ++e) {
    const std::int32_t i = f.imported[e];
    const long j = n + f.base + static_cast<long>(e);
    radius[j] = radius[i];
    species[j] = species[i];
  }
}

void Halo::exchanged(bool next_exported) {
  tail_static_ = true;
  exports_ready_ = next_exported;
  if (next_exported) buffer_ = 1 - buffer_;
}

std::size_t Halo::bytes() const {
  std::size_t b = 0;
  for (const Member& f : member_)
    b += (f.imported.capacity() + f.import_from.capacity() + f.import_slot.capacity() + f.exported.capacity()) *
             sizeof(std::int32_t) +
         (f.ex[0].capacity() + f.ev[0].capacity() + f.ew[0].capacity() + f.ex[1].capacity() + f.ev[1].capacity() +
          f.ew[1].capacity()) *
             sizeof(Vec3);
  return b;
}

}  // namespace shz
