// `shearzone contact`: a head-on collision of two spheres through the
// engine's own contact law, beside the closed-form theory (SPEC §8a).
#include <iomanip>
#include <iostream>
#include <memory>

#include "cli/commands.hpp"
#include "io/config_loader.hpp"
#include "run/contact_collision.hpp"

namespace shz::cli {

namespace {
struct ContactOptions {
  std::string config;
  run::ContactRequest request;
  std::vector<std::string> sets;
  bool json = false;
};

int run_contact(const ContactOptions& o) {
  const run::ContactRequest& q = o.request;
  const run::ContactReport r = run::head_on_contact(config_or_quick_preset(o.config, o.sets), q);
  if (o.json) {
    std::cout << run::contact_json(r).dump(2) << "\n";
    return 0;
  }
  std::cout << std::setprecision(6);
  std::cout << "head-on collision " << q.species << " at " << q.speed << " m/s, A_n = " << r.A_n << " s\n";
  if (q.target_e > 0) std::cout << "  A_n for target e = " << q.target_e << ": " << r.A_n << " s\n";
  std::cout << "                 measured        theory\n";
  std::cout << "  e            " << std::setw(12) << r.measured.e << "  " << std::setw(12) << r.e_pade
            << "  (Mueller-Poeschel Pade)\n";
  std::cout << "  contact_time " << std::setw(12) << r.measured.contact_time << "  " << std::setw(12)
            << r.contact_time_hertz << "  s (elastic Hertz)\n";
  std::cout << "  max_overlap  " << std::setw(12) << r.measured.max_overlap << "  " << std::setw(12)
            << r.max_overlap_hertz << "  m (elastic Hertz)\n";
  return 0;
}
}  // namespace

void add_contact_command(CLI::App& app, CommandRegistry& reg) {
  auto o = std::make_shared<ContactOptions>();
  CLI::App* c = app.add_subcommand("contact", "head-on collision through the contact law vs theory");
  c->add_option("config", o->config, "config file for the species (default: the quick preset)");
  c->add_option("--species", o->request.species, "two species, e.g. A,B")->capture_default_str();
  c->add_option("--speed", o->request.speed, "impact speed [m/s]")->capture_default_str();
  c->add_option("--target-e", o->request.target_e, "print the A_n giving this restitution at this speed");
  c->add_option("--set", o->sets, "override a config key");
  c->add_flag("--json", o->json, "machine-readable output");
  c->callback([o, &reg]() { reg.action = [o]() { return run_contact(*o); }; });
}

}  // namespace shz::cli
