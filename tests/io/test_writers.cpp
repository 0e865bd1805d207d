// Run-directory writers: atomic files, the run directory guard, VTU/PVD,
// CSV, JSON, HDF5 bundles and progress reporting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/bundle_h5.hpp"
#include "io/csv_writer.hpp"
#include "io/json_io.hpp"
#include "io/progress.hpp"
#include "io/run_directory.hpp"
#include "io/vtu_writer.hpp"

namespace fs = std::filesystem;
using namespace shz;
using namespace shz::io;

namespace {

// A fresh directory under /tmp, removed with everything in it at the end.
class TempDir {
 public:
  TempDir() {
    static int counter = 0;
    std::random_device rd;
    p_ = fs::temp_directory_path() /
         ("shz_writers_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + "_" +
          std::to_string(rd()));
    fs::create_directories(p_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(p_, ec);
  }
  std::string operator/(const std::string& n) const { return (p_ / n).string(); }
  const fs::path& path() const { return p_; }

 private:
  fs::path p_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& s) {
  std::ofstream(path, std::ios::binary) << s;
}

bool has_temp_files(const fs::path& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) return true;
  return false;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

// ------------------------------------------------------------ atomic files

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTempFile) {
  TempDir d;
  const auto p = d / "a.txt";
  write_file_atomic(p, "first");
  EXPECT_EQ(slurp(p), "first");
  write_file_atomic(p, std::string("sec\0ond", 7));
  EXPECT_EQ(slurp(p), std::string("sec\0ond", 7));
  write_file_atomic(p, "");
  EXPECT_EQ(slurp(p), "");
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(AtomicFile, FailureNamesPathAndReason) {
  TempDir d;
  const auto p = d / "missing_dir/a.txt";
  const std::string msg = error_of([&] { write_file_atomic(p, "x"); });
  EXPECT_NE(msg.find("missing_dir"), std::string::npos) << msg;
  EXPECT_NE(msg.find("No such file"), std::string::npos) << msg;
  EXPECT_FALSE(has_temp_files(d.path()));
}

// ----------------------------------------------------------- run directory

TEST(RunDirectory, CreatesFreshDirectoryAndResolvesPaths) {
  TempDir d;
  const auto dir = d / "runs/one";
  auto rd = RunDirectory::create(dir, false);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_EQ(rd.path("results.json"), dir + "/results.json");
  rd.ensure_subdir("snapshots");
  EXPECT_TRUE(fs::is_directory(dir + "/snapshots"));
  // An empty directory, or one without a run's markers, is fine to reuse.
  EXPECT_NO_THROW(RunDirectory::create(dir, false));
}

TEST(RunDirectory, RefusesExistingRunWithoutForce) {
  for (const char* marker : {"results.json", "config.toml", "checkpoints"}) {
    TempDir d;
    const auto dir = d / "run";
    fs::create_directories(dir);
    if (std::string(marker) == "checkpoints") fs::create_directories(dir + "/checkpoints");
    else spit(dir + "/" + marker, "x");
    const std::string msg = error_of([&] { RunDirectory::create(dir, false); });
    EXPECT_EQ(msg, "run directory '" + dir + "' already exists (use --force to overwrite)")
        << marker;
    EXPECT_TRUE(fs::exists(dir + "/" + marker));
  }
}

TEST(RunDirectory, ForceRemovesOnlyOwnOutputs) {
  TempDir d;
  const auto dir = d / "run";
  const auto outside = d / "user_data";
  fs::create_directories(dir + "/snapshots");
  fs::create_directories(dir + "/checkpoints");
  fs::create_directories(dir + "/figures");
  fs::create_directories(dir + "/my_scripts");
  fs::create_directories(outside);
  for (const char* f : {"config.toml", "log.txt", "timeseries.csv", "results.json",
                        "snapshots.pvd", "fields.h5", "fields.json", "profile.csv",
                        "snapshots/snap_000000.vtu", "checkpoints/ckpt_1.h5", "figures/w.png",
                        "notes.txt", "my_scripts/plot.py", "results.json.bak", "myfields.h5"})
    spit(dir + "/" + f, "x");
  spit(outside + "/precious.dat", "keep me");
  // A user's symlink named like an output is removed as a link, never followed.
  fs::remove_all(dir + "/figures");
  fs::create_directory_symlink(outside, dir + "/figures");

  RunDirectory::create(dir, true);
  for (const char* gone : {"config.toml", "log.txt", "timeseries.csv", "results.json",
                           "snapshots.pvd", "fields.h5", "fields.json", "profile.csv",
                           "snapshots", "checkpoints", "figures"})
    EXPECT_FALSE(fs::exists(fs::symlink_status(dir + "/" + gone))) << gone;
  for (const char* kept : {"notes.txt", "my_scripts/plot.py", "results.json.bak", "myfields.h5"})
    EXPECT_TRUE(fs::exists(dir + "/" + kept)) << kept;
  EXPECT_EQ(slurp(outside + "/precious.dat"), "keep me");
}

TEST(RunDirectory, RefusesFileInPlaceOfDirectory) {
  TempDir d;
  spit(d / "file", "x");
  EXPECT_THROW(RunDirectory::create(d / "file", true), std::runtime_error);
  EXPECT_THROW(RunDirectory::open(d / "file"), std::runtime_error);
}

TEST(RunDirectory, OpenRequiresExistingDirectory) {
  TempDir d;
  const std::string msg = error_of([&] { RunDirectory::open(d / "nope"); });
  EXPECT_NE(msg.find("nope"), std::string::npos);
  EXPECT_NO_THROW(RunDirectory::open(d / ""));
}

TEST(RunDirectory, LogAppendsTimestampedLines) {
  TempDir d;
  auto rd = RunDirectory::create(d / "run", false);
  rd.log("hello");
  RunDirectory::open(d / "run").log("world");
  const std::string s = slurp(d / "run/log.txt");
  std::istringstream in(s);
  std::string l1, l2, l3;
  ASSERT_TRUE(std::getline(in, l1));
  ASSERT_TRUE(std::getline(in, l2));
  EXPECT_FALSE(std::getline(in, l3));
  // "YYYY-MM-DDTHH:MM:SS.mmm hello"
  ASSERT_EQ(l1.size(), 23u + 1 + 5);
  EXPECT_EQ(l1[4], '-');
  EXPECT_EQ(l1[10], 'T');
  EXPECT_EQ(l1[19], '.');
  EXPECT_EQ(l1.substr(24), "hello");
  EXPECT_EQ(l2.substr(24), "world");
}

// ---------------------------------------------------------------------- VTU

namespace {

ParticleSample sample(std::size_t n) {
  ParticleSample p;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = static_cast<double>(i);
    p.x.push_back({s, 2 * s, 0.1 * s});
    p.v.push_back({-s, 1.0 / 3.0, s * s});
    p.w.push_back({0.5, -0.25 * s, 1e-300});
    p.radius.push_back(1e-3 * (1 + 0.1 * s));
    p.mass.push_back(1.0);
    p.species.push_back(static_cast<std::int32_t>(i % 2));
    p.fixed.push_back(static_cast<std::uint8_t>(i % 3));
  }
  return p;
}

struct VtuArray {
  std::string name, type;
  int components = 1;
  std::uint64_t offset = 0;
};

std::string attr_of(const std::string& tag, const std::string& key) {
  const auto a = tag.find(" " + key + "=\"");
  if (a == std::string::npos) return "";
  const auto b = a + key.size() + 3;
  return tag.substr(b, tag.find('"', b) - b);
}

std::size_t type_size(const std::string& t) {
  static const std::map<std::string, std::size_t> m = {
      {"Float64", 8}, {"Int64", 8}, {"Int32", 4}, {"UInt8", 1}};
  return m.at(t);
}

// Parses what a VTK reader relies on and returns the arrays; checks the
// appended block's byte counts and layout on the way.
std::vector<VtuArray> check_vtu(const std::string& s, std::size_t n,
                                std::map<std::string, std::string>* payloads = nullptr) {
  EXPECT_EQ(s.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"", 0), 0u);
  EXPECT_NE(s.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_NE(s.find("byte_order=\"LittleEndian\""), std::string::npos);
  EXPECT_NE(s.find("<Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" +
                   std::to_string(n) + "\">"),
            std::string::npos);
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const auto app = s.find(marker);
  EXPECT_NE(app, std::string::npos);
  const auto base = s.find('_', app + marker.size()) + 1;

  std::vector<VtuArray> arrays;
  for (auto pos = s.find("<DataArray"); pos < app; pos = s.find("<DataArray", pos + 1)) {
    const std::string tag = s.substr(pos, s.find('>', pos) - pos);
    if (attr_of(tag, "format") != "appended") continue;
    VtuArray a;
    a.name = attr_of(tag, "Name");
    a.type = attr_of(tag, "type");
    const std::string nc = attr_of(tag, "NumberOfComponents");
    a.components = nc.empty() ? 1 : std::stoi(nc);
    a.offset = std::stoull(attr_of(tag, "offset"));
    arrays.push_back(a);
  }
  std::uint64_t expect_offset = 0;
  for (const auto& a : arrays) {
    EXPECT_EQ(a.offset, expect_offset) << a.name;
    std::uint64_t nbytes = 0;
    std::memcpy(&nbytes, s.data() + base + a.offset, 8);
    EXPECT_EQ(nbytes, n * a.components * type_size(a.type)) << a.name;
    if (payloads) (*payloads)[a.name] = s.substr(base + a.offset + 8, nbytes);
    expect_offset = a.offset + 8 + nbytes;
  }
  EXPECT_EQ(s.substr(base + expect_offset), "\n  </AppendedData>\n</VTKFile>\n");
  return arrays;
}

}  // namespace

TEST(VtuWriter, WellFormedWithExactPayloads) {
  TempDir d;
  const std::size_t n = 7;
  const auto p = sample(n);
  const std::vector<std::int64_t> ids = {10, 11, 12, 13, 14, 15, 1LL << 40};
  write_particles_vtu(d / "s.vtu", p, ids, 0.125, 2.5);
  const std::string s = slurp(d / "s.vtu");
  std::map<std::string, std::string> pay;
  const auto arrays = check_vtu(s, n, &pay);

  std::map<std::string, std::pair<std::string, int>> want = {
      {"radius", {"Float64", 1}},   {"species", {"Int32", 1}},
      {"velocity", {"Float64", 3}}, {"angular_velocity", {"Float64", 3}},
      {"fixed", {"UInt8", 1}},      {"id", {"Int64", 1}},
      {"Points", {"Float64", 3}},   {"connectivity", {"Int64", 1}},
      {"offsets", {"Int64", 1}},    {"types", {"UInt8", 1}}};
  ASSERT_EQ(arrays.size(), want.size());
  for (const auto& a : arrays) {
    ASSERT_TRUE(want.count(a.name)) << a.name;
    EXPECT_EQ(a.type, want[a.name].first) << a.name;
    EXPECT_EQ(a.components, want[a.name].second) << a.name;
  }
  EXPECT_EQ(std::memcmp(pay["radius"].data(), p.radius.data(), n * 8), 0);
  EXPECT_EQ(std::memcmp(pay["id"].data(), ids.data(), n * 8), 0);
  EXPECT_EQ(std::memcmp(pay["fixed"].data(), p.fixed.data(), n), 0);
  double v[3];
  std::memcpy(v, pay["velocity"].data() + 3 * 8 * 4, sizeof v);
  EXPECT_EQ(v[0], p.v[4].x);
  EXPECT_EQ(v[1], p.v[4].y);
  EXPECT_EQ(v[2], p.v[4].z);
  std::int64_t off[2];
  std::memcpy(off, pay["offsets"].data(), sizeof off);
  EXPECT_EQ(off[0], 1);
  EXPECT_EQ(off[1], 2);
  EXPECT_EQ(pay["types"], std::string(n, '\1'));
  EXPECT_NE(s.find("Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">0.125<"),
            std::string::npos);
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(VtuWriter, DefaultIdsAndEmptySample) {
  std::map<std::string, std::string> pay;
  check_vtu(particles_vtu_bytes(sample(3)), 3, &pay);
  const std::int64_t want[3] = {0, 1, 2};
  EXPECT_EQ(std::memcmp(pay["id"].data(), want, sizeof want), 0);
  const std::string empty = particles_vtu_bytes(ParticleSample{});
  check_vtu(empty, 0);
  EXPECT_EQ(empty.find("<FieldData>"), std::string::npos);
}

TEST(VtuWriter, MismatchedArraysThrowWithPath) {
  TempDir d;
  auto p = sample(4);
  p.species.pop_back();
  const std::string msg = error_of([&] { write_particles_vtu(d / "bad.vtu", p); });
  EXPECT_NE(msg.find("bad.vtu"), std::string::npos) << msg;
  EXPECT_NE(msg.find("species"), std::string::npos) << msg;
  EXPECT_THROW(particles_vtu_bytes(sample(4), {1, 2}), std::runtime_error);
  EXPECT_FALSE(fs::exists(d / "bad.vtu"));
}

// ---------------------------------------------------------------------- PVD

TEST(PvdCollection, AppendsAfterReopenAndTruncates) {
  TempDir d;
  const auto pvd = d / "snapshots.pvd";
  {
    PvdCollection c(pvd);
    EXPECT_TRUE(c.entries().empty());
    EXPECT_EQ(c.next_index(), 0u);
    for (std::size_t i = 0; i < 4; ++i) c.add(0.1 * static_cast<double>(i), PvdCollection::snapshot_name(i));
  }
  EXPECT_EQ(PvdCollection::snapshot_name(12), "snapshots/snap_000012.vtu");
  const std::string text = slurp(pvd);
  EXPECT_NE(text.find("<VTKFile type=\"Collection\""), std::string::npos);
  EXPECT_NE(text.find("file=\"snapshots/snap_000003.vtu\""), std::string::npos);

  PvdCollection c(pvd);
  ASSERT_EQ(c.entries().size(), 4u);
  EXPECT_EQ(c.entries()[3].timestep, 0.1 * 3.0);  // bit-exact through the text
  EXPECT_EQ(c.next_index(), 4u);
  c.add(0.4, PvdCollection::snapshot_name(c.next_index()));
  EXPECT_EQ(PvdCollection(pvd).entries().size(), 5u);

  const auto dropped = c.truncate_after(0.15);
  ASSERT_EQ(dropped.size(), 3u);
  EXPECT_EQ(dropped[0].file, "snapshots/snap_000002.vtu");
  PvdCollection again(pvd);
  ASSERT_EQ(again.entries().size(), 2u);
  EXPECT_EQ(again.next_index(), 2u);
  // A resumed run re-adds an index it had before: the entry is replaced.
  again.add(0.2, PvdCollection::snapshot_name(2));
  again.add(0.2, PvdCollection::snapshot_name(2));
  EXPECT_EQ(PvdCollection(pvd).entries().size(), 3u);
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(PvdCollection, EscapesFileNamesAndRejectsDamage) {
  TempDir d;
  const auto pvd = d / "c.pvd";
  PvdCollection(pvd).add(1.0, "a&b\"c.vtu");
  EXPECT_EQ(PvdCollection(pvd).entries().at(0).file, "a&b\"c.vtu");

  spit(pvd, "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"1\" file=\"x");
  EXPECT_THROW(PvdCollection{pvd}, std::runtime_error);
  spit(pvd, "garbage");
  const std::string msg = error_of([&] { PvdCollection{pvd}; });
  EXPECT_NE(msg.find("c.pvd"), std::string::npos) << msg;
  spit(pvd, "<VTKFile type=\"Collection\"><Collection><DataSet timestep=\"zz\" file=\"x\"/>"
            "</Collection></VTKFile>");
  EXPECT_THROW(PvdCollection{pvd}, std::runtime_error);
}

// ---------------------------------------------------------------------- CSV

TEST(CsvWriter, WritesHeaderAndRowsWithTenDigits) {
  TempDir d;
  const auto p = d / "ts.csv";
  {
    CsvWriter w(p, {"t", "a", "b"});
    w.row({0.1 + 0.2, 1.0 / 3.0, -2e-12});
    // Flushed per row: the content is on disk before the writer closes.
    EXPECT_EQ(slurp(p), "t,a,b\n0.3,0.3333333333,-2e-12\n");
    EXPECT_THROW(w.row({1, 2}), std::runtime_error);
  }
  EXPECT_THROW(CsvWriter(d / "no/dir.csv", {"t"}), std::runtime_error);
  EXPECT_THROW(CsvWriter(d / "x.csv", {"t", "a,b"}), std::runtime_error);
}

TEST(CsvWriter, TruncateRowsAfterResumePointThenAppend) {
  TempDir d;
  const auto p = d / "ts.csv";
  {
    CsvWriter w(p, {"t", "x"});
    for (int i = 0; i < 10; ++i) w.row({static_cast<double>(i), 10.0 * i});
  }
  // A crash mid-row leaves a torn last line.
  std::ofstream(p, std::ios::app) << "10,1";
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 4.5), 5u);
  EXPECT_EQ(slurp(p), "t,x\n0,0\n1,10\n2,20\n3,30\n4,40\n");
  {
    CsvWriter w(p, {"t", "x"}, CsvWriter::Mode::append);
    w.row({5, 50});
  }
  EXPECT_EQ(slurp(p), "t,x\n0,0\n1,10\n2,20\n3,30\n4,40\n5,50\n");
  // Boundary: a row exactly at the resume time is kept.
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 5.0), 6u);
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 4.99999999999), 6u);  // "5" was 4.99999999999 rounded
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, 4.9999), 5u);
  EXPECT_EQ(CsvWriter::truncate_rows_after(p, -1.0), 0u);
  EXPECT_EQ(slurp(p), "t,x\n");
  EXPECT_EQ(CsvWriter::truncate_rows_after(d / "missing.csv", 1.0), 0u);
  EXPECT_FALSE(fs::exists(d / "missing.csv"));
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(CsvWriter, AppendChecksHeaderAndStartsFreshWhenMissing) {
  TempDir d;
  const auto p = d / "ts.csv";
  { CsvWriter(p, {"t", "x"}, CsvWriter::Mode::append).row({1, 2}); }
  EXPECT_EQ(slurp(p), "t,x\n1,2\n");
  const std::string msg = error_of([&] { CsvWriter(p, {"t", "y"}, CsvWriter::Mode::append); });
  EXPECT_NE(msg.find("header"), std::string::npos) << msg;
  std::ofstream(p, std::ios::app) << "3,";
  EXPECT_THROW(CsvWriter(p, {"t", "x"}, CsvWriter::Mode::append), std::runtime_error);
}

