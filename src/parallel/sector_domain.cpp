#include "parallel/sector_domain.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <limits>
#ifdef __GLIBC__
#include <malloc.h>
#endif
#include <stdexcept>
#include <unordered_map>

#include "engine/locality_order.hpp"
#include "parallel/communicator.hpp"

namespace shz::parallel {

namespace {

// Byte records of the messages: a particle, a spring, a pair.
struct Out {
  std::vector<char> b;
  template <class T> void put(const T& v) {
    const std::size_t n = b.size();
    b.resize(n + sizeof(T));  // amortised growth; cheaper than insert per field
    std::memcpy(b.data() + n, &v, sizeof(T));
  }
};
struct In {
  const char* p;
  const char* e;
  explicit In(const std::vector<char>& v) : p(v.data()), e(v.data() + v.size()) {}
  bool more() const { return p < e; }
  template <class T> T get() {
    if (p + sizeof(T) > e) throw std::logic_error("rank message: short record");
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
  }
};

// A pair's record in a gather: a, b, image, history, force, nxf, overlap.
constexpr std::size_t kPairRecordBytes = 8 + 8 + 1 + 3 * sizeof(Vec3) + 8;

// Everything Particles holds of particle i, after its global index.
void put_particle(Out& o, const Particles& p, std::size_t i, std::int64_t g) {
  o.put(g);
  o.put(p.id[i]);
  o.put(p.species[i]);
  o.put(p.motion[i]);
  o.put(p.radius[i]);
  o.put(p.mass[i]);
  o.put(p.inv_mass[i]);
  o.put(p.inv_inertia[i]);
  o.put(p.x[i]);
  o.put(p.v[i]);
  o.put(p.w[i]);
  o.put(p.f[i]);
  o.put(p.t[i]);
  for (const auto& h : p.wall_history) o.put(h[i]);
}
// put_particle's fields (after the global index) into particle i of p.
void get_fields(In& in, Particles& p, std::size_t i) {
  p.id[i] = in.get<std::int64_t>();
  p.species[i] = in.get<std::int32_t>();
  p.motion[i] = in.get<std::uint8_t>();
  p.radius[i] = in.get<double>();
  p.mass[i] = in.get<double>();
  p.inv_mass[i] = in.get<double>();
  p.inv_inertia[i] = in.get<double>();
  p.x[i] = in.get<Vec3>();
  p.v[i] = in.get<Vec3>();
  p.w[i] = in.get<Vec3>();
  p.f[i] = in.get<Vec3>();
  p.t[i] = in.get<Vec3>();
  for (auto& h : p.wall_history) h[i] = in.get<Vec3>();
}
// A put_particle record appended to p; returns its global index.
std::int64_t get_particle(In& in, Particles& p) {
  const auto g = in.get<std::int64_t>();
  const std::size_t i = p.size();
  p.resize(i + 1);
  get_fields(in, p, i);
  return g;
}
// A put_particle record into place: its global index g is its index in w
// (sized `total`); returns it.
std::size_t get_particle_at(In& in, Particles& w, std::size_t total) {
  const auto g = in.get<std::int64_t>();
  if (g < 0 || static_cast<std::size_t>(g) >= total) throw std::logic_error("rank gather: global index out of range");
  const auto i = static_cast<std::size_t>(g);
  get_fields(in, w, i);
  return i;
}
// The state's scalars (clock, disk, list flags): the same in a part and the whole.
void copy_scalars(EngineState& to, const EngineState& from) {
  to.glued_omega = from.glued_omega;
  to.time = from.time;
  to.steps = from.steps;
  to.rebuilds = from.rebuilds;
  to.need_rebuild = from.need_rebuild;
  to.have_forces = from.have_forces;
}
void append(Particles& d, const Particles& s, std::size_t i) {
  d.id.push_back(s.id[i]);
  d.species.push_back(s.species[i]);
  d.motion.push_back(s.motion[i]);
  d.radius.push_back(s.radius[i]);
  d.mass.push_back(s.mass[i]);
  d.inv_mass.push_back(s.inv_mass[i]);
  d.inv_inertia.push_back(s.inv_inertia[i]);
  d.x.push_back(s.x[i]);
  d.v.push_back(s.v[i]);
  d.w.push_back(s.w[i]);
  d.f.push_back(s.f[i]);
  d.t.push_back(s.t[i]);
  for (std::size_t k = 0; k < s.wall_history.size(); ++k) d.wall_history[k].push_back(s.wall_history[k][i]);
}
template <class T>
std::vector<T> pick(const std::vector<T>& v, const std::vector<std::int32_t>& idx) {
  std::vector<T> o(idx.size());
  for (std::size_t k = 0; k < idx.size(); ++k) o[k] = v[static_cast<std::size_t>(idx[k])];
  return o;
}
std::vector<std::vector<char>> bytes_of(std::vector<Out>& o, long long& counter) {
  std::vector<std::vector<char>> b(o.size());
  for (std::size_t r = 0; r < o.size(); ++r) {
    counter += static_cast<long long>(o[r].b.size());
    b[r] = std::move(o[r].b);
  }
  return b;
}

}  // namespace

SectorDomain::SectorDomain(const Wedge& wedge) : SectorDomain(wedge, parallel::rank(), parallel::size()) {}

SectorDomain::SectorDomain(const Wedge& wedge, int rank, int ranks)
    : wedge_(wedge), regions_(RankRegions::sectors(wedge, ranks)), rank_(rank) {
  if (const char* v = std::getenv("SHZ_REBALANCE_AT")) rebalance_at_ = std::stod(v);
}

void SectorDomain::choose_regions(const EngineState& whole) {
  const Particles& w = whole.p;
  if (w.size() == 0) return;
  if (!chosen_) {
    double r_max = 0;
    for (double R : w.radius) r_max = std::max(r_max, R);
    // The same whole state, the same regions (or refusal) on every rank.
    regions_ = RankRegions::balanced(wedge_, regions_.ranks(), w.x, 2 * r_max);
    chosen_ = true;
  } else {
    const double imb = RankRegions::imbalance(regions_.counts(w.x));
    worst_imbalance_ = std::max(worst_imbalance_, imb);
    if (imb > rebalance_at_) {
      regions_ = regions_.rebalanced(w.x);
      ++rebalances_;
    }
  }
  counts_ = regions_.counts(w.x);
}

double SectorDomain::max_all(double v) { return parallel::max_all(v); }

std::vector<std::int32_t> SectorDomain::local_subset(const EngineState& whole,
                                                     std::vector<std::uint8_t>& owned_out) const {
  const Particles& w = whole.p;
  const std::size_t n = w.size();
  std::vector<std::uint8_t> need(n, 0);  // 2: owned, 1: ghost
  for (std::size_t i = 0; i < n; ++i)
    if (regions_.owner(w.x[i]) == rank_) need[i] = 2;
  const PairList& pl = whole.pairs;
  for (std::size_t q = 0; q < pl.size(); ++q) {
    const auto a = static_cast<std::size_t>(pl.a[q]), b = static_cast<std::size_t>(pl.b[q]);
    if (need[a] != 2 && need[b] != 2) continue;
    need[a] = std::max<std::uint8_t>(need[a], 1);
    need[b] = std::max<std::uint8_t>(need[b], 1);
  }
  std::vector<std::int32_t> local;
  owned_out.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (need[i] == 0) continue;
    local.push_back(static_cast<std::int32_t>(i));
    owned_out.push_back(need[i] == 2 ? 1 : 0);
  }
  return local;
}

