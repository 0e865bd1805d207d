// `shearzone contact`: a head-on collision of two spheres through the
// engine's own contact law, beside the closed-form theory (SPEC §8a).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli/commands.hpp"
#include "contact/head_on_collision.hpp"
#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"
#include "io/config_loader.hpp"
#include "setup/sample.hpp"

namespace shz::cli {

namespace {
struct ContactOptions {
  std::string config;
  std::string species = "B,B";
  double speed = 0.0248;
  double target_e = -1;
  std::vector<std::string> sets;
  bool json = false;
};

int species_index(const std::string& n) {
  if (n == "A") return 0;
  if (n == "B") return 1;
  throw std::invalid_argument("--species: unknown species '" + n + "' (expected A or B)");
}

int run_contact(const ContactOptions& o) {
  if (!(o.speed > 0) || !std::isfinite(o.speed))
    throw std::invalid_argument("--speed must be a positive number of m/s (got " + std::to_string(o.speed) + ")");
  if (o.target_e != -1 && !(o.target_e > 0 && o.target_e <= 1))
    throw std::invalid_argument("--target-e must be in (0, 1] (got " + std::to_string(o.target_e) + ")");
  const SimConfig c = config_or_quick_preset(o.config, o.sets);
  const auto comma = o.species.find(',');
  if (comma == std::string::npos) throw std::invalid_argument("--species takes two names, e.g. A,B (got '" + o.species + "')");
  const auto sp = apply_material_case(c.species, c.sample.material_case);
  const Species& a = sp[species_index(o.species.substr(0, comma))];
  const Species& b = sp[species_index(o.species.substr(comma + 1))];
  const double Ra = 0.5 * a.diameter, Rb = 0.5 * b.diameter;
  const double ma = a.density * kPi / 6 * std::pow(a.diameter, 3), mb = b.density * kPi / 6 * std::pow(b.diameter, 3);
  const double m_eff = ma * mb / (ma + mb), R_star = effective_radius(Ra, Rb);
  const double E_star = effective_modulus(a.material, b.material);
  const double rho = hertz_rho(E_star, R_star);
  double A_n = c.contact.A_n;
  if (o.target_e > 0) A_n = A_n_for_restitution(o.target_e, rho, m_eff, o.speed);
  const PairParams pp = make_pair_params(a.material, b.material, A_n);
  const CollisionResult r = simulate_head_on_species(a, b, pp, o.speed);
  const double e_th = pade_restitution(A_n, rho, m_eff, o.speed);
  const double tc_th = hertz_contact_time(m_eff, E_star, R_star, o.speed);
  const double xi_th = hertz_max_overlap(m_eff, E_star, R_star, o.speed);
  if (o.json) {
    nlohmann::json j = {{"species", o.species}, {"speed", o.speed}, {"A_n", A_n},
                        {"e", r.e}, {"contact_time", r.contact_time}, {"max_overlap", r.max_overlap},
                        {"theory", {{"e_pade", e_th}, {"contact_time_hertz_elastic", tc_th},
                                    {"max_overlap_hertz_elastic", xi_th}}}};
    if (o.target_e > 0) j["target_e"] = o.target_e;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << std::setprecision(6);
  std::cout << "head-on collision " << o.species << " at " << o.speed << " m/s, A_n = " << A_n << " s\n";
  if (o.target_e > 0) std::cout << "  A_n for target e = " << o.target_e << ": " << A_n << " s\n";
  std::cout << "                 measured        theory\n";
  std::cout << "  e            " << std::setw(12) << r.e << "  " << std::setw(12) << e_th << "  (Mueller-Poeschel Pade)\n";
  std::cout << "  contact_time " << std::setw(12) << r.contact_time << "  " << std::setw(12) << tc_th
            << "  s (elastic Hertz)\n";
  std::cout << "  max_overlap  " << std::setw(12) << r.max_overlap << "  " << std::setw(12) << xi_th
            << "  m (elastic Hertz)\n";
  return 0;
}
}  // namespace

void add_contact_command(CLI::App& app, CommandRegistry& reg) {
  auto o = std::make_shared<ContactOptions>();
  CLI::App* c = app.add_subcommand("contact", "head-on collision through the contact law vs theory");
  c->add_option("config", o->config, "config file for the species (default: the quick preset)");
  c->add_option("--species", o->species, "two species, e.g. A,B")->capture_default_str();
  c->add_option("--speed", o->speed, "impact speed [m/s]")->capture_default_str();
  c->add_option("--target-e", o->target_e, "print the A_n giving this restitution at this speed");
  c->add_option("--set", o->sets, "override a config key");
  c->add_flag("--json", o->json, "machine-readable output");
  c->callback([o, &reg]() { reg.action = [o]() { return run_contact(*o); }; });
}

}  // namespace shz::cli
