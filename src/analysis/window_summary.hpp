#pragma once
// What one averaging window yields (SPEC §7): the shear band at the headline
// height and over every height, the macroscopic friction, and the species'
// mean r and z over the window's samples. Shared by the run's main window,
// its blocks and the lambda-resolved series (docs/analysis.md, "Windows").
#include <vector>

#include "analysis/cg_fields.hpp"
#include "analysis/friction_fit.hpp"
#include "analysis/shear_band_fit.hpp"

namespace shz {

// The cell facts a fit needs besides the fields.
struct BandGeometry {
  double omega = 0;           // disk angular velocity omega_o [rad/s]
  double filling_height = 0;  // H [m]
  double split_radius = 0;    // R_s [m]
  double outer_radius = 0;    // R_o [m]
};

// The headline height: analysis.z_top when the bed reaches above it by a
// kernel standard deviation (SPEC §7: one height for every X), else 0.8 H
// with `fallback` set; z_top_param < 0 asks for 0.8 H outright.
struct HeadlineHeight {
  double z = 0;
  bool fallback = false;
};
HeadlineHeight headline_height(double z_top_param, double filling_height, double kernel_axis_std);

struct WindowSummary {
  double lambda_begin = 0, lambda_end = 0;  // the window [rad]
  long samples = 0;
  HeadlineHeight z_top;
  ShearBandProfile band;                    // band.top: the headline fit
  double mu = kFitNaN, mu_err = kFitNaN;
  long mu_points = 0;
  // Mean over the window's samples of the species' mean r and z (mobile
  // particles; NaN for an absent species) [m].
  double mean_r[2] = {kFitNaN, kFitNaN}, mean_z[2] = {kFitNaN, kFitNaN};
};

// Fits the band and the friction on `f`; marks the friction selection in f.
WindowSummary summarize_fields(CgFields& f, const BandGeometry& g, double z_top_param);

}  // namespace shz