void SectorDomain::scatter(EngineState& s, int n_walls) {
  choose_regions(s);
  const Particles& w = s.p;
  const std::size_t n = w.size();
  std::vector<std::uint8_t> own;
  const std::vector<std::int32_t> local = local_subset(s, own);
  EngineState loc;
  Particles& p = loc.p;
  p.reserve(local.size());
  for (std::int32_t i : local) append(p, w, static_cast<std::size_t>(i));
  if (s.x_ref.size() == n) loc.x_ref = pick(s.x_ref, local);
  if (s.disk_torque.size() == n) loc.disk_torque = pick(s.disk_torque, local);
  for (int wi = 0; wi < kMaxWalls; ++wi)
    if (s.wall_force[wi].size() == n && (wi < n_walls || n > 0)) loc.wall_force[wi] = pick(s.wall_force[wi], local);
  std::vector<std::int32_t> to_local(n, -1);
  for (std::size_t k = 0; k < local.size(); ++k) to_local[static_cast<std::size_t>(local[k])] = static_cast<std::int32_t>(k);
  const PairList& pw = s.pairs;
  PairList& pl = loc.pairs;
  for (std::size_t q = 0; q < pw.size(); ++q) {
    const std::int32_t a = to_local[static_cast<std::size_t>(pw.a[q])], b = to_local[static_cast<std::size_t>(pw.b[q])];
    if (a < 0 || b < 0 || (!own[static_cast<std::size_t>(a)] && !own[static_cast<std::size_t>(b)])) continue;
    pl.a.push_back(a);
    pl.b.push_back(b);
    pl.image.push_back(pw.image[q]);
    pl.history.push_back(pw.history[q]);
    pl.force.push_back(pw.force[q]);
    pl.nxf.push_back(pw.nxf[q]);
    pl.overlap.push_back(pw.overlap[q]);
  }
  copy_scalars(loc, s);
  gidx_.assign(local.begin(), local.end());
  owned_ = own;
  std::vector<std::int32_t> ghosts;
  std::vector<int> owner;
  for (std::size_t k = 0; k < local.size(); ++k) {
    if (own[k]) continue;
    ghosts.push_back(static_cast<std::int32_t>(k));
    owner.push_back(regions_.owner(w.x[static_cast<std::size_t>(local[k])]));
  }
  halo_.build(gidx_, ghosts, owner, regions_.ranks());
  s = std::move(loc);
#ifdef __GLIBC__
  // The whole cell's arrays are free now: their pages go back to the system,
  // so that a rank's resident memory is its part's (docs/mpi.md, "Memory").
  malloc_trim(0);
#endif
}

