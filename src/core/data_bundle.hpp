#pragma once
// A named collection of flat arrays and string attributes: the neutral form in
// which engine state, analysis accumulators and snapshots are handed to io/
// (HDF5 files, checkpoints) without the lower layers knowing about files.
#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace shz {

struct DataBundle {
  std::map<std::string, std::vector<double>> f64;
  std::map<std::string, std::vector<std::int64_t>> i64;
  std::map<std::string, std::vector<std::uint8_t>> u8;
  std::map<std::string, std::string> attrs;

  template <class M>
  static const typename M::mapped_type& get(const M& m, const std::string& k) {
    auto it = m.find(k);
    if (it == m.end()) throw std::runtime_error("data bundle: missing entry '" + k + "'");
    return it->second;
  }
  const std::vector<double>& doubles(const std::string& k) const { return get(f64, k); }
  const std::vector<std::int64_t>& ints(const std::string& k) const { return get(i64, k); }
  const std::vector<std::uint8_t>& bytes(const std::string& k) const { return get(u8, k); }
  const std::string& attr(const std::string& k) const { return get(attrs, k); }
};

}  // namespace shz
