#pragma once
// Closed-form results for a head-on collision under the contact law of SPEC §2
// (Hertz + Brilliantov viscous normal force): the oracles of SPEC §8a, the
// inversion target e -> A_n used when a config asks for a restitution, and the
// Rayleigh time that sets the automatic time step.
#include "contact/material.hpp"

namespace shz {

// Hertz prefactor rho = (4/3) E* sqrt(R*), so that F_el = rho xi^{3/2}.
double hertz_rho(double E_star, double R_star);

// Mueller & Poeschel (PRE 84, 021302, 2011) [3/6] Pade approximant of the
// normal restitution coefficient, in v* = beta^{1/2} v^{1/10} with
// beta = (3/2) A_n (rho/m_eff)^{2/5}. v is the (positive) impact speed.
double pade_restitution_vstar(double v_star);
double pade_restitution(double A_n, double rho_coef, double m_eff, double v);

// Elastic Hertz impact at relative speed v (A_n = 0).
double hertz_max_overlap(double m_eff, double E_star, double R_star, double v);
double hertz_contact_time(double m_eff, double E_star, double R_star, double v);

// The A_n that makes pade_restitution(A_n, rho_coef, m_eff, v) == e_target.
// e_target in (0, 1]; e_target == 1 gives 0. Throws std::invalid_argument
// outside that range or for v <= 0.
double A_n_for_restitution(double e_target, double rho_coef, double m_eff, double v);

// Rayleigh time pi R_min sqrt(density/G) / (0.1631 nu + 0.8766) of a species,
// with R_min its smallest radius: the period of the fastest surface wave, the
// usual upper bound for a DEM time step.
double rayleigh_time(const Species& s);

}  // namespace shz
