#include "io/vtu_writer.hpp"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/atomic_file.hpp"

namespace shz::io {
namespace {

// One array of the appended block. VTK's raw appended layout: each array is
// a UInt64 byte count followed by its bytes, and the XML `offset` is where
// that count starts, counted from the byte after the '_' marker.
struct Array {
  std::string xml_attrs;  // type, Name, NumberOfComponents
  std::string bytes;
};

template <class T>
void append_pod(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

template <class T>
Array scalar_array(const char* type, const char* name, const std::vector<T>& v) {
  Array a{std::string("type=\"") + type + "\" Name=\"" + name + "\"", {}};
  a.bytes.assign(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  return a;
}

Array vec3_array(const char* name, const std::vector<Vec3>& v) {
  Array a{std::string("type=\"Float64\"") + (name ? std::string(" Name=\"") + name + "\"" : "") +
              " NumberOfComponents=\"3\"",
          {}};
  a.bytes.reserve(v.size() * 3 * sizeof(double));
  for (const auto& p : v) {
    append_pod(a.bytes, p.x);
    append_pod(a.bytes, p.y);
    append_pod(a.bytes, p.z);
  }
  return a;
}

std::string fmt_double(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

void check_size(const char* what, std::size_t got, std::size_t n) {
  if (got != n)
    throw std::runtime_error(std::string("vtu: particle array '") + what + "' has " +
                             std::to_string(got) + " entries, expected " + std::to_string(n));
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string xml_unescape(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') { o += s[i]; continue; }
    const auto semi = s.find(';', i);
    if (semi == std::string::npos) throw std::runtime_error("bad XML entity");
    const std::string ent = s.substr(i + 1, semi - i - 1);
    if (ent == "amp") o += '&';
    else if (ent == "lt") o += '<';
    else if (ent == "gt") o += '>';
    else if (ent == "quot") o += '"';
    else if (ent == "apos") o += '\'';
    else throw std::runtime_error("unsupported XML entity '&" + ent + ";'");
    i = semi;
  }
  return o;
}

}  // namespace

std::string particles_vtu_bytes(const ParticleSample& p, const std::vector<std::int64_t>& ids,
                                double time, double lambda) {
  const std::size_t n = p.size();
  check_size("v", p.v.size(), n);
  check_size("w", p.w.size(), n);
  check_size("radius", p.radius.size(), n);
  check_size("species", p.species.size(), n);
  check_size("fixed", p.fixed.size(), n);
  if (!ids.empty()) check_size("id", ids.size(), n);

  std::vector<std::int64_t> id = ids;
  if (id.empty()) {
    id.resize(n);
    for (std::size_t i = 0; i < n; ++i) id[i] = static_cast<std::int64_t>(i);
  }
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  const std::vector<std::uint8_t> types(n, 1);  // VTK_VERTEX

  std::vector<Array> point_data;
  point_data.push_back(scalar_array("Float64", "radius", p.radius));
  point_data.push_back(scalar_array("Int32", "species", p.species));
  point_data.push_back(vec3_array("velocity", p.v));
  point_data.push_back(vec3_array("angular_velocity", p.w));
  point_data.push_back(scalar_array("UInt8", "fixed", p.fixed));
  point_data.push_back(scalar_array("Int64", "id", id));
  Array points = vec3_array("Points", p.x);
  std::vector<Array> cells;
  cells.push_back(scalar_array("Int64", "connectivity", connectivity));
  cells.push_back(scalar_array("Int64", "offsets", offsets));
  cells.push_back(scalar_array("UInt8", "types", types));

  std::uint64_t offset = 0;
  std::string appended;
  std::ostringstream x;
  auto emit = [&](const Array& a, const char* indent) {
    x << indent << "<DataArray " << a.xml_attrs << " format=\"appended\" offset=\"" << offset
      << "\"/>\n";
    const std::uint64_t nbytes = a.bytes.size();
    append_pod(appended, nbytes);
    appended += a.bytes;
    offset += sizeof(nbytes) + nbytes;
  };

  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  // version 1.0 is the one that goes with header_type="UInt64".
  x << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"" << order
    << "\" header_type=\"UInt64\">\n"
    << "  <UnstructuredGrid>\n";
  if (std::isfinite(time) || std::isfinite(lambda)) {
    x << "    <FieldData>\n";
    if (std::isfinite(time))
      x << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" "
           "format=\"ascii\">"
        << fmt_double(time) << "</DataArray>\n";
    if (std::isfinite(lambda))
      x << "      <DataArray type=\"Float64\" Name=\"lambda\" NumberOfTuples=\"1\" "
           "format=\"ascii\">"
        << fmt_double(lambda) << "</DataArray>\n";
    x << "    </FieldData>\n";
  }
  x << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfCells=\"" << n << "\">\n"
    << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
  for (const auto& a : point_data) emit(a, "        ");
  x << "      </PointData>\n"
    << "      <Points>\n";
  emit(points, "        ");
  x << "      </Points>\n"
    << "      <Cells>\n";
  for (const auto& a : cells) emit(a, "        ");
  x << "      </Cells>\n"
    << "    </Piece>\n"
    << "  </UnstructuredGrid>\n"
    << "  <AppendedData encoding=\"raw\">\n"
    << "   _";
  std::string out = x.str();
  out.reserve(out.size() + appended.size() + 40);
  out += appended;
  out += "\n  </AppendedData>\n</VTKFile>\n";
  return out;
}

void write_particles_vtu(const std::string& path, const ParticleSample& particles,
                         const std::vector<std::int64_t>& ids, double time, double lambda) {
  std::string bytes;
  try {
    bytes = particles_vtu_bytes(particles, ids, time, lambda);
  } catch (const std::exception& e) {
    throw std::runtime_error("cannot write '" + path + "': " + e.what());
  }
  write_file_atomic(path, bytes);
}

std::string particles_pvtu_bytes(const std::vector<std::string>& pieces) {
  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  std::ostringstream x;
  // The arrays of particles_vtu_bytes, in its order, types and components.
  x << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"" << order
    << "\" header_type=\"UInt64\">\n"
    << "  <PUnstructuredGrid GhostLevel=\"0\">\n"
    << "    <PPointData Scalars=\"radius\" Vectors=\"velocity\">\n"
    << "      <PDataArray type=\"Float64\" Name=\"radius\"/>\n"
    << "      <PDataArray type=\"Int32\" Name=\"species\"/>\n"
    << "      <PDataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\"/>\n"
    << "      <PDataArray type=\"Float64\" Name=\"angular_velocity\" NumberOfComponents=\"3\"/>\n"
    << "      <PDataArray type=\"UInt8\" Name=\"fixed\"/>\n"
    << "      <PDataArray type=\"Int64\" Name=\"id\"/>\n"
    << "    </PPointData>\n"
    << "    <PPoints>\n"
    << "      <PDataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\"/>\n"
    << "    </PPoints>\n";
  for (const auto& p : pieces) x << "    <Piece Source=\"" << xml_escape(p) << "\"/>\n";
  x << "  </PUnstructuredGrid>\n"
    << "</VTKFile>\n";
  return x.str();
}

void write_particles_pvtu(const std::string& path, const std::vector<std::string>& pieces) {
  if (pieces.empty()) throw std::runtime_error("cannot write '" + path + "': a .pvtu needs at least one piece");
  write_file_atomic(path, particles_pvtu_bytes(pieces));
}

// ---------------------------------------------------------------------------

PvdCollection::PvdCollection(std::string pvd_path) : path_(std::move(pvd_path)) {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) return;
  std::ifstream in(path_, std::ios::binary);
  // A collection that exists but cannot be read must not be silently replaced.
  if (!in) throw std::runtime_error("cannot read '" + path_ + "': " + std::strerror(errno));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string s = ss.str();
  auto bad = [&](const std::string& why) {
    return std::runtime_error("cannot read collection '" + path_ + "': " + why);
  };
  if (s.find("type=\"Collection\"") == std::string::npos) throw bad("not a VTK Collection file");
  if (s.find("</Collection>") == std::string::npos) throw bad("truncated (no </Collection>)");

  auto attr = [&](const std::string& tag, const char* name) -> std::string {
    const std::string key = std::string(" ") + name + "=\"";
    const auto a = tag.find(key);
    if (a == std::string::npos) throw bad(std::string("DataSet without ") + name);
    const auto b = tag.find('"', a + key.size());
    if (b == std::string::npos) throw bad("unterminated attribute");
    try {
      return xml_unescape(tag.substr(a + key.size(), b - a - key.size()));
    } catch (const std::exception& e) {
      throw bad(e.what());
    }
  };
  for (std::size_t pos = s.find("<DataSet"); pos != std::string::npos;
       pos = s.find("<DataSet", pos + 1)) {
    const auto end = s.find('>', pos);
    if (end == std::string::npos) throw bad("unterminated DataSet element");
    const std::string tag = s.substr(pos, end - pos);
    Entry e;
    const std::string ts = attr(tag, "timestep");
    char* stop = nullptr;
    errno = 0;
    e.timestep = std::strtod(ts.c_str(), &stop);
    if (ts.empty() || *stop != '\0' || errno == ERANGE) throw bad("bad timestep '" + ts + "'");
    e.file = attr(tag, "file");
    entries_.push_back(std::move(e));
  }
}

void PvdCollection::save() const {
  std::ostringstream x;
  const char* order = std::endian::native == std::endian::little ? "LittleEndian" : "BigEndian";
  x << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"" << order << "\">\n"
    << "  <Collection>\n";
  for (const auto& e : entries_)
    x << "    <DataSet timestep=\"" << fmt_double(e.timestep) << "\" group=\"\" part=\"0\" file=\""
      << xml_escape(e.file) << "\"/>\n";
  x << "  </Collection>\n"
    << "</VTKFile>\n";
  write_file_atomic(path_, x.str());
}

void PvdCollection::add(double timestep, const std::string& file) {
  if (!std::isfinite(timestep))
    throw std::runtime_error("collection '" + path_ + "': non-finite timestep for '" + file + "'");
  bool replaced = false;
  for (auto& e : entries_)
    if (e.file == file) { e.timestep = timestep; replaced = true; }
  if (!replaced) entries_.push_back({timestep, file});
  save();
}

std::vector<PvdCollection::Entry> PvdCollection::truncate_after(double t) {
  std::vector<Entry> kept, dropped;
  for (auto& e : entries_) (e.timestep > t ? dropped : kept).push_back(e);
  entries_ = std::move(kept);
  save();
  return dropped;
}

std::size_t PvdCollection::next_index() const {
  std::size_t next = 0;
  for (const auto& e : entries_) {
    auto dot = e.file.rfind(".vtu");
    if (dot == std::string::npos) dot = e.file.rfind(".pvtu");
    if (dot == std::string::npos || dot == 0) continue;
    std::size_t b = dot;
    while (b > 0 && e.file[b - 1] >= '0' && e.file[b - 1] <= '9') --b;
    if (b == dot || dot - b > 18) continue;
    const std::size_t idx = std::stoull(e.file.substr(b, dot - b));
    next = std::max(next, idx + 1);
  }
  return next;
}

std::string PvdCollection::snapshot_name(std::size_t index) {
  char b[64];
  std::snprintf(b, sizeof b, "snapshots/snap_%06zu.vtu", index);
  return b;
}

std::string PvdCollection::parallel_snapshot_name(std::size_t index) {
  char b[64];
  std::snprintf(b, sizeof b, "snapshots/snap_%06zu.pvtu", index);
  return b;
}

std::string PvdCollection::piece_name(std::size_t index, int piece) {
  char b[80];
  std::snprintf(b, sizeof b, "snapshots/snap_%06zu_p%d.vtu", index, piece);
  return b;
}

}  // namespace shz::io
