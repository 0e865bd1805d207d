// `shearzone info`: what a config will cost before running it; `shearzone
// info DIR`: where the run in DIR stands.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli/commands.hpp"
#include "contact/restitution_theory.hpp"
#include "core/constants.hpp"
#include "io/config_loader.hpp"
#include "io/json_io.hpp"
#include "io/progress.hpp"
#include "io/run_directory.hpp"
#include "run/calibration.hpp"
#include "run/checkpoints.hpp"
#include "run/model.hpp"

namespace shz::cli {

namespace {
struct InfoOptions {
  std::string config;
  std::vector<std::string> sets;
  int threads = 0;
  bool json = false;
  bool no_calibration = false;
};

// What to do next, for each state of io::RunStatus.
std::string next_step(const std::string& state, const std::string& dir, bool has_checkpoint) {
  if (state == "interrupted" || state == "failed" || state == "died")
    return has_checkpoint ? "shearzone resume " + dir
                          : "no checkpoint to resume from: start again with shearzone run CONFIG --out " + dir + " --force";
  if (state == "not started") return "shearzone run CONFIG --out " + dir;
  return "";
}

int run_dir_info(const InfoOptions& o) {
  namespace fs = std::filesystem;
  const io::RunStatus st = io::RunDirectory::status(o.config);
  const io::RunDirectory dir = io::RunDirectory::open(o.config);
  nlohmann::json res = nlohmann::json::object();
  if (dir.exists("results.json")) {
    try {
      res = io::read_json(dir.path("results.json"));
    } catch (const std::exception&) {  // st.message says why
    }
  }
  const std::vector<fs::path> ckpts = run::checkpoint_files(dir.dir());
  const std::string newest = ckpts.empty() ? "" : "checkpoints/" + ckpts.back().filename().string();
  const std::string digest = res.is_object() ? res.value("final_state_digest", std::string()) : std::string();
  const std::string next = next_step(st.state, o.config, !newest.empty());
  if (o.json) {
    nlohmann::json j = {{"dir", o.config},
                        {"state", st.state},
                        {"status", st.recorded.empty() ? nlohmann::json() : nlohmann::json(st.recorded)},
                        {"status_message", st.message},
                        {"newest_checkpoint", newest},
                        {"final_state_digest", digest},
                        {"next", next}};
    if (st.lock.state == io::LockProbe::Held)
      j["locked_by"] = {{"pid", st.lock.holder.pid},
                        {"host", st.lock.holder.host},
                        {"command", st.lock.holder.command},
                        {"since", st.lock.holder.since}};
    else
      j["locked_by"] = nullptr;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << "run directory: " << o.config << "\n";
  std::cout << "state: " << st.state;
  if (st.state == "running") std::cout << " (" << st.lock.holder.describe() << ")";
  else if (st.state == "died")
    std::cout << " (no process holds it, yet it recorded no end: killed, crashed, or it could not write results.json)";
  else if (st.state == "unknown") std::cout << " (cannot tell whether a process holds it: " << st.lock.why << ")";
  std::cout << "\n";
  std::cout << "recorded status: " << (st.recorded.empty() ? "(none yet)" : st.recorded);
  if (!st.message.empty()) std::cout << ": " << st.message;
  std::cout << "\n";
  if (!newest.empty()) std::cout << "newest checkpoint: " << newest << "\n";
  if (!digest.empty()) std::cout << "final_state_digest: " << digest << "\n";
  if (!next.empty()) std::cout << "next: " << next << "\n";
  return 0;
}

int run_info(const InfoOptions& o) {
  if (!o.config.empty() && std::filesystem::is_directory(o.config)) return run_dir_info(o);
  const SimConfig c = config_or_quick_preset(o.config, o.sets);
  const run::Model m = run::build_model(c);
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const int threads = omp_get_max_threads();
  const Species& B = m.species[1];
  const double RB = 0.5 * B.diameter, mB = B.density * kPi / 6 * std::pow(B.diameter, 3);
  const double E_BB = effective_modulus(B.material, B.material);
  const double v_split = std::abs(m.omega) * c.cell.split_radius;
  const double tc_slow = hertz_contact_time(0.5 * mB, E_BB, 0.5 * RB, v_split);
  const double tc_fast = hertz_contact_time(0.5 * mB, E_BB, 0.5 * RB, 1.0);
  const double settle_t = run::estimate_settle_time(m);
  const long settle_steps = std::lround(settle_t / m.dt);
  const long shear_steps = m.shear_steps();
  const double ps = static_cast<double>(m.counts.total()) * (settle_steps + shear_steps);
  run::Calibration cal;
  if (!o.no_calibration) cal = run::calibrate(m);
  const double wall = cal.particle_steps_per_second > 0 ? ps / cal.particle_steps_per_second : 0;
  const double mem = cal.bytes_per_particle * m.counts.total();
  if (o.json) {
    nlohmann::json j = {
        {"source", c.source},
        {"particles", {{"A", m.counts.A}, {"B", m.counts.B}, {"total", m.counts.total()}}},
        {"dt", m.dt},
        {"rayleigh_time", {{"A", m.rayleigh_A}, {"B", m.rayleigh_B}}},
        {"contact_time_BB", {{"at_split_speed", tc_slow}, {"at_1_m_s", tc_fast}}},
        {"cell", {{"wedge_angle", c.cell.wedge_angle_deg}, {"inner_radius", m.cell.inner_radius}, {"area_fraction", m.cell.area_fraction()}}},
        {"settle_steps_estimate", settle_steps},
        {"shear_steps", shear_steps},
        {"particle_steps", ps},
        {"threads", threads},
        {"calibration", {{"particle_steps_per_second", cal.particle_steps_per_second}, {"bytes_per_particle", cal.bytes_per_particle}, {"particles", cal.particles}}},
        {"memory_bytes_estimate", mem},
        {"wall_seconds_estimate", wall}};
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::cout << std::setprecision(4);
  std::cout << "config: " << c.source << "\n";
  std::cout << "cell: R_o = " << c.cell.outer_radius * 1e3 << " mm, R_s = " << c.cell.split_radius * 1e3
            << " mm, wedge " << c.cell.wedge_angle_deg << " deg, r_in = " << m.cell.inner_radius * 1e3
            << " mm, omega = " << m.omega << " rad/s\n";
  std::cout << "particles: A " << m.counts.A << ", B " << m.counts.B << ", total " << m.counts.total()
            << " (X = " << c.sample.X << ", case " << material_case_name(c.sample.material_case) << ")\n";
  std::cout << "Rayleigh time: A " << m.rayleigh_A << " s, B " << m.rayleigh_B << " s\n";
  std::cout << "Hertz contact time B-B: " << tc_slow << " s at omega_o R_s = " << v_split << " m/s, " << tc_fast
            << " s at 1 m/s\n";
  std::cout << "dt = " << m.dt << " s (" << (c.run.dt > 0 ? "run.dt" : "run.dt_fraction x Rayleigh time of the stiffest species present") << ")\n";
  std::cout << "steps: settle ~" << settle_steps << " (estimate), shear " << shear_steps << " (lambda_end = "
            << c.run.lambda_end << ")\n";
  std::cout << "particle-steps: " << ps << "\n";
  if (!o.no_calibration) {
    std::cout << "this machine: " << cal.particle_steps_per_second << " particle-steps/s on " << threads
              << " threads (calibration, " << cal.particles << " particles, a pair-list rebuild every " << cal.steps_per_rebuild << " steps)\n";
    std::cout << "memory: ~" << mem / 1048576.0 << " MiB (" << cal.bytes_per_particle << " bytes/particle)\n";
    std::cout << "wall-time estimate: " << io::format_duration(wall) << "\n";
  }
  return 0;
}
}  // namespace

void add_info_command(CLI::App& app, CommandRegistry& reg) {
  auto o = std::make_shared<InfoOptions>();
  CLI::App* c = app.add_subcommand("info", "counts, time step, cost and wall-time estimate of a config; "
                                           "or the state of a run directory");
  c->add_option("config", o->config, "TOML config (default: the quick preset), or a run directory");
  c->add_option("--set", o->sets, "override a config key");
  c->add_option("--threads,-t", o->threads, "threads for the calibration");
  c->add_flag("--json", o->json, "machine-readable output");
  c->add_flag("--no-calibration", o->no_calibration, "skip the timing run");
  c->callback([o, &reg]() { reg.action = [o]() { return run_info(*o); }; });
}

}  // namespace shz::cli