std::vector<char> SectorDomain::pack_owned(const EngineState& s, int n_walls) const {
  const Particles& p = s.p;
  const std::size_t n = p.size();
  if (s.x_ref.size() != n || s.disk_torque.size() != n)
    throw std::logic_error("rank gather: a state without its rebuild's arrays");
  for (int wi = 0; wi < n_walls; ++wi)
    if (s.wall_force[wi].size() != n) throw std::logic_error("rank gather: wall forces missing");
  Out o;
  long m = 0;
  for (std::size_t i = 0; i < n; ++i) m += owned_[i];
  // Room for every record: a particle's fields, its walls', and a pair's.
  const std::size_t per_particle = 8 + 8 + 4 + 1 + 4 * 8 + 5 * sizeof(Vec3) + p.wall_history.size() * sizeof(Vec3) +
                                   sizeof(Vec3) + 8 + static_cast<std::size_t>(n_walls) * sizeof(Vec3);
  o.b.reserve(8 + static_cast<std::size_t>(m) * per_particle + s.pairs.size() * kPairRecordBytes);
  o.put(m);
  for (std::size_t i = 0; i < n; ++i) {
    if (!owned_[i]) continue;
    put_particle(o, p, i, gidx_[i]);
    o.put(s.x_ref[i]);
    o.put(s.disk_torque[i]);
    for (int wi = 0; wi < n_walls; ++wi) o.put(s.wall_force[wi][i]);
  }
  // The pairs its owned particles listed (generator owned): each pair once.
  const PairList& pl = s.pairs;
  for (std::size_t q = 0; q < pl.size(); ++q) {
    if (!owned_[static_cast<std::size_t>(pl.generator(q))]) continue;
    o.put(gidx_[static_cast<std::size_t>(pl.a[q])]);
    o.put(gidx_[static_cast<std::size_t>(pl.b[q])]);
    o.put(pl.image[q]);
    o.put(pl.history[q]);
    o.put(pl.force[q]);
    o.put(pl.nxf[q]);
    o.put(pl.overlap[q]);
  }
  return std::move(o.b);
}

