#include "run/simulation.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "io/bundle_h5.hpp"
#include "io/config_loader.hpp"
#include "io/process_clock.hpp"
#include "io/progress.hpp"
#include "io/run_directory.hpp"
#include "io/signal_guard.hpp"
#include "io/source_version.hpp"
#include "parallel/communicator.hpp"
#include "parallel/rank_traffic.hpp"
#include "parallel/sector_domain.hpp"
#include "run/bed_preparation.hpp"
#include "run/calibration.hpp"
#include "run/checkpoints.hpp"
#include "run/model.hpp"
#include "run/run_outputs.hpp"
#include "run/snapshot_builder.hpp"

namespace shz::run {

namespace fs = std::filesystem;

const std::vector<std::string>& resume_safe_keys() {
  static const std::vector<std::string> k = {"run.lambda_end", "run.threads", "checkpoint.interval_s",
                                             "checkpoint.keep"};
  return k;
}

namespace {

enum Phase : int { kSettle = 0, kShear = 1, kDone = 2 };

constexpr long kMaxChunk = 200;                // steps between polls of signals and clocks

// What the driver must remember besides the engine (checkpointed).
struct DriverState {
  int phase = kSettle;
  long shear_start_step = -1;
  double filling_height = 0;
  long glued_rotating = 0, glued_still = 0;
  double settle_time = 0;
  double wall_seconds = 0;        // all sessions, all phases
  double shear_wall_seconds = 0;  // all sessions, shear phase only
  long checkpoint_seq = 0;
  std::string config_hash;
  std::string config_toml;  // the resolved config (empty in checkpoints of older builds)

  void save(DataBundle& b) const {
    b.i64["driver/ints"] = {phase, shear_start_step, glued_rotating, glued_still, checkpoint_seq};
    b.f64["driver/doubles"] = {filling_height, settle_time, wall_seconds, shear_wall_seconds};
    b.attrs["config_hash"] = config_hash;
    b.attrs["config"] = config_toml;
    b.attrs["source_version"] = io::source_version();  // the build that wrote it
  }
  void load(const DataBundle& b) {
    const auto& i = b.ints("driver/ints");
    const auto& d = b.doubles("driver/doubles");
    if (i.size() < 5 || d.size() < 4) throw std::runtime_error("checkpoint: driver state incomplete");
    phase = static_cast<int>(i[0]);
    shear_start_step = i[1];
    glued_rotating = i[2];
    glued_still = i[3];
    checkpoint_seq = i[4];
    filling_height = d[0];
    settle_time = d[1];
    wall_seconds = d[2];
    shear_wall_seconds = d[3];
    config_hash = b.attr("config_hash");
    const auto c = b.attrs.find("config");
    config_toml = c == b.attrs.end() ? "" : c->second;
  }
};

class Driver {
 public:
  Driver(Model model, io::RunDirectory dir, const RunRequest& req)
      : m_(std::move(model)), dir_(std::move(dir)), req_(req), out_(m_, dir_), writer_(parallel::is_root()) {}

  void start_fresh() {
    double column_height = 0;
    engine_ = std::make_unique<Engine>(start_settling(m_, &column_height));
    attach_ranks();
    st_.config_hash = state_hash(m_.config, SavedState::Checkpoint);
    st_.config_toml = io::resolved_config_toml(m_.config);
    if (writer_) out_.start(false, 0.0);
    std::ostringstream os;
    os << "inserted " << m_.counts.A << " A + " << m_.counts.B << " B particles in a column of "
       << column_height * 1e3 << " mm; dt = " << m_.dt << " s";
    log(os.str());
  }

