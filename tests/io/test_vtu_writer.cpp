// VTU snapshots and the PVD collection that lists them.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "io/vtu_writer.hpp"
#include "io_fixtures.hpp"

using namespace shz;
using namespace shz::io;
using namespace shz::iotest;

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

// A .pvtu must declare exactly the arrays its pieces hold (name, type,
// components), or ParaView refuses or mislabels them.
TEST(PvtuWriter, DeclaresThePiecesArraysAndListsThePiecesInOrder) {
  TempDir d;
  const std::string vtu = particles_vtu_bytes(sample(3));
  // Point data and points; the cells' arrays are not declared (VTK's own
  // .pvtu writer does not either: a reader takes them from the pieces).
  std::vector<VtuArray> want;
  for (const VtuArray& a : check_vtu(vtu, 3))
    if (a.name != "connectivity" && a.name != "offsets" && a.name != "types") want.push_back(a);
  ASSERT_EQ(want.size(), 7u);
  write_particles_pvtu(d / "s.pvtu", {"s_p0.vtu", "s_p1.vtu", "a&b.vtu"});
  const std::string s = slurp(d / "s.pvtu");
  EXPECT_EQ(s.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PUnstructuredGrid\"", 0), 0u);
  EXPECT_NE(s.find("header_type=\"UInt64\""), std::string::npos);
  std::vector<VtuArray> got;
  for (auto pos = s.find("<PDataArray"); pos != std::string::npos; pos = s.find("<PDataArray", pos + 1)) {
    const std::string tag = s.substr(pos, s.find('>', pos) - pos);
    VtuArray a;
    a.name = attr_of(tag, "Name");
    a.type = attr_of(tag, "type");
    const std::string nc = attr_of(tag, "NumberOfComponents");
    a.components = nc.empty() ? 1 : std::stoi(nc);
    got.push_back(a);
  }
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) {
    EXPECT_EQ(got[k].name, want[k].name);
    EXPECT_EQ(got[k].type, want[k].type) << want[k].name;
    EXPECT_EQ(got[k].components, want[k].components) << want[k].name;
  }
  const auto p0 = s.find("<Piece Source=\"s_p0.vtu\"/>"), p1 = s.find("<Piece Source=\"s_p1.vtu\"/>");
  EXPECT_NE(p0, std::string::npos);
  EXPECT_LT(p0, p1);
  EXPECT_NE(s.find("<Piece Source=\"a&amp;b.vtu\"/>"), std::string::npos);
  EXPECT_FALSE(has_temp_files(d.path()));
  EXPECT_THROW(write_particles_pvtu(d / "none.pvtu", {}), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(d / "none.pvtu"));
}

TEST(PvdCollection, CountsParallelSnapshotsInItsNumbering) {
  TempDir d;
  PvdCollection c(d / "snapshots.pvd");
  c.add(0.0, PvdCollection::snapshot_name(0));
  c.add(0.1, PvdCollection::parallel_snapshot_name(1));
  EXPECT_EQ(PvdCollection::parallel_snapshot_name(1), "snapshots/snap_000001.pvtu");
  EXPECT_EQ(PvdCollection::piece_name(1, 3), "snapshots/snap_000001_p3.vtu");
  EXPECT_EQ(c.next_index(), 2u);
  EXPECT_EQ(PvdCollection(d / "snapshots.pvd").next_index(), 2u);
}