// --------------------------------------------------------------------- JSON

TEST(JsonIo, WriteReadAndMergeIntoResults) {
  TempDir d;
  const auto p = d / "results.json";
  write_json_atomic(p, {{"a", {{"x", 1}, {"y", 2}}}, {"b", {1, 2}}});
  EXPECT_EQ(slurp(p).substr(0, 9), "{\n  \"a\": ");
  EXPECT_EQ(slurp(p).back(), '\n');
  const auto merged = merge_into_results(
      p, {{"a", {{"y", 3}, {"z", {{"deep", true}}}}}, {"b", {5}}, {"c", nullptr}});
  const auto back = read_json(p);
  EXPECT_EQ(back, merged);
  EXPECT_EQ(back["a"]["x"], 1);
  EXPECT_EQ(back["a"]["y"], 3);
  EXPECT_EQ(back["a"]["z"]["deep"], true);
  EXPECT_EQ(back["b"], nlohmann::json({5}));
  ASSERT_TRUE(back.contains("c"));
  EXPECT_TRUE(back["c"].is_null());
  // Into a missing file: the patch becomes the file.
  EXPECT_EQ(merge_into_results(d / "new.json", {{"k", 1}}), nlohmann::json({{"k", 1}}));
  EXPECT_EQ(read_json(d / "new.json")["k"], 1);
  EXPECT_FALSE(has_temp_files(d.path()));
}

