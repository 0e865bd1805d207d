#pragma once
// Shear band from the coarse-grained angular velocity (SPEC §7, paper eq. 6):
// at each height, omega(r)/omega_o = 0.5 - 0.5 erf((r - R_c)/W) fitted by
// nonlinear least squares (GSL multifit_nlinear, trust region), with standard
// errors sqrt(diag(J^T J)^-1 * chi^2/(n - p)) and R^2.
#include <limits>
#include <string>
#include <vector>

#include "analysis/cg_fields.hpp"

namespace shz {

inline constexpr double kFitNaN = std::numeric_limits<double>::quiet_NaN();

struct ErfFit {
  double R_c = kFitNaN, R_c_err = kFitNaN, W = kFitNaN, W_err = kFitNaN, r2 = kFitNaN;
  int n_points = 0;
  bool ok = false;  // converged, W > 0, R_c inside the data, finite errors
};

// Unweighted fit of the points (r_i, y_i); NaN points are skipped. Needs at
// least 4 finite points.
ErfFit fit_erf(const std::vector<double>& r, const std::vector<double>& omega_ratio, double Rc_guess, double W_guess);

struct ShearBandOptions {
  // Rows below this height are invalid: the glued floor layer and the layer
  // locked into it. < 0: 2 mean particle diameters (CgFields::mean_diameter).
  double floor_exclusion = -1;
  // Rows above H - this are invalid: the kernel straddles the free surface.
  // < 0: one kernel standard deviation (at least half a grid spacing).
  double surface_exclusion = -1;
  double min_r2 = 0.9;
  // Points of a row used in its fit: finite omega and density at least this
  // fraction of the row's largest density (drops kernel tails past the walls).
  double min_density_fraction = 0.5;
};

struct ShearBandRow {
  double z = 0, R_c = kFitNaN, R_c_err = kFitNaN, W = kFitNaN, W_err = kFitNaN, r2 = kFitNaN;
  bool valid = false;
  int n_points = 0;
};

struct ShearBandProfile {
  std::vector<ShearBandRow> rows;  // one per grid height, bottom to top
  // Headline at z_top: a fit of the profile linearly interpolated in z between
  // the two grid rows around z_top (exactly the row when z_top is a node).
  ShearBandRow top;
  double z_min_valid = 0, z_max_valid = 0;  // the height window of the mask [m]
};

// z_top < 0 means 0.8 H. split_radius seeds the fit where omega/omega_o never
// crosses 1/2.
ShearBandProfile fit_shear_band(const CgFields& f, double omega_o, double filling_height, double z_top,
                                double split_radius, const ShearBandOptions& opt = {});

// z[m],R_c[m],R_c_err[m],W[m],W_err[m],r2,valid — one row per grid height.
std::string profile_csv(const ShearBandProfile& p);

}  // namespace shz
