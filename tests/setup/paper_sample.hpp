#pragma once
// The paper's species (SPEC Table 2) built without the config layer.
#include <vector>

#include "contact/material.hpp"

namespace shz::test {

inline std::vector<Species> paper_species() {
  Species a{"A", 2.5e-3, 0.08, 1017, {50e3, 0.40, 0.005}};
  Species b{"B", 3.0e-3, 0.08, 1017, {5000e3, 0.40, 0.20}};
  return {a, b};
}

}  // namespace shz::test