TEST(JsonIo, ErrorsNameThePath) {
  TempDir d;
  spit(d / "bad.json", "{\"a\": ");
  std::string msg = error_of([&] { read_json(d / "bad.json"); });
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  msg = error_of([&] { merge_into_results(d / "bad.json", {{"a", 1}}); });
  EXPECT_NE(msg.find("bad.json"), std::string::npos) << msg;
  EXPECT_EQ(slurp(d / "bad.json"), "{\"a\": ");  // a damaged file is not overwritten
  msg = error_of([&] { read_json(d / "absent.json"); });
  EXPECT_NE(msg.find("absent.json"), std::string::npos) << msg;
  spit(d / "arr.json", "[1]");
  EXPECT_THROW(merge_into_results(d / "arr.json", {{"a", 1}}), std::runtime_error);
}

// ------------------------------------------------------------- HDF5 bundle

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

// ----------------------------------------------------------------- progress

TEST(ProgressFormat, FormatDurationExamples) {
  EXPECT_EQ(format_duration(3.2), "3.2s");
  EXPECT_EQ(format_duration(0), "0.0s");
  EXPECT_EQ(format_duration(59.94), "59.9s");
  EXPECT_EQ(format_duration(59.96), "1m00s");
  EXPECT_EQ(format_duration(133), "2m13s");
  EXPECT_EQ(format_duration(3599.4), "59m59s");
  EXPECT_EQ(format_duration(3599.6), "1h00m");
  EXPECT_EQ(format_duration(3840), "1h04m");
  EXPECT_EQ(format_duration(100 * 3600 + 59 * 60), "100h59m");
  EXPECT_EQ(format_duration(-1), "--");
  EXPECT_EQ(format_duration(std::nan("")), "--");
  EXPECT_EQ(format_duration(std::numeric_limits<double>::infinity()), "--");
}