EngineState SectorDomain::assemble(const std::vector<std::vector<char>>& all, const EngineState& scalars, int n_walls) {
  std::size_t total = 0;
  for (const auto& b : all) {
    In in(b);
    total += static_cast<std::size_t>(in.get<long>());
  }
  EngineState whole;
  Particles& w = whole.p;
  w.resize(total);
  whole.x_ref.resize(total);
  whole.disk_torque.resize(total);
  for (int wi = 0; wi < n_walls; ++wi) whole.wall_force[wi].resize(total);
  // Particles into place; the pairs' records (after each buffer's particles)
  // counted by generator, then placed: the one-process list is by generator,
  // each generator's pairs (all from its owner) in that rank's order, so a
  // stable counting sort by generator gives it.
  std::vector<std::pair<const char*, const char*>> pair_bytes;  // per buffer
  for (const auto& b : all) {
    In in(b);
    const long cnt = in.get<long>();
    for (long k = 0; k < cnt; ++k) {
      const std::size_t i = get_particle_at(in, w, total);
      whole.x_ref[i] = in.get<Vec3>();
      whole.disk_torque[i] = in.get<double>();
      for (int wi = 0; wi < n_walls; ++wi) whole.wall_force[wi][i] = in.get<Vec3>();
    }
    if ((in.e - in.p) % kPairRecordBytes != 0) throw std::logic_error("rank gather: short pair record");
    pair_bytes.emplace_back(in.p, in.e);
  }
  auto load = [](const char* c, auto v) {
    std::memcpy(&v, c, sizeof v);
    return v;
  };
  auto generator = [&](const char* r) {
    const auto pa = load(r, std::int64_t{}), pb = load(r + 8, std::int64_t{});
    const auto g = load(r + 16, std::int8_t{}) != 0 ? pa : std::min(pa, pb);  // PairList::generator_of
    if (g < 0 || static_cast<std::size_t>(g) >= total) throw std::logic_error("rank gather: pair out of range");
    return static_cast<std::size_t>(g);
  };
  std::vector<std::size_t> at(total + 1, 0);
  for (const auto& [p0, p1] : pair_bytes)
    for (const char* r = p0; r < p1; r += kPairRecordBytes) ++at[generator(r) + 1];
  for (std::size_t i = 0; i < total; ++i) at[i + 1] += at[i];
  PairList& wl = whole.pairs;
  const std::size_t np = at[total];
  wl.a.resize(np);
  wl.b.resize(np);
  wl.image.resize(np);
  wl.history.resize(np);
  wl.force.resize(np);
  wl.nxf.resize(np);
  wl.overlap.resize(np);
  for (const auto& [p0, p1] : pair_bytes)
    for (const char* r = p0; r < p1; r += kPairRecordBytes) {
      const std::size_t k = at[generator(r)]++;
      wl.a[k] = static_cast<std::int32_t>(load(r, std::int64_t{}));
      wl.b[k] = static_cast<std::int32_t>(load(r + 8, std::int64_t{}));
      wl.image[k] = load(r + 16, std::int8_t{});
      wl.history[k] = load(r + 17, Vec3{});
      wl.force[k] = load(r + 17 + sizeof(Vec3), Vec3{});
      wl.nxf[k] = load(r + 17 + 2 * sizeof(Vec3), Vec3{});
      wl.overlap[k] = load(r + 17 + 3 * sizeof(Vec3), 0.0);
    }
  copy_scalars(whole, scalars);
  return whole;
}

