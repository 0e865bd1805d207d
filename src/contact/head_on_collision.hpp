#pragma once
// A numerical head-on collision of two spheres driven by the engine's own
// contact law (sphere_contact): the bridge between the closed forms of
// restitution_theory.hpp and what the engine actually does, for tests, docs and
// the `contact` command.
#include "contact/material.hpp"
#include "contact/pair_params.hpp"

namespace shz {

struct CollisionResult {
  double e = 0;             // -(relative normal velocity after) / (before)
  double contact_time = 0;  // first touch to separation (xi > 0), interpolated within the step
  double max_overlap = 0;   // largest xi seen at a step
  long steps = 0;           // steps integrated, including the short free flight before touch
};

// Steps per elastic Hertz contact time used when dt is chosen automatically:
// keeps the O(dt) error of the half-step damping velocity below 1e-4 in e.
inline constexpr double kHeadOnStepsPerContact = 2000.0;

// Spheres of radii R1, R2 and masses m1, m2 approach along x with relative
// speed v_impact > 0 and collide; velocity Verlet with step dt.
// dt <= 0 picks hertz_contact_time / kHeadOnStepsPerContact.
CollisionResult simulate_head_on(double R1, double m1, double R2, double m2, const PairParams& pp,
                                 double v_impact, double dt);

// Same for two species at their mean diameters, m = density (pi/6) d^3.
CollisionResult simulate_head_on_species(const Species& a, const Species& b, const PairParams& pp, double v,
                                         double dt = 0);

}  // namespace shz