namespace {
struct FakeClock {
  double t = 1000;
  std::function<double()> fn() { return [this] { return t; }; }
};
}  // namespace

TEST(ProgressReport, PlainLinesEveryFivePercentWithEta) {
  FakeClock clk;
  std::vector<std::string> sink;
  std::FILE* out = std::tmpfile();
  {
    Progress p("shear", 3.0, false, [&](const std::string& s) { sink.push_back(s); },
               {"", clk.fn(), out});
    for (int i = 0; i <= 300; ++i) {
      p.update(0.01 * i, "mu 0.31");
      clk.t += 1.0;
    }
    p.finish();
  }
  ASSERT_EQ(sink.size(), 22u);  // 0 %, 5 %, ..., 100 %, and the final line
  // At lambda 1.20 of 3.00 after 120 s: 180 s left.
  EXPECT_EQ(sink[8], "[shear] lambda 1.20/3.00  40.0%  ETA 3m00s  mu 0.31");
  EXPECT_EQ(sink[0], "[shear] lambda 0.00/3.00  0.0%  ETA --  mu 0.31");
  EXPECT_EQ(sink.back(), "[shear] done lambda 3.00/3.00 in 5m01s");
  std::rewind(out);
  std::string printed;
  char buf[256];
  while (std::fgets(buf, sizeof buf, out)) printed += buf;
  std::fclose(out);
  EXPECT_EQ(std::count(printed.begin(), printed.end(), '\n'), 22);
  EXPECT_EQ(printed.find('\r'), std::string::npos);
}

