#include "run/contact_collision.hpp"

#include <cmath>
#include <stdexcept>

#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"
#include "setup/sample.hpp"

namespace shz::run {

namespace {
int species_index(const std::string& n) {
  if (n == "A") return 0;
  if (n == "B") return 1;
  throw std::invalid_argument("--species: unknown species '" + n + "' (expected A or B)");
}
}  // namespace

ContactReport head_on_contact(const SimConfig& c, const ContactRequest& o) {
  if (!(o.speed > 0) || !std::isfinite(o.speed))
    throw std::invalid_argument("--speed must be a positive number of m/s (got " + std::to_string(o.speed) + ")");
  if (o.target_e != -1 && !(o.target_e > 0 && o.target_e <= 1))
    throw std::invalid_argument("--target-e must be in (0, 1] (got " + std::to_string(o.target_e) + ")");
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
  ContactReport r;
  r.request = o;
  r.A_n = c.contact.A_n;
  if (o.target_e > 0) r.A_n = A_n_for_restitution(o.target_e, rho, m_eff, o.speed);
  const PairParams pp = make_pair_params(a.material, b.material, r.A_n);
  r.measured = simulate_head_on_species(a, b, pp, o.speed);
  r.e_pade = pade_restitution(r.A_n, rho, m_eff, o.speed);
  r.contact_time_hertz = hertz_contact_time(m_eff, E_star, R_star, o.speed);
  r.max_overlap_hertz = hertz_max_overlap(m_eff, E_star, R_star, o.speed);
  return r;
}

nlohmann::json contact_json(const ContactReport& r) {
  nlohmann::json j = {{"species", r.request.species}, {"speed", r.request.speed}, {"A_n", r.A_n},
                      {"e", r.measured.e}, {"contact_time", r.measured.contact_time},
                      {"max_overlap", r.measured.max_overlap},
                      {"theory", {{"e_pade", r.e_pade}, {"contact_time_hertz_elastic", r.contact_time_hertz},
                                  {"max_overlap_hertz_elastic", r.max_overlap_hertz}}}};
  if (r.request.target_e > 0) j["target_e"] = r.request.target_e;
  return j;
}

}  // namespace shz::run
