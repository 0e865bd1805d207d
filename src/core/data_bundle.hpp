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

  // Nesting: copy every entry of `b` into this bundle under "prefix/...".
  void insert_prefixed(const std::string& prefix, const DataBundle& b) {
    for (const auto& [k, v] : b.f64) f64[prefix + "/" + k] = v;
    for (const auto& [k, v] : b.i64) i64[prefix + "/" + k] = v;
    for (const auto& [k, v] : b.u8) u8[prefix + "/" + k] = v;
    for (const auto& [k, v] : b.attrs) attrs[prefix + "/" + k] = v;
  }
  // The entries under "prefix/", with the prefix removed.
  DataBundle extract_prefixed(const std::string& prefix) const {
    DataBundle out;
    const std::string p = prefix + "/";
    auto take = [&](const auto& src, auto& dst) {
      for (const auto& [k, v] : src)
        if (k.compare(0, p.size(), p) == 0) dst[k.substr(p.size())] = v;
    };
    take(f64, out.f64);
    take(i64, out.i64);
    take(u8, out.u8);
    take(attrs, out.attrs);
    return out;
  }
  bool empty() const { return f64.empty() && i64.empty() && u8.empty() && attrs.empty(); }
};

}  // namespace shz
