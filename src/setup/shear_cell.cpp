#include "setup/shear_cell.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/constants.hpp"
#include "setup/sample.hpp"

namespace shz {

namespace {
constexpr int kFloor = 0;
constexpr int kOuter = 0;  // cylinder indices
constexpr int kInner = 1;
}  // namespace

ShearCell make_shear_cell(const CellParams& p, double pair_cutoff) {
  ShearCell c;
  c.params = p;
  c.wedge.angle = p.wedge_angle_deg * kPi / 180.0;
  const double safe = c.wedge.min_safe_radius(pair_cutoff);
  if (p.inner_radius < 0) {
    c.inner_radius = safe;
  } else {
    c.inner_radius = p.inner_radius;
    if (c.inner_radius < safe) {
      std::ostringstream os;
      os << "cell.inner_radius = " << p.inner_radius << " m is too small for a " << p.wedge_angle_deg
         << "-degree wedge: periodic images would overlap below r = " << safe << " m (use \"auto\")";
      throw std::invalid_argument(os.str());
    }
  }
  if (c.inner_radius >= p.split_radius) {
    std::ostringstream os;
    os << "cell.inner_radius (" << c.inner_radius << " m, resolved) must be smaller than cell.split_radius ("
       << p.split_radius << " m); use a wider wedge (cell.wedge_angle = " << p.wedge_angle_deg << ")";
    throw std::invalid_argument(os.str());
  }
  if (p.outer_radius - c.inner_radius < 4 * pair_cutoff) {
    std::ostringstream os;
    os << "cell.outer_radius = " << p.outer_radius << " m leaves no room for particles between r_in = "
       << c.inner_radius << " m and the outer wall";
    throw std::invalid_argument(os.str());
  }
  return c;
}

double ShearCell::floor_area() const {
  return 0.5 * wedge.angle * (params.outer_radius * params.outer_radius - inner_radius * inner_radius);
}

double ShearCell::area_fraction() const { return floor_area() / (kPi * kPaperOuterRadius * kPaperOuterRadius); }

WallSet ShearCell::walls() const {
  WallSet w;
  FloorPlane fl;
  fl.z0 = 0;
  fl.split_radius = params.split_radius;
  w.floors.push_back(fl);
  AxialCylinder outer;
  outer.radius = params.outer_radius;
  outer.contain_inside = true;
  w.cylinders.push_back(outer);
  if (inner_radius > 0) {
    AxialCylinder inner;
    inner.radius = inner_radius;
    inner.contain_inside = false;
    w.cylinders.push_back(inner);
  }
  return w;
}

void ShearCell::set_disk_omega(Engine& e, double omega) const {
  WallSet& w = e.walls();
  w.floors[kFloor].omega_inner = omega;
  if (w.cylinders.size() > static_cast<std::size_t>(kInner)) w.cylinders[kInner].omega = omega;
  (void)kOuter;
  e.set_glued_omega(omega);
}

bool ShearCell::contains(const Vec3& x, double R) const {
  const double r = std::sqrt(x.x * x.x + x.y * x.y);
  return r + R <= params.outer_radius && r - R >= inner_radius && x.z >= R;
}

}  // namespace shz
