// HDF5 bundles (checkpoints, cached beds): bit-exact round trips, checksums,
// and damage detected.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "io/bundle_h5.hpp"
#include "io_fixtures.hpp"

using namespace shz;
using namespace shz::io;
using namespace shz::iotest;

namespace {

DataBundle test_bundle() {
  DataBundle b;
  std::mt19937_64 rng(42);
  std::vector<double> big(4096);
  for (auto& x : big) {
    std::uint64_t bits = rng();
    std::memcpy(&x, &bits, 8);
    if (std::isnan(x)) x = 1.5;  // NaN payloads are fine too, but keep == meaningful
  }
  big[10] = -0.0;
  big[11] = std::numeric_limits<double>::denorm_min();
  big[12] = std::numeric_limits<double>::infinity();
  b.f64["state/x"] = big;
  b.f64["state/empty"] = {};
  b.f64["top"] = {0.1, 1.0 / 3.0};
  b.i64["state/ids"] = {0, -1, std::numeric_limits<std::int64_t>::max(),
                        std::numeric_limits<std::int64_t>::min()};
  b.i64["deep/a/b/c"] = {};
  b.u8["flags"] = {0, 1, 255};
  b.u8["empty_bytes"] = {};
  b.attrs["config"] = "[cell]\nR_s = 0.085\n";
  b.attrs["version"] = "shearzone 0.1.0";
  b.attrs["empty"] = "";
  return b;
}

void expect_bit_equal(const DataBundle& a, const DataBundle& b) {
  ASSERT_EQ(a.f64.size(), b.f64.size());
  for (const auto& [k, v] : a.f64) {
    ASSERT_TRUE(b.f64.count(k)) << k;
    ASSERT_EQ(v.size(), b.f64.at(k).size()) << k;
    if (!v.empty()) {  // memcmp(nullptr) is UB
      EXPECT_EQ(std::memcmp(v.data(), b.f64.at(k).data(), v.size() * 8), 0) << k;
    }
  }
  EXPECT_EQ(a.i64, b.i64);
  EXPECT_EQ(a.u8, b.u8);
  EXPECT_EQ(a.attrs, b.attrs);
}

}  // namespace

TEST(BundleH5, RoundTripIsBitExactIncludingEmptyAndNested) {
  TempDir d;
  const auto p = d / "b.h5";
  const auto b = test_bundle();
  write_bundle_h5(p, b);
  EXPECT_FALSE(has_temp_files(d.path()));
  const auto r = read_bundle_h5(p);
  expect_bit_equal(b, r);
  EXPECT_TRUE(std::signbit(r.doubles("state/x")[10]));
  EXPECT_EQ(bundle_checksum(r), bundle_checksum(b));
  // Overwriting replaces the whole file.
  DataBundle small;
  small.f64["only"] = {1.0};
  write_bundle_h5(p, small);
  expect_bit_equal(small, read_bundle_h5(p));
}

TEST(BundleH5, EmptyBundleRoundTrips) {
  TempDir d;
  write_bundle_h5(d / "e.h5", DataBundle{});
  const auto r = read_bundle_h5(d / "e.h5");
  EXPECT_TRUE(r.f64.empty() && r.i64.empty() && r.u8.empty() && r.attrs.empty());
}

TEST(BundleH5, ChecksumCoversNamesDataAndAttrs) {
  const auto b = test_bundle();
  const auto h = bundle_checksum(b);
  EXPECT_EQ(h.size(), 16u);
  auto c = b;
  c.f64["state/x"][100] = std::nextafter(c.f64["state/x"][100], 0.0);
  EXPECT_NE(bundle_checksum(c), h);
  c = b;
  c.attrs["version"] = "shearzone 0.1.1";
  EXPECT_NE(bundle_checksum(c), h);
  c = b;
  c.u8["flagz"] = c.u8["flags"];
  c.u8.erase("flags");
  EXPECT_NE(bundle_checksum(c), h);
}

TEST(BundleH5, FlippedDataByteIsBundleCorrupt) {
  TempDir d;
  const auto p = d / "b.h5";
  const auto b = test_bundle();
  write_bundle_h5(p, b);
  std::string bytes = slurp(p);
  // Find element 2000 of "state/x" in the file and flip one of its bits.
  const auto& x = b.doubles("state/x");
  const std::string needle(reinterpret_cast<const char*>(&x[2000]), 8);
  const auto at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos);
  bytes[at + 3] ^= 0x10;
  spit(p, bytes);
  try {
    read_bundle_h5(p);
    FAIL() << "no exception";
  } catch (const BundleCorrupt& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("b.h5"), std::string::npos) << e.what();
  }
  // Without verification the (damaged) data is returned as stored.
  const auto r = read_bundle_h5(p, false);
  EXPECT_NE(r.doubles("state/x")[2000], x[2000]);
}

TEST(BundleH5, TruncatedGarbageAndMissingFilesThrow) {
  TempDir d;
  const auto p = d / "b.h5";
  write_bundle_h5(p, test_bundle());
  const std::string bytes = slurp(p);
  for (std::size_t keep : {bytes.size() / 2, bytes.size() - 1, std::size_t(100), std::size_t(0)}) {
    spit(p, bytes.substr(0, keep));
    EXPECT_THROW(read_bundle_h5(p), BundleCorrupt) << "kept " << keep;
  }
  std::mt19937 rng(1);
  std::string junk(10000, '\0');
  for (auto& c : junk) c = static_cast<char>(rng());
  spit(p, junk);
  EXPECT_THROW(read_bundle_h5(p), BundleCorrupt);
  // An HDF5 signature followed by junk.
  spit(p, std::string("\x89HDF\r\n\x1a\n", 8) + junk);
  EXPECT_THROW(read_bundle_h5(p), BundleCorrupt);
  EXPECT_THROW(read_bundle_h5(d / "missing.h5"), std::runtime_error);
}

TEST(BundleH5, InvalidInputIsRejectedBeforeWriting) {
  TempDir d;
  auto bad = [&](auto mutate) {
    DataBundle b;
    mutate(b);
    EXPECT_THROW(write_bundle_h5(d / "x.h5", b), std::runtime_error);
    EXPECT_FALSE(fs::exists(d / "x.h5"));
    EXPECT_FALSE(has_temp_files(d.path()));
  };
  bad([](DataBundle& b) { b.f64["a"] = {1}; b.i64["a"] = {1}; });
  bad([](DataBundle& b) { b.f64["a"] = {1}; b.f64["a/b"] = {1}; });
  bad([](DataBundle& b) { b.f64["/a"] = {1}; });
  bad([](DataBundle& b) { b.f64["a//b"] = {1}; });
  bad([](DataBundle& b) { b.f64["a/"] = {1}; });
  bad([](DataBundle& b) { b.f64[""] = {1}; });
  bad([](DataBundle& b) { b.attrs["checksum"] = "x"; });
  EXPECT_THROW(write_bundle_h5(d / "no/dir/x.h5", test_bundle()), std::runtime_error);
}
