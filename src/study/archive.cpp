// The study's archive: each finished case's small outputs, kept where they can
// be committed (e.g. docs/results/protocol/cases/NAME), so that --collect can
// rebuild the tables and figures after the run directories are gone.
// Checkpoints, snapshots and samples never go there (docs/study.md, "Archive").
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/csv.hpp"
#include "io/atomic_file.hpp"
#include "io/bundle_h5.hpp"
#include "study/study.hpp"

namespace shz::study {

namespace fs = std::filesystem;

namespace {

// The fields the study figures draw (docs/study.md), of fields.h5.
const char* const kFigureFields[] = {"density", "omega", "gamma_dot", "P", "tau", "volume_fraction_A",
                                     "volume_fraction_B", "friction_selected"};

std::string reduced_fields_csv(const DataBundle& b) {
  const auto& r = b.doubles("r");
  const auto& z = b.doubles("z");
  std::vector<const std::vector<double>*> cols;
  csv::Table t;
  t.field("r[m]").field("z[m]");
  for (const char* name : kFigureFields) {
    const auto it = b.f64.find(std::string("field.") + name);
    if (it == b.f64.end()) continue;
    cols.push_back(&it->second);
    const auto u = b.attrs.find(std::string("unit.") + name);
    t.field(std::string(name) + "[" + (u == b.attrs.end() ? "" : u->second) + "]");
  }
  t.end_row();
  for (std::size_t iz = 0; iz < z.size(); ++iz)
    for (std::size_t ir = 0; ir < r.size(); ++ir) {
      t.num(r[ir]).num(z[iz]);
      for (const auto* c : cols) t.num((*c)[iz * r.size() + ir]);
      t.end_row();
    }
  return t.take();
}

// gzip through zlib (a Debian package, already linked by HDF5); written to a
// temporary name and renamed, as every other output.
void write_gzip_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = io::atomic_temp_path(path);
  gzFile f = gzopen(tmp.c_str(), "wb9");
  if (!f) throw std::runtime_error("cannot write '" + tmp + "'");
  const bool ok = gzwrite(f, text.data(), static_cast<unsigned>(text.size())) == static_cast<int>(text.size());
  if (gzclose(f) != Z_OK || !ok) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw std::runtime_error("writing '" + tmp + "' failed");
  }
  io::commit_atomic(tmp, path);
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  if (!f) throw std::runtime_error("cannot read '" + p.string() + "'");
  return std::string(std::istreambuf_iterator<char>(f), {});
}

}  // namespace

std::string archive_dir(const StudySpec& s, const StudyCase& c) {
  return s.archive.empty() ? std::string() : s.archive + "/cases/" + c.name;
}

std::string result_dir(const StudySpec& s, const std::vector<StudyCase>& cases, const StudyCase& c) {
  const StudyCase& src = c.same_as >= 0 ? cases.at(static_cast<std::size_t>(c.same_as)) : c;
  const std::string own = case_dir(s, src);
  if (case_state(own) == CaseState::Finished) return own;
  const std::string arch = archive_dir(s, src);
  if (!arch.empty() && case_state(arch) == CaseState::Finished) return arch;
  return own;
}

void archive_case(const StudySpec& s, const StudyCase& c) {
  if (s.archive.empty()) return;
  const fs::path from = case_dir(s, c);
  if (case_state(from.string()) != CaseState::Finished) return;
  const fs::path to = archive_dir(s, c);
  fs::create_directories(to);
  // results.json last: its final_state_digest is what marks the copy finished.
  for (const char* name : {"config.toml", "profile.csv", "blocks.csv", "block_profiles.csv", "evolution.csv",
                           "segregation.csv", "log.txt"})
    if (fs::exists(from / name)) io::write_file_atomic((to / name).string(), read_file(from / name));
  if (fs::exists(from / "timeseries.csv"))
    write_gzip_atomic((to / "timeseries.csv.gz").string(), read_file(from / "timeseries.csv"));
  if (fs::exists(from / "fields.h5"))
    write_gzip_atomic((to / "fields.csv.gz").string(), reduced_fields_csv(io::read_bundle_h5((from / "fields.h5").string())));
  io::write_file_atomic((to / "results.json").string(), read_file(from / "results.json"));
}

}  // namespace shz::study
