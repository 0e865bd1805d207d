#pragma once
// Time-averaged coarse-grained fields on the (r, z) grid, as produced by
// CoarseGrainer::finalize() (definitions in docs/analysis.md). Fields are
// named arrays with units, in a fixed output order, each of size nr * nz with
// node (ir, iz) at index iz * nr + ir (one row per height). Values that are
// undefined where there is no material (velocities, omega, gamma_dot) are NaN.
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "core/data_bundle.hpp"

namespace shz {

struct CgField {
  std::string name, unit;
  std::vector<double> values;
};

struct CgFields {
  std::size_t nr = 0, nz = 0;
  std::vector<double> r, z;          // node coordinates [m], sizes nr and nz
  double spacing = 0;                // grid spacing h [m]
  double wedge_angle = 0;            // alpha [rad]
  std::string kernel;                // gauss | lucy | heaviside
  double kernel_width = 0;           // analysis.width [m] (unused by heaviside)
  double kernel_cutoff = 0;          // support radius [m] (h/2 for heaviside)
  double kernel_axis_std = 0;        // standard deviation of the kernel per axis [m]
  long samples = 0;                  // snapshots averaged
  double lambda_first = std::numeric_limits<double>::quiet_NaN();  // lambda of first / last sample [rad]
  double lambda_last = std::numeric_limits<double>::quiet_NaN();
  // Number-weighted mean particle diameter of the averaged material, from
  // int nu dV / int n dV (glued particles included) [m].
  double mean_diameter = std::numeric_limits<double>::quiet_NaN();
  std::vector<CgField> fields;

  std::size_t index(std::size_t ir, std::size_t iz) const { return iz * nr + ir; }
  std::size_t nodes() const { return nr * nz; }
  bool has(const std::string& name) const;
  const std::vector<double>& at(const std::string& name) const;  // throws if missing
  const std::string& unit(const std::string& name) const;
  // Adds the field, or replaces one of the same name in place (keeps the order).
  void set(const std::string& name, const std::string& unit, std::vector<double> values);

  // For HDF5: f64 "r", "z" (axes) and "field.<name>" per field; attrs
  // "unit.<name>", "kernel", "layout"; i64 "shape" = {nz, nr}, "samples";
  // f64 scalars "spacing", "wedge_angle", "kernel_width", ... as 1-element arrays.
  DataBundle to_bundle() const;
};

// One row per grid node: r[m],z[m], then every field as name[unit]. Numbers
// with 10 significant digits; NaN as "nan".
std::string fields_csv(const CgFields& f);

}  // namespace shz
