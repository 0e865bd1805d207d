#pragma once
// The head-on collision behind `shearzone contact` and the Python package's
// shearzone.contact(): two species of a config collide through the engine's
// contact law, beside the closed-form theory (SPEC §8a); optionally the A_n
// that gives a target restitution at that speed.
#include <nlohmann/json.hpp>
#include <string>

#include "contact/head_on_collision.hpp"
#include "io/sim_config.hpp"

namespace shz::run {

struct ContactRequest {
  std::string species = "B,B";  // two names, A or B, comma-separated
  double speed = 0.0248;        // impact speed [m/s]
  double target_e = -1;         // in (0, 1]: solve A_n for it; -1: the config's A_n
};

struct ContactReport {
  ContactRequest request;
  double A_n = 0;                 // [s] used
  CollisionResult measured;
  double e_pade = 0;              // Mueller-Poeschel Pade restitution
  double contact_time_hertz = 0;  // elastic Hertz [s]
  double max_overlap_hertz = 0;   // elastic Hertz [m]
};

// Throws std::invalid_argument (one-line reason) for a bad request.
ContactReport head_on_contact(const SimConfig& c, const ContactRequest& r);

// The report as `shearzone contact --json` prints it.
nlohmann::json contact_json(const ContactReport& r);

}  // namespace shz::run
