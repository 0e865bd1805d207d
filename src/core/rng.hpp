#pragma once
// Deterministic random numbers. std::mt19937_64 is fully specified by the C++
// standard, so streams are identical on every platform; the distributions are
// written here because std:: distributions are implementation-defined.
#include <cstdint>
#include <random>
#include <sstream>
#include <string>

namespace shz {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : eng_(seed) {}
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(eng_() >> 11) * 0x1.0p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  std::uint64_t next() { return eng_(); }
  std::string state() const { std::ostringstream os; os << eng_; return os.str(); }
  void set_state(const std::string& s) { std::istringstream is(s); is >> eng_; }

 private:
  std::mt19937_64 eng_;
};

}  // namespace shz
