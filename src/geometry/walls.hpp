#pragma once
// Walls of an axisymmetric container with its axis along z through the origin:
// horizontal floors whose angular velocity depends on the radius (split
// bottom), and coaxial cylinders. Each wall turns a particle (centre, radius)
// into a contact: inward normal, overlap, wall velocity at the contact point.
// The engine loops over walls without knowing it is a shear cell.
#include <cmath>
#include <vector>

#include "core/vec3.hpp"

namespace shz {

struct WallTouch {
  Vec3 n;             // unit normal from the wall into the particle
  double xi = 0;      // overlap; <= 0 means no contact
  Vec3 point;         // contact point on the wall
  Vec3 v_wall;        // wall velocity at the contact point
};

inline Vec3 rigid_rotation_velocity(double omega, const Vec3& p) { return {-omega * p.y, omega * p.x, 0.0}; }

// Plane z = z0, material above it. Points with cylindrical radius < split_radius
// move with omega_inner about the z axis, the others with omega_outer.
struct FloorPlane {
  double z0 = 0;
  double split_radius = 0;
  double omega_inner = 0, omega_outer = 0;

  WallTouch touch(const Vec3& x, double R) const {
    WallTouch t;
    t.xi = R - (x.z - z0);
    if (t.xi <= 0) return t;
    t.n = {0, 0, 1};
    t.point = {x.x, x.y, z0};
    const double r2 = x.x * x.x + x.y * x.y;
    const double om = r2 < split_radius * split_radius ? omega_inner : omega_outer;
    t.v_wall = rigid_rotation_velocity(om, t.point);
    return t;
  }
};

// Cylinder of the given radius around the z axis. `contain_inside` = true for an
// outer wall (particles live at r < radius), false for an inner core (r > radius).
struct AxialCylinder {
  double radius = 0;
  bool contain_inside = true;
  double omega = 0;

  WallTouch touch(const Vec3& x, double R) const {
    WallTouch t;
    const double r = std::sqrt(x.x * x.x + x.y * x.y);
    t.xi = contain_inside ? r + R - radius : radius + R - r;
    if (t.xi <= 0 || r == 0) { if (t.xi > 0) t.xi = 0; return t; }
    const Vec3 er{x.x / r, x.y / r, 0};
    t.n = contain_inside ? -er : er;
    t.point = Vec3{er.x * radius, er.y * radius, x.z};
    t.v_wall = rigid_rotation_velocity(omega, t.point);
    return t;
  }
};

// Maximum number of walls a particle can keep tangential history with.
inline constexpr int kMaxWalls = 4;

// Walls are numbered floors first, then cylinders.
struct WallSet {
  std::vector<FloorPlane> floors;
  std::vector<AxialCylinder> cylinders;
  int count() const { return static_cast<int>(floors.size() + cylinders.size()); }
  WallTouch touch(int wi, const Vec3& x, double R) const {
    const int nf = static_cast<int>(floors.size());
    return wi < nf ? floors[wi].touch(x, R) : cylinders[wi - nf].touch(x, R);
  }
  // Whether wall wi moves at the point (of its surface): a floor by the
  // part the point is in, a cylinder as a whole.
  bool moves_at(int wi, const Vec3& point) const {
    const int nf = static_cast<int>(floors.size());
    if (wi < nf) {
      const FloorPlane& fl = floors[wi];
      const double r2 = point.x * point.x + point.y * point.y;
      return (r2 < fl.split_radius * fl.split_radius ? fl.omega_inner : fl.omega_outer) != 0.0;
    }
    return cylinders[wi - nf].omega != 0.0;
  }
};

}  // namespace shz