TEST(ProgressReport, ResumedPhaseMeasuresRateFromResumePoint) {
  FakeClock clk;
  std::vector<std::string> sink;
  Progress p("shear", 3.0, false, [&](const std::string& s) { sink.push_back(s); },
             {"", clk.fn(), nullptr});
  clk.t += 50;       // setup time before the first update is not progress
  p.update(1.5);     // resumed at 50 %
  clk.t += 10;
  p.update(1.6);     // 0.1 per 10 s: 1.4 left = 140 s
  EXPECT_EQ(p.line(1.6, ""), "[shear] lambda 1.60/3.00  53.3%  ETA 2m20s");
  ASSERT_EQ(sink.size(), 1u);
  EXPECT_EQ(sink[0], "[shear] lambda 1.50/3.00  50.0%  ETA --");
}

TEST(ProgressReport, TerminalRedrawsAtMostFourTimesPerSecond) {
  FakeClock clk;
  std::vector<std::string> sink;
  std::FILE* out = std::tmpfile();
  {
    Progress p("settle", 1.0, true, [&](const std::string& s) { sink.push_back(s); },
               {"", clk.fn(), out});
    for (int i = 0; i < 100; ++i) {  // 100 updates over 6.25 s (steps exact in binary)
      p.update(0.01 * i);
      clk.t += 0.0625;
    }
    p.finish();
  }
  std::rewind(out);
  std::string printed;
  int c;
  while ((c = std::fgetc(out)) != EOF) printed += static_cast<char>(c);
  std::fclose(out);
  const auto redraws = std::count(printed.begin(), printed.end(), '\r');
  EXPECT_EQ(redraws, 25 + 1);  // every 4th update (0.25 s apart), plus the final line
  EXPECT_EQ(std::count(printed.begin(), printed.end(), '\n'), 1);
  EXPECT_NE(printed.find("[settle] t 0.00/1.00"), std::string::npos);
  EXPECT_NE(printed.find("[settle] done t 0.99/1.00 in 6.3s\x1b[K\n"), std::string::npos);
  EXPECT_EQ(sink.size(), 21u);  // the log still gets the 5 % milestones and the end
}
