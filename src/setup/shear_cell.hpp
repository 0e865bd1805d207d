#pragma once
// The split-bottom shear cell as a geometry plus a driver for the engine:
// a floor split at R_s (inner part turning with the disk), a still outer
// cylinder, and — for a wedge — rotational periodicity and a small inner
// cylinder turning with the disk (see docs/presets.md for why).
#include <string>

#include "engine/engine.hpp"
#include "geometry/cell_params.hpp"
#include "geometry/walls.hpp"
#include "geometry/wedge.hpp"

namespace shz {

struct ShearCell {
  CellParams params;
  double inner_radius = 0;  // resolved r_in (0 = none)
  Wedge wedge;

  // Floor area of the domain over the paper's full floor (pi * 75 mm^2):
  // the factor that scales the Table 1 counts so the filling height stays ~20 mm.
  double area_fraction() const;
  double floor_area() const;
  WallSet walls() const;
  // Drive: the inner floor, the inner cylinder and the glued rotating layer.
  void set_disk_omega(Engine& e, double omega) const;
  bool contains(const Vec3& x, double R) const;  // a sphere fits inside (radially)
};

// Resolves the inner radius ("auto": the smallest radius at which the wedge's
// periodic images are unambiguous for pairs of cut-off `pair_cutoff`) and checks
// that the geometry is possible; throws std::invalid_argument naming the key.
ShearCell make_shear_cell(const CellParams& p, double pair_cutoff);

}  // namespace shz
