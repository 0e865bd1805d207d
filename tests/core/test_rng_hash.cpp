// The deterministic RNG and the FNV-1a hash (core/rng.hpp, core/hash.hpp)
// against their published definitions: the same numbers on every platform
// is what keeps samples and digests comparable across machines.
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <string>

#include "core/data_bundle.hpp"
#include "core/hash.hpp"
#include "core/rng.hpp"

namespace shz {
namespace {

TEST(Rng, IsTheStandardsMersenneTwister) {
  // C++ [rand.predef]: the 10 000th output of a default-seeded mt19937_64.
  Rng r(5489);
  for (int k = 0; k < 9999; ++k) r.next();
  EXPECT_EQ(r.next(), 9981545732273789042ULL);
}

TEST(Rng, UniformTakesTheTop53BitsAndStaysInRange) {
  Rng r(7);
  std::mt19937_64 ref(7);
  for (int k = 0; k < 1000; ++k) {
    const double u = r.uniform();
    EXPECT_EQ(u, static_cast<double>(ref() >> 11) / 9007199254740992.0);  // 2^53
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
  for (int k = 0; k < 1000; ++k) {
    const double v = r.uniform(-2.0, 3.0);
    EXPECT_GE(v, -2.0);
    EXPECT_LT(v, 3.0);
  }
}

TEST(Rng, SavedStateResumesTheStream) {
  Rng a(11);
  for (int k = 0; k < 123; ++k) a.next();
  const std::string s = a.state();
  Rng b(99);
  b.set_state(s);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(a.next(), b.next()) << k;
}

// The FNV-1a 64 test vectors of its authors (Fowler, Noll, Vo).
TEST(Fnv1a, MatchesThePublishedVectors) {
  auto of = [](const std::string& s) {
    Fnv1a h;
    h.add(s.data(), s.size());
    return h.hex();
  };
  EXPECT_EQ(of(""), "cbf29ce484222325");
  EXPECT_EQ(of("a"), "af63dc4c8601ec8c");
  EXPECT_EQ(of("foobar"), "85944171f73967e8");
}

TEST(Fnv1a, ValuesHashTheirBytesAndSeeEveryBit) {
  const double x = 0.1;
  Fnv1a by_value, by_bytes, flipped;
  by_value.add_value(x);
  by_bytes.add(&x, sizeof x);
  EXPECT_EQ(by_value.value(), by_bytes.value());
  std::uint64_t bits;
  std::memcpy(&bits, &x, 8);
  bits ^= 1ULL << 40;
  flipped.add_value(bits);
  EXPECT_NE(flipped.value(), by_value.value());
  EXPECT_EQ(by_value.hex().size(), 16u);
}

TEST(DataBundle, PrefixedEntriesRoundTripAndMissingOnesAreNamed) {
  DataBundle inner;
  inner.f64["x"] = {1.5, -2};
  inner.i64["n"] = {3};
  inner.u8["m"] = {1, 0};
  inner.attrs["who"] = "engine";
  DataBundle outer;
  outer.f64["other"] = {9};
  outer.insert_prefixed("state", inner);
  EXPECT_EQ(outer.doubles("state/x"), inner.f64["x"]);
  const DataBundle back = outer.extract_prefixed("state");
  EXPECT_EQ(back.f64, inner.f64);
  EXPECT_EQ(back.i64, inner.i64);
  EXPECT_EQ(back.u8, inner.u8);
  EXPECT_EQ(back.attrs, inner.attrs);
  try {
    (void)outer.ints("state/x");
    FAIL() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "data bundle: missing entry 'state/x'");
  }
}

}  // namespace
}  // namespace shz