  // A checkpoint resumes under the configuration it was written with. Its
  // stored config is re-read with today's schema and compared key by key,
  // so keys added since (at their defaults on both sides) do not refuse it;
  // a checkpoint of an older build without one is checked by its hash.
  void check_checkpoint_config(const DriverState& s) const {
    if (s.config_hash == state_hash(m_.config, SavedState::Checkpoint)) return;
    const std::string refuse = "checkpoint was written under a different configuration";
    if (s.config_toml.empty()) throw std::runtime_error(refuse);
    const std::string why =
        stored_config_mismatch(s.config_toml, "the checkpoint's config", m_.config, SavedState::Checkpoint);
    if (!why.empty()) throw std::runtime_error(refuse + why);
  }

  // Loads the newest readable checkpoint; returns false if none.
  bool start_from_checkpoint() {
    auto list = checkpoint_files(dir_.dir());
    for (auto it = list.rbegin(); it != list.rend(); ++it) {
      try {
        DataBundle b = io::read_bundle_h5(*it);
        DriverState s;
        s.load(b);
        check_checkpoint_config(s);
        Engine e = make_engine(m_);
        e.restore(b);
        engine_ = std::make_unique<Engine>(std::move(e));
        attach_ranks();
        st_ = s;
        // Equal key by key: later checkpoints carry this build's config.
        st_.config_hash = state_hash(m_.config, SavedState::Checkpoint);
        st_.config_toml = io::resolved_config_toml(m_.config);
        // A finished run resumed with a larger run.lambda_end shears on.
        if (st_.phase == kDone && engine_->steps() - st_.shear_start_step < m_.shear_steps()) st_.phase = kShear;
        if (writer_) out_.restore(b);
        log("resuming from " + it->string() + " at step " + std::to_string(engine_->steps()));
        const auto src = b.attrs.find("source_version");
        const std::string by = src == b.attrs.end() ? io::kUnrecordedSource : src->second;
        if (by != io::source_version())
          warn("checkpoint " + it->string() + " was written by " + io::source_phrase(by) + "; this build is source " +
               io::source_version() + ": the resumed run is bit-identical to an uninterrupted one only under the same code");
        if (writer_) out_.start(true, engine_->time());
        return true;
      } catch (const std::exception& ex) {
        warn("checkpoint " + it->string() + " is unusable (" + ex.what() + "); trying the previous one");
      }
    }
    return false;
  }

