#pragma once
// 64-bit FNV-1a over raw bytes: enough to detect any bit change in a state
// digest or checkpoint payload (not cryptographic; not meant to be).
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace shz {

class Fnv1a {
 public:
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) { h_ ^= p[i]; h_ *= 0x100000001b3ULL; }
  }
  template <class T> void add_value(const T& v) { add(&v, sizeof(T)); }
  std::uint64_t value() const { return h_; }
  std::string hex() const { char b[17]; std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h_)); return b; }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace shz
