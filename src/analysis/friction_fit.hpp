#pragma once
// Macroscopic friction coefficient (SPEC §7, paper eq. 8): in the bulk, the
// nodes of each height whose strain rate exceeds 0.8 of that height's
// maximum (the shear band centre, gamma_dot > gamma_dot_c(z)), fitted by
// tau = mu P through the origin (GSL gsl_fit_mul).
#include <cstdint>
#include <limits>
#include <vector>

#include "analysis/cg_fields.hpp"

namespace shz {

struct FrictionOptions {
  double rate_fraction = 0.8;     // gamma_dot_c(z) = rate_fraction * max_r gamma_dot(r, z)
  double density_fraction = 0.5;  // bulk: density >= this * median bulk density
  // Bulk: at least this far from the floor (z = 0), the free surface, the
  // inner edge of the grid and the outer wall, where the kernel is cut and
  // stresses are underestimated. < 0: one kernel cutoff (at least one grid spacing).
  double margin = -1;
};

struct FrictionFit {
  double mu = std::numeric_limits<double>::quiet_NaN();
  double mu_err = std::numeric_limits<double>::quiet_NaN();  // standard error from the scatter about the line
  long n_points = 0;
  std::vector<std::uint8_t> selected;  // per node (CgFields layout): 1 = used in the fit
};

FrictionFit fit_friction(const CgFields& f, double filling_height, double outer_radius, const FrictionOptions& opt = {});

// Adds the selection as field "friction_selected" (0/1) so fields.csv carries it.
void mark_friction_selection(CgFields& f, const FrictionFit& fit);

}  // namespace shz
