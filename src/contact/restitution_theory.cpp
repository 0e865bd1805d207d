#include "contact/restitution_theory.hpp"

#include <cmath>
#include <stdexcept>

#include "core/constants.hpp"

namespace shz {

double hertz_rho(double E_star, double R_star) { return (4.0 / 3.0) * E_star * std::sqrt(R_star); }

double pade_restitution_vstar(double s) {
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s, s6 = s5 * s;
  const double num = 1.0 + 1.07232 * s + 0.574198 * s2 + 0.141552 * s3;
  const double den = 1.0 + 1.07232 * s + 1.72765 * s2 + 1.37842 * s3 + 1.19449 * s4 + 0.467273 * s5 +
                     0.235585 * s6;
  return num / den;
}

namespace {
// beta / A_n: the part of beta that does not depend on the dissipation.
double beta_per_A_n(double rho_coef, double m_eff) { return 1.5 * std::pow(rho_coef / m_eff, 0.4); }
}  // namespace

double pade_restitution(double A_n, double rho_coef, double m_eff, double v) {
  const double beta = A_n * beta_per_A_n(rho_coef, m_eff);
  const double v_star = std::sqrt(beta) * std::pow(std::fabs(v), 0.1);
  return pade_restitution_vstar(v_star);
}

double hertz_max_overlap(double m_eff, double E_star, double R_star, double v) {
  return std::pow(15.0 * m_eff * v * v / (16.0 * E_star * std::sqrt(R_star)), 0.4);
}

double hertz_contact_time(double m_eff, double E_star, double R_star, double v) {
  return 2.8683 * std::pow(m_eff * m_eff / (R_star * E_star * E_star * std::fabs(v)), 0.2);
}

double A_n_for_restitution(double e_target, double rho_coef, double m_eff, double v) {
  if (!(e_target > 0.0 && e_target <= 1.0))
    throw std::invalid_argument("A_n_for_restitution: target restitution must be in (0, 1]");
  if (!(v > 0.0)) throw std::invalid_argument("A_n_for_restitution: impact speed must be > 0");
  if (!(rho_coef > 0.0 && m_eff > 0.0))
    throw std::invalid_argument("A_n_for_restitution: rho and m_eff must be > 0");
  if (e_target == 1.0) return 0.0;
  // Plain bisection on v*: the Pade e(v*) falls monotonically from 1 at v* = 0
  // to 0 as v* -> infinity (tested), so a bracket always exists and bisection
  // cannot miss the root. Halving until the bracket is one ulp wide (about
  // 60 iterations) gives v* to double precision, far tighter than any use of
  // A_n needs; the cost is irrelevant (once per pair at set-up), and this
  // layer needs no root-finding library.
  double lo = 0.0, hi = 1.0;
  while (pade_restitution_vstar(hi) > e_target) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e12) throw std::invalid_argument("A_n_for_restitution: target restitution too small");
  }
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;  // bracket is one ulp wide
    if (pade_restitution_vstar(mid) > e_target) lo = mid; else hi = mid;
  }
  const double v_star = 0.5 * (lo + hi);
  // v* = beta^{1/2} v^{1/10}  =>  beta = v*^2 / v^{1/5}.
  const double beta = v_star * v_star / std::pow(v, 0.2);
  return beta / beta_per_A_n(rho_coef, m_eff);
}

double rayleigh_time(const Species& s) {
  const double G = s.material.shear_modulus();
  const double nu = s.material.poisson_ratio;
  return kPi * s.min_radius() * std::sqrt(s.density / G) / (0.1631 * nu + 0.8766);
}

}  // namespace shz