  int loop() {
    if (req_.threads > 0) omp_set_num_threads(req_.threads);
    else if (m_.config.run.threads > 0) omp_set_num_threads(m_.config.run.threads);
    threads_ = omp_get_max_threads();
    // First signal: finish the current chunk, checkpoint, exit. Second: now.
    const io::SignalGuard guard(kExitInterrupted);
    session_start_ = io::wall_seconds_now();
    last_checkpoint_ = session_start_;
    const long n_check = settle_check_steps(m_);
    const double settle_snap = m_.config.output.settle_snapshot_interval;
    const long n_settle_snap = settle_snap > 0 ? std::max(1L, std::lround(settle_snap / m_.dt)) : 0;
    const long n_ts = std::max(1L, m_.steps_for_lambda(m_.config.output.timeseries_interval));
    const double snap = m_.config.output.snapshot_interval;
    const long n_snap = snap > 0 ? std::max(1L, m_.steps_for_lambda(snap)) : 0;
    std::unique_ptr<io::Progress> progress;
    auto make_progress = [&]() {
      const bool tty = !req_.quiet && isatty(fileno(stderr));
      if (!writer_) return;  // rank 0 alone reports
      auto sink = [this](const std::string& s) { dir_.log(s); };
      if (st_.phase == kSettle)
        progress = std::make_unique<io::Progress>("settle", m_.config.prepare.settle_max_time, tty, sink);
      else
        progress = std::make_unique<io::Progress>("shear", m_.config.run.lambda_end, tty, sink);
    };
    make_progress();
    if (engine_->steps() == 0 && writer_) out_.timeseries_row(*engine_, 0.0);

    while (st_.phase != kDone) {
      const long phase_start = st_.phase == kSettle ? 0 : st_.shear_start_step;
      const long ps = engine_->steps() - phase_start;
      long chunk = kMaxChunk;
      auto until = [&](long period) { if (period > 0) chunk = std::min(chunk, period - ps % period); };
      if (st_.phase == kSettle) {
        until(n_check);
        until(n_settle_snap);
      } else {
        until(n_ts);
        until(n_snap);
        chunk = std::min(chunk, m_.shear_steps() - ps);
        if (writer_) chunk = std::min(chunk, out_.steps_to_next_sample(ps));
      }
      chunk = parallel::root_value(chunk);  // the samples' schedule lives on rank 0
      const double t0 = io::wall_seconds_now();
      if (chunk > 0) engine_->run_distributed(chunk);
      const double t1 = io::wall_seconds_now();
      if (st_.phase == kShear) st_.shear_wall_seconds += t1 - t0;
      const long now = engine_->steps() - phase_start;
      // Every rank stops at the same step: a signal to any (mpirun forwards
      // it to all) stops them all; rank 0's clock times the checkpoints.
      const bool interrupted = parallel::any_rank(io::SignalGuard::count() > 0);
      const bool interval_due =
          parallel::root_says(io::wall_seconds_now() - last_checkpoint_ >= m_.config.checkpoint.interval_s);
      const long checkpoints_before = st_.checkpoint_seq;  // one written below (end of settling) resets the interval
      // On ranks the cell stays distributed between chunks; it is gathered
      // only where this step's outputs or checks read it (docs/mpi.md).
      {
        bool read = interrupted || interval_due;
        if (st_.phase == kSettle) {
          read = read || now % n_check == 0 || (n_settle_snap > 0 && now % n_settle_snap == 0);
        } else {
          read = read || now % n_ts == 0 || (n_snap > 0 && now % n_snap == 0) || now >= m_.shear_steps() ||
                 parallel::root_says(writer_ && out_.wants_sample(lambda_at(now)));
        }
        if (read) engine_->collect(Engine::Collect::Root);
      }

      if (st_.phase == kSettle) {
        if (n_settle_snap > 0 && now % n_settle_snap == 0) snapshot(0.0);
        if (now % n_check == 0) {
          if (!healthy()) return kExitFailure;
          if (writer_) out_.timeseries_row(*engine_, 0.0);
          SettleCheck check = check_settling(*engine_, m_, m_.config.prepare.settle_energy);
          // Rank 0 holds the cell; the other ranks follow its answer.
          check.settled = parallel::root_says(check.settled);
          check.timed_out = parallel::root_says(check.timed_out);
          const double t = engine_->time();
          std::ostringstream ex;
          ex.precision(2);
          ex << "KE/(m g d) " << std::scientific << check.measure;
          if (progress) progress->update(t, ex.str());
          if (check.settled) {
            if (progress) progress->finish();
            finish_settling(t);
            make_progress();
          } else if (check.timed_out) {
            if (progress) progress->finish();
            std::ostringstream os;
            os << "settling did not reach prepare.settle_energy = " << m_.config.prepare.settle_energy
               << " within prepare.settle_max_time = " << m_.config.prepare.settle_max_time
               << " s (KE/(m g d) = " << check.measure << "); raise prepare.settle_max_time";
            return fail(os.str());
          }
        }
      } else {
        const double lambda = lambda_at(now);
        if (writer_) out_.maybe_sample(*engine_, now, lambda);
        if (now % n_ts == 0) {
          if (!healthy()) return kExitFailure;
          if (writer_) out_.timeseries_row(*engine_, lambda);
          if (progress) progress->update(lambda);
        }
        if (n_snap > 0 && now % n_snap == 0) snapshot(lambda);
        if (now >= m_.shear_steps()) {
          if (progress) progress->finish();
          st_.phase = kDone;
          checkpoint("end of shearing");
          finish_run();
          return kExitOk;
        }
      }
      if (interrupted) {
        if (progress) progress->finish("interrupted");
        checkpoint("interrupted");
        if (writer_) {
          dir_.record_status("interrupted", "interrupted by a signal at step " + std::to_string(engine_->steps()) +
                                                "; resume with: shearzone resume " + dir_.dir());
          std::cerr << "shearzone: interrupted at step " << engine_->steps() << "; checkpoint written. Resume with: "
                    << "shearzone resume " << dir_.dir() << "\n";
        }
        log("interrupted by signal; resume with: shearzone resume " + dir_.dir());
        return kExitInterrupted;
      }
      if (interval_due && st_.checkpoint_seq == checkpoints_before) checkpoint("interval");
    }
    finish_run();
    return kExitOk;
  }

