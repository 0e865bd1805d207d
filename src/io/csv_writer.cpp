#include "io/csv_writer.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/csv.hpp"
#include "io/atomic_file.hpp"

namespace shz::io {
namespace {

std::string join_header(const std::vector<std::string>& cols) {
  csv::Table t;
  t.fields(cols);
  return t.take();
}

std::string errno_text() { return errno ? std::strerror(errno) : "write failed (the OS gave no reason)"; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "': " + errno_text());
  std::stringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw std::runtime_error("cannot read '" + path + "'");
  return ss.str();
}

}  // namespace

CsvWriter::CsvWriter(const std::string& path, std::vector<std::string> columns, Mode mode)
    : path_(path), columns_(std::move(columns)) {
  if (columns_.empty()) throw std::runtime_error("csv '" + path_ + "': no columns");
  for (const auto& c : columns_)
    if (c.find_first_of(",\n\r\"") != std::string::npos)
      throw std::runtime_error("csv '" + path_ + "': column name '" + c +
                               "' contains a comma, quote or newline");
  const std::string header = join_header(columns_);
  std::error_code ec;
  if (mode == Mode::append && std::filesystem::exists(path_, ec)) {
    const std::string content = read_all(path_);
    if (!content.empty()) {
      const auto nl = content.find('\n');
      std::string existing = content.substr(0, nl);
      if (!existing.empty() && existing.back() == '\r') existing.pop_back();
      if (existing != header)
        throw std::runtime_error("csv '" + path_ + "': existing header '" + existing +
                                 "' differs from '" + header + "'");
      // A torn final line (crash mid-row) would glue onto the next row;
      // truncate_rows_after removes it, here we only refuse to make it worse.
      if (content.back() != '\n')
        throw std::runtime_error("csv '" + path_ +
                                 "': last line is incomplete (call truncate_rows_after first)");
      f_ = std::fopen(path_.c_str(), "a");
      if (!f_) throw std::runtime_error("cannot open '" + path_ + "': " + errno_text());
      return;
    }
  }
  f_ = std::fopen(path_.c_str(), "w");
  if (!f_) throw std::runtime_error("cannot create '" + path_ + "': " + errno_text());
  if (std::fprintf(f_, "%s\n", header.c_str()) < 0 || std::fflush(f_) != 0) {
    const std::string why = errno_text();
    std::fclose(f_);
    f_ = nullptr;
    throw std::runtime_error("cannot write '" + path_ + "': " + why);
  }
}

CsvWriter::~CsvWriter() {
  if (f_) std::fclose(f_);
}

CsvWriter::CsvWriter(CsvWriter&& o) noexcept
    : path_(std::move(o.path_)), columns_(std::move(o.columns_)), f_(o.f_) {
  o.f_ = nullptr;
}

CsvWriter& CsvWriter::operator=(CsvWriter&& o) noexcept {
  if (this != &o) {
    if (f_) std::fclose(f_);
    path_ = std::move(o.path_);
    columns_ = std::move(o.columns_);
    f_ = o.f_;
    o.f_ = nullptr;
  }
  return *this;
}

void CsvWriter::row(const std::vector<double>& values) {
  if (!f_) throw std::runtime_error("csv '" + path_ + "': writer is closed");
  if (values.size() != columns_.size())
    throw std::runtime_error("csv '" + path_ + "': row has " + std::to_string(values.size()) +
                             " values, header has " + std::to_string(columns_.size()));
  // Format the whole line first so a failing write never leaves half a row
  // in the buffer that a later row would complete.
  csv::Table t;
  for (double v : values) t.num(v);
  const std::string line = t.end_row().take();
  const InjectedFault fault = injected_fault(path_);
  if (fault.error) {  // as a full disk would: half a row lands, then the error
    std::fwrite(line.data(), 1, line.size() / 2, f_);
    std::fflush(f_);
    throw std::runtime_error("cannot write '" + path_ + "': " + std::strerror(fault.error));
  }
  errno = 0;
  if (std::fwrite(line.data(), 1, line.size(), f_) != line.size() || std::fflush(f_) != 0)
    throw std::runtime_error("cannot write '" + path_ + "': " + errno_text());
}

std::size_t CsvWriter::truncate_rows_after(const std::string& path, double column0_max) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return 0;
  const std::string content = read_all(path);
  std::string out;
  // Rows hold %.10g-rounded values: a row written at exactly the resume time
  // may read back up to half a unit in the 10th digit above it and must stay.
  const double limit = column0_max + 5e-10 * std::fabs(column0_max);
  std::size_t kept = 0, pos = 0;
  bool header = true;
  while (pos < content.size()) {
    const auto nl = content.find('\n', pos);
    if (nl == std::string::npos) break;  // torn last line
    const std::string line = content.substr(pos, nl - pos);
    pos = nl + 1;
    if (header) {
      out += line + '\n';
      header = false;
      continue;
    }
    const std::string first = line.substr(0, line.find(','));
    char* end = nullptr;
    const double v = std::strtod(first.c_str(), &end);
    // An unparsable first column is damage, not data: stop there as well.
    if (first.empty() || end == first.c_str() || !(v <= limit)) break;
    out += line + '\n';
    ++kept;
  }
  write_file_atomic(path, out);
  return kept;
}

}  // namespace shz::io
