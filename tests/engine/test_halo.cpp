// The halo (engine/halo.hpp) on its own, with an ownership that is not a set
// of contiguous ranges (as MPI ranks' would not be): every member's imports
// arrive in its tail entries with their owners' x, v, w, radius and species,
// through either export buffer, and the tail's static fields are copied only
// when they may be stale.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "engine/halo.hpp"

namespace shz {
namespace {

constexpr int kMembers = 3;
int owner_of(std::int32_t i) { return i % kMembers; }  // particles dealt out like cards

// n particles whose every field says which particle it is.
Particles numbered(int n) {
  Particles p;
  for (int i = 0; i < n; ++i) {
    p.add(i, i % 4, 1.0 + i, 1000, {1.0 * i, 2.0 * i, 3.0 * i});
    p.v.back() = {-1.0 * i, 0.5 * i, 7.0};
    p.w.back() = {0.0, 0.25 * i, -1.0 * i};
  }
  return p;
}

// Member m reads the particles m + 1, m + 4, ... below 30 (owned by the next
// member), listed twice and out of order, and particle 0 (member 0's) unless
// it is member 0.
Halo wanting(int n) {
  Halo h;
  h.clear(kMembers);
  for (int m = 0; m < kMembers; ++m) {
    for (int i = 29; i >= 0; --i)
      if (owner_of(i) == (m + 1) % kMembers) {
        h.want(m, i);
        h.want(m, i);
      }
    if (m != 0) h.want(m, 0);
  }
  h.build(n, owner_of);
  return h;
}

TEST(Halo, BuildListsImportsOnceAndExportsWhatOthersImport) {
  const int n = 40;
  const Halo h = wanting(n);
  ASSERT_EQ(h.members(), kMembers);
  long total = 0;
  for (int m = 0; m < kMembers; ++m) {
    const Halo::Member& f = h.member(m);
    EXPECT_TRUE(std::is_sorted(f.imported.begin(), f.imported.end()));
    EXPECT_EQ(std::adjacent_find(f.imported.begin(), f.imported.end()), f.imported.end()) << "an import twice";
    // 10 of the next member's particles below 30, and particle 0 for member
    // 1 (member 2's next member owns particle 0: it is among its 10).
    EXPECT_EQ(f.imported.size(), m == 1 ? 11u : 10u) << m;
    EXPECT_EQ(f.base, total);
    total += static_cast<long>(f.imported.size());
    for (std::size_t e = 0; e < f.imported.size(); ++e) {
      const std::int32_t i = f.imported[e];
      EXPECT_EQ(f.import_from[e], owner_of(i));
      EXPECT_EQ(h.member(owner_of(i)).exported[f.import_slot[e]], i);
      EXPECT_EQ(h.tail_index(m, i), n + f.base + static_cast<long>(e));
      EXPECT_EQ(h.particle_at(m, h.tail_index(m, i)), i);
    }
    EXPECT_EQ(h.particle_at(m, 7), 7);  // below the tail: the particle itself
  }
  EXPECT_EQ(h.size(), total);
  // Exports: exactly what the others import of the member's particles.
  for (int o = 0; o < kMembers; ++o) {
    std::set<std::int32_t> wanted;
    for (int m = 0; m < kMembers; ++m)
      for (std::int32_t i : h.member(m).imported)
        if (owner_of(i) == o) wanted.insert(i);
    const auto& ex = h.member(o).exported;
    EXPECT_EQ(std::vector<std::int32_t>(wanted.begin(), wanted.end()), ex) << o;
    for (int b = 0; b < 2; ++b) EXPECT_EQ(h.member(o).ex[b].size(), ex.size());
  }
}

// Every member's tail entries against the particle they stand for.
void expect_tail_matches(const Halo& h, const Particles& p, const Particles& truth) {
  for (int m = 0; m < h.members(); ++m)
    for (std::int32_t i : h.member(m).imported) {
      const std::int32_t j = h.tail_index(m, i);
      EXPECT_EQ(p.x[j], truth.x[i]) << m << " " << i;
      EXPECT_EQ(p.v[j], truth.v[i]);
      EXPECT_EQ(p.w[j], truth.w[i]);
      EXPECT_EQ(p.radius[j], truth.radius[i]);
      EXPECT_EQ(p.species[j], truth.species[i]);
    }
}

TEST(Halo, ExchangeCopiesTheOwnersValuesIntoTheTail) {
  const int n = 40;
  Halo h = wanting(n);
  Particles p = numbered(n);
  h.grow_tail(p);
  ASSERT_EQ(p.x.size(), static_cast<std::size_t>(n + h.size()));
  ASSERT_EQ(p.species.size(), p.x.size());
  ASSERT_EQ(p.size(), static_cast<std::size_t>(n));  // ids: still the n particles
  EXPECT_FALSE(h.exports_ready());
  for (int m = 0; m < kMembers; ++m) h.export_from(m, p);
  for (int m = 0; m < kMembers; ++m) h.import_into(m, p);
  expect_tail_matches(h, p, p);
  h.exchanged(false);

  // The next exchange, through the other buffer: the particle loop offers
  // every particle as it moves it (here: x shifted, the radius changed,
  // which a halo marked static does not copy again).
  Particles moved = p;
  for (int i = 0; i < n; ++i) {
    moved.x[i].z += 0.5;
    moved.radius[i] = 9.0;
  }
  for (int m = 0; m < kMembers; ++m) {
    Halo::ExportCursor c = h.next_exports(m);
    for (int i = 0; i < n; ++i)
      if (owner_of(i) == m) c.offer(i, moved.x[i], moved.v[i], moved.w[i]);
  }
  h.exchanged(true);
  EXPECT_TRUE(h.exports_ready());
  for (int m = 0; m < kMembers; ++m) h.import_into(m, moved);
  for (int m = 0; m < kMembers; ++m)
    for (std::int32_t i : h.member(m).imported) {
      const std::int32_t j = h.tail_index(m, i);
      EXPECT_EQ(moved.x[j], moved.x[i]);
      EXPECT_EQ(moved.radius[j], p.radius[i]) << "the static tail was copied again";
    }
  // Forgotten (the particles were changed): the radius is copied again.
  h.forget();
  EXPECT_FALSE(h.exports_ready());
  for (int m = 0; m < kMembers; ++m) h.export_from(m, moved);
  for (int m = 0; m < kMembers; ++m) h.import_into(m, moved);
  expect_tail_matches(h, moved, moved);

  h.trim_tail(moved);
  for (std::size_t s : {moved.x.size(), moved.v.size(), moved.w.size(), moved.radius.size(), moved.species.size()})
    EXPECT_EQ(s, static_cast<std::size_t>(n));
}

TEST(Halo, ClearedHaloHasNoTail) {
  Halo h;
  h.clear(2);
  h.build(10, [](std::int32_t) { return 0; });
  EXPECT_EQ(h.size(), 0);
  Particles p = numbered(10);
  h.grow_tail(p);
  EXPECT_EQ(p.x.size(), 10u);
  Halo::ExportCursor c = h.next_exports(1);
  c.offer(0, {}, {}, {});  // nothing to export: no write
  EXPECT_EQ(h.member(1).ex[0].size() + h.member(1).ex[1].size(), 0u);
}

}  // namespace
}  // namespace shz