 private:
  double lambda_at(long shear_step) const { return std::abs(m_.omega) * m_.dt * static_cast<double>(shear_step); }
  // With several ranks, every rank runs the driver and takes the same
  // decisions; between chunks each holds its part of the cell, rank 0 the
  // whole where the outputs read it (Engine::collect); rank 0 alone writes
  // and prints (docs/mpi.md).
  void attach_ranks() {
    if (parallel::size() == 1) return;
    ranks_ = std::make_shared<parallel::SectorDomain>(engine_->wedge());
    engine_->set_rank_domain(ranks_);
  }
  // The ranks' traffic of this session per step, mean and largest over the
  // ranks (collective: every rank calls it), for the log (docs/mpi.md).
  std::string rank_traffic() {
    if (!ranks_) return "";
    std::ostringstream os;
    os.precision(4);
    os << parallel::TrafficSummary::over_ranks(parallel::TrafficCounters::of(*ranks_)).describe() << " (of "
       << engine_->particles().size() << " particles)";
    // The regions (parallel/rank_regions.hpp): every rank holds the same.
    long lo = 0, hi = 0;
    if (!ranks_->counts().empty()) {
      lo = *std::min_element(ranks_->counts().begin(), ranks_->counts().end());
      hi = *std::max_element(ranks_->counts().begin(), ranks_->counts().end());
    }
    os << "; regions: " << ranks_->regions().describe() << ", owned per rank " << lo << " to " << hi << ", "
       << "rebalances " << ranks_->rebalances() << " (threshold " << ranks_->rebalance_at()
       << ", largest imbalance " << ranks_->worst_imbalance() << ")";
    return os.str();
  }
  // A VTU snapshot: rank 0 writes it whole, or, for a large cell on several
  // ranks (output.vtu_pieces_from), every rank writes its piece and rank 0
  // then the .pvtu that lists them (docs/mpi.md). Collective on ranks.
  void snapshot(double lambda) {
    const int ranks = parallel::size();
    // The cell's count: rank 0 holds the whole cell here, the others their part.
    const long n = parallel::root_value(static_cast<long>(engine_->particles().size()));
    if (ranks == 1 || n < m_.config.output.vtu_pieces_from) {
      if (writer_) out_.snapshot(*engine_, lambda);
      return;
    }
    engine_->collect(Engine::Collect::All);  // every rank writes its slice
    const auto index = static_cast<std::size_t>(parallel::root_value(writer_ ? static_cast<long>(out_.next_snapshot_index()) : 0L));
    out_.snapshot_piece(*engine_, lambda, index, parallel::rank(), ranks);
    parallel::barrier();  // every piece is on disk (a rank that failed has ended the run)
    if (writer_) out_.add_pieced_snapshot(*engine_, index, ranks);
  }
  void log(const std::string& s) {
    if (writer_) dir_.log(s);
  }
  void warn(const std::string& s) {
    if (!writer_) return;
    std::cerr << "shearzone: warning: " << s << "\n";
    dir_.log("warning: " + s);
  }
  int fail(const std::string& s) {
    if (writer_) std::cerr << "shearzone: error: " << s << "\n";
    if (writer_) dir_.try_log("error: " + s);
    last_error_ = s;
    return kExitFailure;
  }

