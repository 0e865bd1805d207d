#include "facade.hpp"

#include <omp.h>

#include "cli/commands.hpp"
#include "run/contact_collision.hpp"
#include "run/simulation.hpp"

namespace shz::py {

SimConfig load_config(const std::string& path, const std::vector<std::string>& sets) {
  return cli::config_or_quick_preset(path, sets);
}

int run_config(const std::string& path, const std::vector<std::string>& sets, const std::string& out,
               int threads, bool force, bool quiet) {
  return run::run_simulation(load_config(path, sets), run::RunRequest{out, threads, force, quiet});
}

int resume_run(const std::string& dir, const std::vector<std::string>& sets, int threads, bool quiet) {
  return run::resume_simulation(dir, sets, run::RunRequest{dir, threads, false, quiet});
}

std::string contact_json(const std::string& path, const std::vector<std::string>& sets, const std::string& species,
                         double speed, double target_e) {
  const run::ContactReport r = run::head_on_contact(load_config(path, sets), run::ContactRequest{species, speed, target_e});
  return run::contact_json(r).dump(2);
}

Cell::Cell(const SimConfig& config, int threads) : m_(run::build_model(config)) {
  // As run_simulation: the request's threads, else run.threads, else OpenMP's default.
  if (threads > 0) omp_set_num_threads(threads);
  else if (config.run.threads > 0) omp_set_num_threads(config.run.threads);
  threads_ = omp_get_max_threads();
  bed_ = run::prepare_bed(m_);
  e_ = std::make_unique<Engine>(run::make_engine(m_));
  e_->restore(bed_.state);
  bed_.state = {};
  omega_ = m_.omega;
  start_step_ = e_->steps();
  layout_ = layout();
  ids_ = e_->particles().id;
}

void Cell::run(long n) {
  if (n <= 0) return;
  omp_set_num_threads(threads_);
  e_->run(n);
  angle_ += omega_ * m_.dt * static_cast<double>(n);
  std::vector<const void*> now = layout();
  const std::vector<std::int64_t>& ids = e_->particles().id;
  if (now != layout_ || ids != ids_) {
    layout_ = std::move(now);
    ids_ = ids;
    ++layout_version_;
  }
}

void Cell::set_disk_omega(double omega) {
  m_.cell.set_disk_omega(*e_, omega);
  omega_ = omega;
}

std::vector<const void*> Cell::layout() const {
  const Particles& p = e_->particles();
  return {p.id.data(), p.species.data(), p.motion.data(),
          p.radius.data(), p.mass.data(), p.x.data(), p.v.data(), p.w.data(), p.f.data(), p.t.data()};
}

}  // namespace shz::py