void SectorDomain::gather(EngineState& s, int n_walls) {
  const std::vector<char> mine = pack_owned(s, n_walls);
  gather_bytes_ += static_cast<long long>(mine.size());
  EngineState whole = assemble(all_gather(mine), s, n_walls);
  gidx_.clear();
  owned_.clear();
  s = std::move(whole);
}

void SectorDomain::gather_to_root(const EngineState& local, int n_walls, EngineState& whole) {
  const std::vector<char> mine = pack_owned(local, n_walls);
  gather_bytes_ += static_cast<long long>(mine.size());
  const auto all = parallel::gather_to_root(mine);
  if (rank_ == 0) whole = assemble(all, local, n_walls);
}

void SectorDomain::rebalance(const Particles& p) {
  // The owned counts under the present regions (a K-long all-gather); past
  // the threshold, the regions are rebalanced on every owned position (an
  // all-gather, 24 B per particle), the same bits on every rank: the
  // positions are concatenated in rank order, and balancing depends only on
  // their values (rank_regions.hpp).
  const int nr = regions_.ranks();
  std::vector<long> mine(static_cast<std::size_t>(nr), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    if (owned_[i]) ++mine[static_cast<std::size_t>(regions_.owner(p.x[i]))];
  std::vector<char> b(mine.size() * sizeof(long));
  std::memcpy(b.data(), mine.data(), b.size());
  rebuild_bytes_ += static_cast<long long>(b.size());
  std::vector<long> total(static_cast<std::size_t>(nr), 0);
  for (const auto& got : all_gather(b)) {
    if (got.size() != b.size()) throw std::logic_error("rank rebalance: counts of the wrong size");
    for (int r = 0; r < nr; ++r) {
      long c = 0;
      std::memcpy(&c, got.data() + static_cast<std::size_t>(r) * sizeof(long), sizeof(long));
      total[static_cast<std::size_t>(r)] += c;
    }
  }
  const double imb = RankRegions::imbalance(total);
  worst_imbalance_ = std::max(worst_imbalance_, imb);
  counts_ = total;
  if (imb <= rebalance_at_) return;
  Out o;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (owned_[i]) o.put(p.x[i]);
  rebuild_bytes_ += static_cast<long long>(o.b.size());
  std::vector<Vec3> all;
  for (const auto& got : all_gather(o.b)) {
    In in(got);
    while (in.more()) all.push_back(in.get<Vec3>());
  }
  regions_ = regions_.rebalanced(all);
  counts_ = regions_.counts(all);
  ++rebalances_;
}

void SectorDomain::redistribute(Particles& p, std::vector<KeptSpring>& springs, bool resort, double cell) {
  const int nr = regions_.ranks();
  const std::size_t n = p.size();
  rebalance(p);
  std::vector<int> owner(n);
  for (std::size_t i = 0; i < n; ++i) owner[i] = regions_.owner(p.x[i]);
  // Migration: owned particles that left the region go to its new owner;
  // the springs go to the new owners of both particles of their pair (the
  // new owner may not have had the pair: it was another rank's then).
  std::vector<Out> mig(static_cast<std::size_t>(nr)), spr(static_cast<std::size_t>(nr));
  Particles mine;
  std::vector<std::int64_t> g;
  for (std::size_t i = 0; i < n; ++i) {
    if (!owned_[i]) continue;
    if (owner[i] == rank_) {
      append(mine, p, i);
      g.push_back(gidx_[i]);
    } else {
      put_particle(mig[static_cast<std::size_t>(owner[i])], p, i, gidx_[i]);
    }
  }
  std::unordered_map<std::int64_t, std::int32_t> by_id;
  by_id.reserve(n);
  for (std::size_t i = 0; i < n; ++i) by_id[p.id[i]] = static_cast<std::int32_t>(i);
  for (const KeptSpring& k : springs) {
    const auto ia = by_id.find(k.id_a), ib = by_id.find(k.id_b);
    if (ia == by_id.end() || ib == by_id.end()) throw std::logic_error("rank redistribute: a spring of a missing particle");
    const int ra = owner[static_cast<std::size_t>(ia->second)], rb = owner[static_cast<std::size_t>(ib->second)];
    if (ra != rank_) {
      Out& o = spr[static_cast<std::size_t>(ra)];
      o.put(k.id_a);
      o.put(k.id_b);
      o.put(k.h);
    }
    if (rb != rank_ && rb != ra) {
      Out& o = spr[static_cast<std::size_t>(rb)];
      o.put(k.id_a);
      o.put(k.id_b);
      o.put(k.h);
    }
  }
  const auto got = all_to_all(bytes_of(mig, rebuild_bytes_));
  const auto got_springs = all_to_all(bytes_of(spr, rebuild_bytes_));
  for (const auto& b : got) {
    In in(b);
    while (in.more()) g.push_back(get_particle(in, mine));
  }
  for (const auto& b : got_springs) {
    In in(b);
    while (in.more()) {
      KeptSpring k;
      k.id_a = in.get<std::int64_t>();
      k.id_b = in.get<std::int64_t>();
      k.h = in.get<Vec3>();
      springs.push_back(k);
    }
  }
  const std::size_t m = mine.size();
  if (resort) {
    // The one-process re-sort (engine/locality_order.hpp) over the whole
    // cell: the same grid from the reduced box, every owned particle's key
    // (cell code, old global index) sorted on rank 0, the new global
    // indices sent back. O(N) keys on rank 0 every sort_every rebuilds.
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (const Vec3& x : mine.x) {
      lo = {std::min(lo.x, x.x), std::min(lo.y, x.y), std::min(lo.z, x.z)};
      hi = {std::max(hi.x, x.x), std::max(hi.y, x.y), std::max(hi.z, x.z)};
    }
    lo = {min_all(lo.x), min_all(lo.y), min_all(lo.z)};
    hi = {parallel::max_all(hi.x), parallel::max_all(hi.y), parallel::max_all(hi.z)};
    const long total = sum_all(static_cast<long>(m));
    if (total == 0) lo = hi = Vec3{};
    const LocalityCode code(static_cast<std::size_t>(total), CellGrid::over(lo, hi, cell));
    Out keys;
    for (std::size_t i = 0; i < m; ++i) {
      keys.put(code(mine.x[i]));
      keys.put(g[i]);
    }
    rebuild_bytes_ += static_cast<long long>(keys.b.size());
    const auto all = parallel::gather_to_root(keys.b);
    std::vector<std::vector<char>> reply;
    if (rank_ == 0) {
      struct Key {
        std::uint64_t code;
        std::int64_t g;
        int rank;
        std::int64_t pos;
      };
      std::vector<Key> ks;
      ks.reserve(static_cast<std::size_t>(total));
      for (int r = 0; r < nr; ++r) {
        In in(all[static_cast<std::size_t>(r)]);
        for (std::int64_t pos = 0; in.more(); ++pos) {
          const auto c = in.get<std::uint64_t>();
          const auto gi = in.get<std::int64_t>();
          ks.push_back({c, gi, r, pos});
        }
      }
      std::sort(ks.begin(), ks.end(), [](const Key& u, const Key& v) { return u.code != v.code ? u.code < v.code : u.g < v.g; });
      std::vector<std::vector<std::int64_t>> ng(static_cast<std::size_t>(nr));
      for (int r = 0; r < nr; ++r) ng[static_cast<std::size_t>(r)].resize(all[static_cast<std::size_t>(r)].size() / 16);
      for (std::size_t k = 0; k < ks.size(); ++k)
        ng[static_cast<std::size_t>(ks[k].rank)][static_cast<std::size_t>(ks[k].pos)] = static_cast<std::int64_t>(k);
      reply.resize(static_cast<std::size_t>(nr));
      for (int r = 0; r < nr; ++r) {
        const auto& v = ng[static_cast<std::size_t>(r)];
        reply[static_cast<std::size_t>(r)].resize(v.size() * sizeof(std::int64_t));
        if (!v.empty()) std::memcpy(reply[static_cast<std::size_t>(r)].data(), v.data(), v.size() * sizeof(std::int64_t));
      }
    }
    const std::vector<char> back = scatter_from_root(reply);
    if (back.size() != m * sizeof(std::int64_t)) throw std::logic_error("rank re-sort: reply of the wrong size");
    std::memcpy(g.data(), back.data(), back.size());
  }
  // Ghosts: every owned particle to the ranks whose region it comes within
  // `cell` of (the pair search's reach), with a margin for rounding.
  const double reach = cell * 1.001 + 1e-12;
  std::vector<Out> gh(static_cast<std::size_t>(nr));
  std::vector<int> near;
  for (std::size_t i = 0; i < m; ++i) {
    regions_.near(mine.x[i], reach, rank_, near);
    for (int r : near) put_particle(gh[static_cast<std::size_t>(r)], mine, i, g[i]);
  }
  const auto got_ghosts = all_to_all(bytes_of(gh, rebuild_bytes_));
  Particles ghosts;
  std::vector<std::int64_t> gg;
  std::vector<int> gowner;
  for (int r = 0; r < nr; ++r) {
    In in(got_ghosts[static_cast<std::size_t>(r)]);
    while (in.more()) {
      gg.push_back(get_particle(in, ghosts));
      gowner.push_back(r);
    }
  }
  // Owned and ghosts merged in the global order.
  struct Entry {
    std::int64_t g;
    std::int32_t k;  // >= 0: mine[k]; < 0: ghosts[-k - 1]
  };
  std::vector<Entry> order;
  order.reserve(m + gg.size());
  for (std::size_t i = 0; i < m; ++i) order.push_back({g[i], static_cast<std::int32_t>(i)});
  for (std::size_t i = 0; i < gg.size(); ++i) order.push_back({gg[i], -static_cast<std::int32_t>(i) - 1});
  std::sort(order.begin(), order.end(), [](const Entry& u, const Entry& v) { return u.g < v.g; });
  Particles out;
  out.reserve(order.size());
  gidx_.clear();
  owned_.clear();
  gidx_.reserve(order.size());
  owned_.reserve(order.size());
  std::vector<std::int32_t> ghost_local;
  std::vector<int> ghost_owner;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k > 0 && order[k].g == order[k - 1].g) throw std::logic_error("rank redistribute: a particle twice");
    const Entry& e = order[k];
    gidx_.push_back(e.g);
    if (e.k >= 0) {
      append(out, mine, static_cast<std::size_t>(e.k));
      owned_.push_back(1);
    } else {
      const auto j = static_cast<std::size_t>(-e.k - 1);
      append(out, ghosts, j);
      owned_.push_back(0);
      ghost_local.push_back(static_cast<std::int32_t>(k));
      ghost_owner.push_back(gowner[j]);
    }
  }
  p = std::move(out);
  halo_.build(gidx_, ghost_local, ghost_owner, nr);
}

CellGrid SectorDomain::search_grid(const std::vector<Vec3>& x, const std::vector<Vec3>& images, double cell) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto* set : {&x, &images})
    for (const Vec3& v : *set) {
      lo = {std::min(lo.x, v.x), std::min(lo.y, v.y), std::min(lo.z, v.z)};
      hi = {std::max(hi.x, v.x), std::max(hi.y, v.y), std::max(hi.z, v.z)};
    }
  lo = {min_all(lo.x), min_all(lo.y), min_all(lo.z)};
  hi = {parallel::max_all(hi.x), parallel::max_all(hi.y), parallel::max_all(hi.z)};
  if (lo.x > hi.x) lo = hi = Vec3{};  // no particle anywhere
  return CellGrid::over(lo, hi, cell);
}

}  // namespace shz::parallel