  bool healthy() {
    const double escape_r = m_.config.cell.outer_radius * 1.5;
    const double escape_z = 100.0 * m_.config.cell.outer_radius + 1.0;
    const HealthReport h = engine_->health(m_.config.run.max_overlap, escape_r, escape_z);
    if (parallel::root_says(h.ok)) return true;  // rank 0 holds the cell (collect)
    const std::string path = dir_.path("checkpoints/diagnostic.h5");
    if (writer_) try {
      dir_.ensure_subdir("checkpoints");
      io::write_bundle_h5(path, bundle());
    } catch (const std::exception& e) {
      warn(std::string("could not write the diagnostic checkpoint: ") + e.what());
    }
    fail(h.message + "; diagnostic state in " + path);
    return false;
  }

  void finish_settling(double t) {
    engine_->collect(Engine::Collect::All);  // every rank glues the same floor particles
    st_.settle_time = t;
    const ShearStart g = start_shearing(*engine_, m_);
    st_.filling_height = g.filling_height;
    st_.glued_rotating = g.glued_rotating;
    st_.glued_still = g.glued_still;
    st_.phase = kShear;
    st_.shear_start_step = engine_->steps();
    if (writer_) out_.begin_shear(st_.filling_height);
    std::ostringstream os;
    os << "settled after " << t << " s; filling height H = " << st_.filling_height * 1e3 << " mm; glued "
       << g.glued_rotating << " rotating + " << g.glued_still << " still floor particles";
    log(os.str());
    if (!req_.quiet && writer_) std::cerr << "shearzone: " << os.str() << "\n";
    nlohmann::json prep = prep_results();
    prep["status"] = "running";  // results.json appears here (docs/running.md, "Status")
    prep["status_message"] = "";
    if (writer_) out_.merge_results(prep);
    checkpoint("end of preparation");
  }

  DataBundle bundle() {
    DataBundle b = engine_->save();
    st_.wall_seconds = wall_before_ + (io::wall_seconds_now() - session_start_);
    st_.save(b);
    out_.save(b);
    return b;
  }

  void checkpoint(const std::string& why) {
    ++st_.checkpoint_seq;
    last_checkpoint_ = io::wall_seconds_now();
    if (!writer_) return;  // rank 0 writes the whole cell's state, in the one-process format
    const std::string name = checkpoint_name(engine_->steps());
    dir_.ensure_subdir("checkpoints");
    io::write_bundle_h5(dir_.path(name), bundle());
    auto list = checkpoint_files(dir_.dir());
    const std::size_t keep = static_cast<std::size_t>(std::max(1, m_.config.checkpoint.keep));
    for (std::size_t k = 0; k + keep < list.size(); ++k) fs::remove(list[k]);
    last_checkpoint_ = io::wall_seconds_now();
    log("checkpoint (" + why + ") at step " + std::to_string(engine_->steps()) + ": " + name);
  }

  nlohmann::json prep_results() const {
    nlohmann::json j;
    j["filling_height"] = st_.filling_height;
    j["settle_time"] = st_.settle_time;
    j["particles"] = {{"A", m_.counts.A}, {"B", m_.counts.B}, {"total", m_.counts.total()},
                      {"glued_rotating", st_.glued_rotating}, {"glued_still", st_.glued_still}};
    j["dt"] = m_.dt;
    j["rayleigh_time"] = {{"A", m_.rayleigh_A}, {"B", m_.rayleigh_B}};
    j["cell"] = {{"outer_radius", m_.config.cell.outer_radius}, {"split_radius", m_.config.cell.split_radius},
                 {"inner_radius", m_.cell.inner_radius}, {"wedge_angle", m_.config.cell.wedge_angle_deg},
                 {"omega", m_.omega}};
    j["sample"] = {{"X", m_.config.sample.X}, {"case", material_case_name(m_.config.sample.material_case)},
                   {"seed", m_.config.sample.seed}};
    return j;
  }

