#pragma once
// The time series (timeseries.csv, profile.csv): one header line of column
// names, then one row of numbers per sample. Every row is flushed, so a run
// killed at any moment leaves all rows written so far readable.
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

namespace shz::io {

class CsvWriter {
 public:
  enum class Mode {
    truncate,  // start a fresh file and write the header
    append,    // resume: keep an existing file (whose header must match), else start fresh
  };

  // Throws std::runtime_error naming the path if the file cannot be opened,
  // or (append) if an existing file's header differs from `columns`.
  CsvWriter(const std::string& path, std::vector<std::string> columns, Mode mode = Mode::truncate);
  ~CsvWriter();
  CsvWriter(CsvWriter&& o) noexcept;
  CsvWriter& operator=(CsvWriter&& o) noexcept;
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;

  // Writes one row, each value as core/csv.hpp's Digits::Ten (%.10g, NaN
  // as "nan"), and flushes. Throws if the row's length differs from the
  // header's or the write fails.
  void row(const std::vector<double>& values);

  const std::vector<std::string>& columns() const { return columns_; }
  const std::string& path() const { return path_; }

  // Resume support: rewrites `path` (atomically) keeping the header and the
  // leading rows whose first column is <= column0_max (allowing for the
  // rows' own %.10g rounding); the first row beyond it, and everything
  // after, is dropped, as is a torn last line left by a crash. Returns the number of rows kept; a missing file is left missing
  // and gives 0.
  static std::size_t truncate_rows_after(const std::string& path, double column0_max);

 private:
  std::string path_;
  std::vector<std::string> columns_;
  std::FILE* f_ = nullptr;
};

}  // namespace shz::io
