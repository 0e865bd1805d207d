#include "setup/sample.hpp"

#include <cmath>
#include <stdexcept>

namespace shz {

void volume_rule_counts(double X, double N0, double dA, double dB, double& NA, double& NB) {
  const double q = std::pow(dB / dA, 3);
  // N_A = N0 - q N_B and X = N_B / (N_A + N_B)  =>  N_B = X N0 / (1 + X (q - 1)).
  NB = X * N0 / (1.0 + X * (q - 1.0));
  NA = N0 - q * NB;
  if (NA < 0) NA = 0;
}

SampleCounts sample_counts(const SampleParams& p, const std::vector<Species>& species, double area_fraction) {
  if (species.size() != 2) throw std::invalid_argument("sample: exactly two species (A, B) are needed");
  double NA = -1, NB = -1;
  for (int k = 0; k < 7; ++k) {
    if (std::abs(p.X - kTable1X[k]) < 1e-9) { NA = kTable1A[k]; NB = kTable1B[k]; }
  }
  if (NA < 0) volume_rule_counts(p.X, kTable1A[0], species[0].diameter, species[1].diameter, NA, NB);
  SampleCounts c;
  c.A = p.count_A >= 0 ? p.count_A : std::lround(NA * area_fraction);
  c.B = p.count_B >= 0 ? p.count_B : std::lround(NB * area_fraction);
  return c;
}

std::vector<Species> apply_material_case(std::vector<Species> s, MaterialCase c) {
  Material& a = s.at(0).material;
  Material& b = s.at(1).material;
  switch (c) {
    case MaterialCase::Real: break;
    case MaterialCase::ESoftMuReal: b.youngs_modulus = a.youngs_modulus; break;
    case MaterialCase::EHardMuReal: a.youngs_modulus = b.youngs_modulus; break;
    case MaterialCase::ERealMuSoft: b.friction = a.friction; break;
    case MaterialCase::ERealMuHard: a.friction = b.friction; break;
  }
  return s;
}

const char* material_case_name(MaterialCase c) {
  switch (c) {
    case MaterialCase::Real: return "real";
    case MaterialCase::ESoftMuReal: return "E_soft_mu_real";
    case MaterialCase::EHardMuReal: return "E_hard_mu_real";
    case MaterialCase::ERealMuSoft: return "E_real_mu_soft";
    case MaterialCase::ERealMuHard: return "E_real_mu_hard";
  }
  return "?";
}

}  // namespace shz