  void finish_run() {
    const long shear_steps = engine_->steps() - st_.shear_start_step;
    nlohmann::json j = prep_results();
    j["steps"] = engine_->steps();
    j["shear_steps"] = shear_steps;
    j["lambda_end"] = lambda_at(shear_steps);
    st_.wall_seconds = wall_before_ + (io::wall_seconds_now() - session_start_);
    j["wall_seconds"] = st_.wall_seconds;
    j["shear_wall_seconds"] = st_.shear_wall_seconds;
    j["particle_steps_per_second"] =
        st_.shear_wall_seconds > 0 ? static_cast<double>(m_.counts.total()) * shear_steps / st_.shear_wall_seconds : 0.0;
    j["threads"] = threads_;
    j["final_state_digest"] = engine_->digest();
    j["source_version"] = io::source_version();  // of the build that finished the run (log.txt: every session's)
    j["status"] = "finished";
    j["status_message"] = "";
    // On ranks the last snapshot is taken by all (in pieces for a large cell).
    if (parallel::size() > 1 && parallel::root_says(writer_ && out_.final_snapshot_due(*engine_)))
      snapshot(lambda_at(shear_steps));
    if (writer_) out_.finish(*engine_, lambda_at(shear_steps), j);
    std::ostringstream os;
    os << "done: " << shear_steps << " shear steps, digest " << engine_->digest() << ", "
       << j["particle_steps_per_second"].get<double>() << " particle-steps/s on " << threads_ << " threads";
    if (ranks_) os << " per rank; " << rank_traffic();
    log(os.str());
    if (!req_.quiet && writer_) std::cerr << "shearzone: " << os.str() << "\n";
  }

 public:
  void set_wall_before() { wall_before_ = st_.wall_seconds; }
  // Why loop() returned kExitFailure.
  const std::string& last_error() const { return last_error_; }

