// SIMD packs (core/simd_pack.hpp) lane by lane against plain doubles: every
// operation of a pack is the scalar operation on each lane, bit for bit. This
// translation unit is compiled for the baseline instruction set: W = 2 runs
// on SSE2 and W = 4, 8 on the generic vector-extension paths (their AVX2 and
// AVX-512 paths run in the pair and wall kernels, whose widths
// tests/engine/test_pair_kernel.cpp and test_wall_kernel.cpp check against
// the scalar kernel).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "core/simd_pack.hpp"

namespace shz {
namespace {

template <class P>
class PackLanes : public ::testing::Test {};
using Widths = ::testing::Types<Pack<2>, Pack<4>, Pack<8>>;
TYPED_TEST_SUITE(PackLanes, Widths);

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Values with every rounding case the lanes could get wrong (thirds,
// negative zero, huge and tiny magnitudes).
std::vector<double> values(int n, int salt) {
  std::vector<double> v;
  for (int l = 0; l < n; ++l) v.push_back((l % 2 ? -1.0 : 1.0) * (1.0 + l + salt) / 3.0 * std::pow(10.0, (l * 37 + salt) % 13 - 6));
  v[0] = salt % 2 ? -0.0 : 0.1;
  return v;
}

TYPED_TEST(PackLanes, ArithmeticIsTheScalarArithmeticPerLane) {
  using P = TypeParam;
  constexpr int W = sizeof(typename P::V) / sizeof(double);
  const std::vector<double> a = values(W, 1), b = values(W, 4);
  const P pa = P::load(a.data()), pb = P::load(b.data());
  double sum[W], dif[W], pro[W], quo[W], neg[W], sel[W];
  (pa + pb).store(sum);
  (pa - pb).store(dif);
  (pa * pb).store(pro);
  (pa / pb).store(quo);
  (-pa).store(neg);
  select(pa > pb, pa, pb).store(sel);
  for (int l = 0; l < W; ++l) {
    EXPECT_EQ(sum[l], a[l] + b[l]) << l;
    EXPECT_EQ(dif[l], a[l] - b[l]) << l;
    EXPECT_EQ(pro[l], a[l] * b[l]) << l;
    EXPECT_EQ(quo[l], a[l] / b[l]) << l;
    EXPECT_EQ(std::signbit(neg[l]), !std::signbit(a[l])) << l;
    EXPECT_EQ(sel[l], a[l] > b[l] ? a[l] : b[l]) << l;
  }
  P acc = pa;
  acc += pb;
  acc *= pb;
  acc -= pa;
  double got[W];
  acc.store(got);
  for (int l = 0; l < W; ++l) EXPECT_EQ(got[l], (a[l] + b[l]) * b[l] - a[l]) << l;
  const P bc(2.5);  // broadcast
  bc.store(got);
  for (int l = 0; l < W; ++l) EXPECT_EQ(got[l], 2.5);
}

TYPED_TEST(PackLanes, ComparisonBitsAreOrderedAndFalseForNaN) {
  using P = TypeParam;
  constexpr int W = sizeof(typename P::V) / sizeof(double);
  std::vector<double> a(W), b(W);
  unsigned gt = 0, ge = 0;
  for (int l = 0; l < W; ++l) {
    a[l] = l % 3 == 0 ? 1.0 : (l % 3 == 1 ? 2.0 : kNaN);
    b[l] = 1.0 + ((l + 1) % 2);  // lane 0: 1 < 2, lane 1: 2 > 1, lane 2: NaN
    gt |= static_cast<unsigned>(a[l] > b[l]) << l;
    ge |= static_cast<unsigned>(a[l] >= b[l]) << l;
  }
  const P pa = P::load(a.data()), pb = P::load(b.data());
  EXPECT_EQ(P::greater_bits(pa, pb), gt);
  EXPECT_EQ(P::greater_equal_bits(pa, pb), ge);
  EXPECT_NE(ge, 0u);  // some lanes of each kind
  EXPECT_NE(ge, (1u << W) - 1);
}

TYPED_TEST(PackLanes, GathersAndRecordLoadsReadTheNamedElements) {
  using P = TypeParam;
  constexpr int W = sizeof(typename P::V) / sizeof(double);
  std::vector<double> xyz(3 * 40);
  for (std::size_t k = 0; k < xyz.size(); ++k) xyz[k] = 0.5 * static_cast<double>(k) - 7;
  std::int32_t idx[W];
  for (int l = 0; l < W; ++l) idx[l] = (l * 13 + 5) % 40;
  const typename P::Index iv = P::load_index(idx);
  P x, y, z;
  P::gather_xyz(xyz.data(), idx, x, y, z);
  double gx[W], gy[W], gz[W], g1[W];
  x.store(gx);
  y.store(gy);
  z.store(gz);
  P::gather(xyz.data(), iv).store(g1);
  for (int l = 0; l < W; ++l) {
    EXPECT_EQ(gx[l], xyz[3 * idx[l]]) << l;
    EXPECT_EQ(gy[l], xyz[3 * idx[l] + 1]) << l;
    EXPECT_EQ(gz[l], xyz[3 * idx[l] + 2]) << l;
    EXPECT_EQ(g1[l], xyz[idx[l]]) << l;
  }
  P::load_xyz(xyz.data() + 6, x, y, z);  // W consecutive records from record 2
  x.store(gx);
  z.store(gz);
  for (int l = 0; l < W; ++l) {
    EXPECT_EQ(gx[l], xyz[6 + 3 * l]) << l;
    EXPECT_EQ(gz[l], xyz[6 + 3 * l + 2]) << l;
  }
  std::int32_t table[40];
  for (int k = 0; k < 40; ++k) table[k] = 1000 + k;
  const typename P::Index ti = P::gather(table, iv);
  for (int l = 0; l < W; ++l) EXPECT_EQ(ti[l], 1000 + idx[l]) << l;
  std::int8_t bytes[W];
  for (int l = 0; l < W; ++l) bytes[l] = static_cast<std::int8_t>(l % 3 - 1);
  P::from_bytes(bytes).store(g1);
  for (int l = 0; l < W; ++l) EXPECT_EQ(g1[l], static_cast<double>(l % 3 - 1)) << l;
}

TYPED_TEST(PackLanes, CompressKeepsTheSetLanesInOrder) {
  using P = TypeParam;
  constexpr int W = sizeof(typename P::V) / sizeof(double);
  double in[W];
  std::int32_t ids[W];
  for (int l = 0; l < W; ++l) {
    in[l] = 10.0 + l;
    ids[l] = 100 + l;
  }
  const P p = P::load(in);
  const typename P::Index iv = P::load_index(ids);
  for (unsigned bits = 0; bits < (1u << W); bits += (W == 8 ? 7 : 1)) {
    double out[W];
    std::int32_t out_i[W];
    p.compress_store(out, bits);
    P::compress_store(out_i, bits, iv);
    int k = 0;
    for (int l = 0; l < W; ++l)
      if ((bits >> l) & 1u) {
        EXPECT_EQ(out[k], in[l]) << bits;
        EXPECT_EQ(out_i[k], ids[l]) << bits;
        ++k;
      }
  }
}

// The one operation that needs an intrinsic per width; only W = 2 compiles
// in this translation unit.
TEST(PackLanes2, SquareRootIsCorrectlyRounded) {
  const double a[2] = {2.0, 1e-300};
  double r[2];
  sqrt_of(Pack<2>::load(a)).store(r);
  EXPECT_EQ(r[0], std::sqrt(2.0));
  EXPECT_EQ(r[1], std::sqrt(1e-300));
}

}  // namespace
}  // namespace shz