 private:
  Model m_;
  io::RunDirectory dir_;
  RunRequest req_;
  RunOutputs out_;
  std::unique_ptr<Engine> engine_;
  bool writer_ = true;  // rank 0 (or the only process)
  std::shared_ptr<parallel::SectorDomain> ranks_;  // with several ranks
  DriverState st_;
  int threads_ = 1;
  double session_start_ = 0, last_checkpoint_ = 0, wall_before_ = 0;
  std::string last_error_;
};

// A session that fails after taking the directory records why in log.txt and
// as status "failed" in results.json. On a full disk these writes may fail
// too; they must not hide the error itself, which main() reports.
void record_failure(const io::RunDirectory& dir, const std::string& why, bool log_it) noexcept {
  if (log_it) dir.try_log("error: " + why);
  try {
    dir.record_status("failed", why);
  } catch (const std::exception& e) {
    std::cerr << "shearzone: warning: could not record status \"failed\" in results.json: " << e.what() << "\n";
  }
}

// Runs the session `body`, which returns the exit code (and why, on
// kExitFailure, already logged), and records a failure.
template <class Body>
int recording_failure(const io::RunDirectory& dir, Body&& body) {
  try {
    std::string why;
    const int rc = body(why);
    if (rc == kExitFailure) record_failure(dir, why, false);
    return rc;
  } catch (const std::exception& e) {
    record_failure(dir, e.what(), true);
    throw;
  }
}

}  // namespace

namespace {
// A fresh run's session, once its directory is taken.
int fresh_session(Model m, const io::RunDirectory& dir, const SimConfig& config, const RunRequest& req, std::string& why) {
  const bool root = parallel::is_root();
  if (root) dir.log(std::string("shearzone run (source ") + io::source_version() + "); config from " + config.source);
  if (root) {
    // The cost up front, from a short timing run on this machine (shearzone info has the details).
    if (req.threads > 0) omp_set_num_threads(req.threads);
    const Calibration cal = calibrate(m, 1500, 100);
    const double shear_ps = static_cast<double>(m.counts.total()) * m.shear_steps();
    std::ostringstream os;
    os << m.counts.A << " A + " << m.counts.B << " B particles, dt = " << m.dt << " s, " << m.shear_steps()
       << " shear steps; estimated shear wall time ~"
       << io::format_duration(cal.particle_steps_per_second > 0 ? shear_ps / cal.particle_steps_per_second : 0)
       << " on " << omp_get_max_threads() << " threads (plus settling)";
    dir.log(os.str());
    if (!req.quiet) std::cerr << "shearzone: " << os.str() << "\n";
  }
  if (root) write_resolved_config(dir, config);
  Driver d(std::move(m), dir, req);
  d.start_fresh();
  const int rc = d.loop();
  why = d.last_error();
  return rc;
}
}  // namespace

// With several ranks, rank 0 takes (and locks) the run directory; the
// others only read it (a resume's checkpoint) once rank 0 has it.
template <class Take>
io::RunDirectory take_directory(const std::string& path, Take&& take) {
  if (parallel::size() == 1) return take();
  std::optional<io::RunDirectory> dir;
  std::string why;
  if (parallel::is_root()) {
    try {
      dir.emplace(take());
    } catch (...) {
      parallel::root_says(false);
      throw;
    }
  }
  if (!parallel::root_says(true))
    throw std::runtime_error("rank 0 could not take the run directory '" + path + "' (its error above)");
  if (!dir) dir.emplace(io::RunDirectory::open(path));
  return std::move(*dir);
}

int run_simulation(const SimConfig& config, const RunRequest& req) {
  Model m = build_model(config);  // throws before anything is written
  io::RunDirectory dir =
      take_directory(req.out_dir, [&]() { return io::RunDirectory::create(req.out_dir, req.force); });
  if (!parallel::is_root())
    return [&]() {
      std::string why;
      return fresh_session(std::move(m), dir, config, req, why);
    }();
  return recording_failure(dir, [&](std::string& why) { return fresh_session(std::move(m), dir, config, req, why); });
}

int resume_simulation(const std::string& path, const std::vector<std::string>& overrides, const RunRequest& req) {
  io::RunDirectory dir = io::RunDirectory::open(path);
  const std::string cfg_path = dir.path("config.toml");
  if (!fs::exists(cfg_path)) throw std::runtime_error("'" + path + "' holds no config.toml: not a shearzone run");
  dir = take_directory(path, [&]() { return io::RunDirectory::open_for_writing(path, "shearzone resume"); });
  const SimConfig stored = io::load_config_file(cfg_path);
  const SimConfig wanted = io::load_config_file(cfg_path, overrides);
  for (const std::string& k : io::config_differences(stored, wanted)) {
    const auto& safe = resume_safe_keys();
    if (std::find(safe.begin(), safe.end(), k) == safe.end())
      throw io::ConfigError("resume: changing '" + k + "' would change the physics of the run; only " +
                            "run.lambda_end, run.threads, checkpoint.interval_s and checkpoint.keep may change");
  }
  Model m = build_model(wanted);
  Driver d(std::move(m), dir, req);
  if (!d.start_from_checkpoint()) throw std::runtime_error("no usable checkpoint in '" + path + "/checkpoints'");
  d.set_wall_before();
  if (!parallel::is_root()) return d.loop();
  return recording_failure(dir, [&](std::string& why) {
    if (!overrides.empty()) write_resolved_config(dir, wanted);
    dir.log(std::string("shearzone resume (source ") + io::source_version() + ")");
    if (dir.exists("results.json")) dir.record_status("running", "");
    const int rc = d.loop();
    why = d.last_error();
    return rc;
  });
}

}  // namespace shz::run
