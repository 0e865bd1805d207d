// `shearzone bench CONFIG --steps K`: prepares the config's bed (untimed, or
// loaded from a --state file), then times K shear steps and reports
// particle-steps per second, seconds per step by phase, neighbours and
// contacts per particle, rebuilds and memory. docs/performance.md uses it.
#include <omp.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cli/commands.hpp"
#include "engine/engine.hpp"
#include "io/bundle_h5.hpp"
#include "io/config_loader.hpp"
#include "io/process_clock.hpp"
#include "io/progress.hpp"
#include "io/runtime_env.hpp"
#include "io/source_version.hpp"
#include "parallel/communicator.hpp"
#include "parallel/rank_traffic.hpp"
#include "parallel/sector_domain.hpp"
#include "run/bed_preparation.hpp"
#include "run/checkpoints.hpp"
#include "run/lammps_export.hpp"
#include "run/model.hpp"
#include "run/simulation.hpp"

namespace shz::cli {

namespace {
namespace fs = std::filesystem;

struct BenchOptions {
  std::string config;
  std::vector<std::string> sets;
  long steps = 2000;
  long chunk = 200;           // steps per Engine::run call, as the run driver's longest
  int threads = 0;
  bool json = false;
  std::string state;          // cached prepared bed (HDF5)
  std::string lammps;         // LAMMPS data file of the bed
  int wall_reps = 20;         // replays of the wall loop for the wall share
  std::string kernel;         // pair kernel (empty: SHZ_PAIR_KERNEL, then auto)
};

// Refuses a cached bed prepared under other physics. The bed's own resolved
// config is re-read with today's schema and compared key by key, so keys
// added since it was written (with their defaults on both sides) do not
// make it stale; only a bed without one falls back to the stored hash.
void check_bed_config(const DataBundle& b, const SimConfig& config, const std::string& hash, const std::string& path) {
  const std::string refuse = "--state " + path + " holds a bed prepared under another configuration";
  const std::string advice = "; delete it or name another file";
  auto text = b.attrs.find("bench/config");
  if (text == b.attrs.end()) {
    auto it = b.attrs.find("bench/bed_hash");
    if (it == b.attrs.end() || it->second != hash) throw std::invalid_argument(refuse + advice);
    return;
  }
  const std::string why =
      run::stored_config_mismatch(text->second, path + " (bench/config)", config, run::SavedState::Bed);
  if (!why.empty()) throw std::invalid_argument(refuse + why + advice);
}

run::PreparedBed obtain_bed(const run::Model& m, const BenchOptions& o, bool& loaded) {
  const std::string hash = run::state_hash(m.config, run::SavedState::Bed);
  loaded = false;
  // On several ranks rank 0's look decides (a bed rank 0 is writing is not
  // there yet for the others), and every rank prepares the same bed.
  if (!o.state.empty() && parallel::root_says(fs::exists(o.state))) {
    const DataBundle b = io::read_bundle_h5(o.state);
    check_bed_config(b, m.config, hash, o.state);
    run::PreparedBed p = run::load_bed_info(b);
    p.state = b.extract_prefixed("state");
    loaded = true;
    return p;
  }
  const bool tty = !o.json && parallel::is_root() && isatty(fileno(stderr));
  io::ProgressOptions quiet_ranks;
  if (!parallel::is_root()) quiet_ranks.out = nullptr;  // rank 0 alone shows progress
  io::Progress progress("settle", m.config.prepare.settle_max_time, tty, {}, quiet_ranks);
  auto show = [&](double t, double measure) {
    std::ostringstream ex;
    ex.precision(2);
    ex << "KE/(m g d) " << std::scientific << measure;
    progress.update(t, ex.str());
  };
  run::PreparedBed p = run::prepare_bed(m, 0.0, show);
  progress.finish();
  if (!o.state.empty() && parallel::is_root()) {
    DataBundle b;
    b.insert_prefixed("state", p.state);
    run::store_bed_info(b, p);
    b.attrs["bench/bed_hash"] = hash;
    b.attrs["bench/config"] = io::resolved_config_toml(m.config);
    io::write_bundle_h5(o.state, b);
  }
  return p;
}

struct PairCounts { long listed = 0, touching = 0; };
PairCounts count_pairs(const Engine& e) {
  PairCounts c;
  c.listed = static_cast<long>(e.pairs().size());
  for (double xi : e.pairs().overlap) c.touching += xi > 0 ? 1 : 0;
  return c;
}

int run_bench(const BenchOptions& o) {
  if (o.steps < 0) throw std::invalid_argument("--steps must be >= 0 (got " + std::to_string(o.steps) + ")");
  if (o.chunk < 1) throw std::invalid_argument("--chunk must be >= 1 (got " + std::to_string(o.chunk) + ")");
  if (o.threads < 0) throw std::invalid_argument("--threads must be >= 0 (got " + std::to_string(o.threads) + ")");
  const SimConfig c = config_or_quick_preset(o.config, o.sets);
  run::Model m = run::build_model(c);  // bad input fails here, before anything runs or is written
  if (!o.kernel.empty()) {
    try {
      m.pair_kernel = parse_supported_pair_kernel(o.kernel);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--kernel: ") + e.what());
    }
  }
  if (!o.lammps.empty() && fs::is_directory(o.lammps))
    throw std::invalid_argument("--write-lammps " + o.lammps + " is a directory");
  const int threads = o.threads > 0 ? o.threads : (c.run.threads > 0 ? c.run.threads : omp_get_max_threads());
  omp_set_num_threads(threads);
  const double load0 = io::load_average();
  // Several MPI ranks (docs/mpi.md): every rank prepares or loads the bed and
  // steps its sector; rank 0 alone prints and writes.
  const bool root = parallel::is_root();
  const bool talk = !o.json && root;
  if (talk)
    std::cerr << "shearzone bench: " << m.counts.A << " A + " << m.counts.B << " B particles, dt = " << m.dt
              << " s; " << (o.state.empty() || !fs::exists(o.state) ? "preparing the bed (untimed)..." : "loading the bed from " + o.state) << "\n";
  bool loaded = false;
  run::PreparedBed bed = obtain_bed(m, o, loaded);
  // A cached bed is reused whatever code prepared it (it is what makes
  // timings of two commits comparable); but its settling, and so the digests
  // after shearing, are that code's. (--json: bed.prepared_by.)
  if (loaded && talk && bed.prepared_by != io::source_version())
    std::cerr << "shearzone bench: note: " << o.state << " was prepared by " << io::source_phrase(bed.prepared_by)
              << ", this build is " << io::source_version()
              << "; digests can differ from those of a bed prepared now (delete the file to prepare it again)\n";
  if (!o.lammps.empty() && root) {
    int copies = 1;
    const DataBundle full = run::replicate_to_full_cell(m, bed.state, copies);
    run::write_lammps_data(o.lammps, m, full,
                      "LAMMPS data file from shearzone bench: " + c.source + ", settled" +
                          (copies > 1 ? ", replicated " + std::to_string(copies) + "x to the full cell" : ""));
    if (talk) std::cerr << "shearzone bench: LAMMPS data written to " << o.lammps << " (+ .params)\n";
  }

  Engine e = run::make_engine(m);
  e.restore(bed.state);
  std::shared_ptr<parallel::SectorDomain> domain;
  if (parallel::size() > 1) {
    domain = std::make_shared<parallel::SectorDomain>(e.wedge());
    e.set_rank_domain(domain);
  }
  if (o.steps > 0 && e.profile().tunes()) {
    // The prefetch's timing trial (engine/prefetch_tuner.hpp) runs here,
    // untimed, on the bed itself, which is then restored with the trial's
    // decision: the timed steps are the bed's as without it, and as in a
    // long run, where a trial every 20 000 steps costs ~0.1 %, rather than
    // a short timing of which the trial would be half.
    // (Each rank tunes its own loop; rank 0's progress sets how long all run.)
    for (int k = 0; k < 40 && parallel::root_says(!e.profile().tuner().tuned()); ++k) e.run(50);
    const PrefetchTuner trial = e.profile().tuner();
    e.restore(bed.state);
    e.profile().adopt_trial(trial);
  }
  bed.state = DataBundle{};  // the engine holds the bed now: the memory below is the run's
  // The bed's own digest, before the timed steps: tells apart, between two
  // machines whose runs end on different digests, whether the beds differ.
  const std::string bed_digest = e.digest();
  const long n = static_cast<long>(e.particles().size());
  const long r0 = e.rebuilds();
  const parallel::TrafficCounters traffic0 = domain ? parallel::TrafficCounters::of(*domain) : parallel::TrafficCounters{};
  e.profile().reset_phases();
  // Progress in chunks: the per-chunk overhead is one call, the ETA is what a
  // long benchmark needs. 200 steps by default, as `shearzone run` polls
  // (kMaxChunk in run/simulation.cpp): the last step of each call stores
  // every pair's results, as often as a real run does. On ranks the cell
  // stays distributed, as in a run between its outputs; one whole-cell
  // gather to rank 0 (an output's) is timed after the steps.
  const bool tty = talk && isatty(fileno(stderr));
  io::ProgressOptions po;
  po.quantity = "step";
  if (!root) po.out = nullptr;
  io::Progress progress("bench", static_cast<double>(o.steps), tty, {}, po);
  const long chunk = std::max(1L, std::min(o.steps, o.chunk));
  const double c0 = io::process_cpu_seconds_now(), t0 = io::wall_seconds_now();
  for (long done = 0; done < o.steps;) {
    const long k = std::min(chunk, o.steps - done);
    e.run_distributed(k);
    done += k;
    progress.update(static_cast<double>(done));
  }
  // The slowest rank's wall clock (the steps wait for it) and every rank's CPU.
  const double seconds = parallel::max_all(io::wall_seconds_now() - t0);
  const double cpu = parallel::sum_all(io::process_cpu_seconds_now() - c0);
  progress.finish();
  // The timed steps' traffic (the collects below are an output's, not a step's).
  const parallel::TrafficSummary traffic = parallel::TrafficSummary::over_ranks(
      domain ? parallel::TrafficCounters::of(*domain).since(traffic0) : parallel::TrafficCounters{});
  // Memory while distributed: every rank's part (engine and domain arrays,
  // and the process's resident memory now), summed over the ranks.
  const double engine_bytes =
      parallel::sum_all(static_cast<double>(e.memory_bytes() + (domain ? domain->bytes() : 0)));
#ifdef __GLIBC__
  malloc_trim(0);  // freed pages back to the system: the resident memory is what the run holds
#endif
  const double rss_mine = io::rss_bytes();
  const double rss_now = parallel::sum_all(rss_mine);
  const double rss_now_rank_max = parallel::max_all(rss_mine);
  double gather_seconds = 0;
  if (domain) {
    parallel::barrier();
    const double g0 = io::wall_seconds_now();
    e.collect(Engine::Collect::Root);
    gather_seconds = parallel::max_all(io::wall_seconds_now() - g0);
  }
  e.collect(Engine::Collect::All);  // the stats and the digest below read the whole cell
  const PhaseTimes ph = e.profile().phases();
  const double walls = o.steps > 0 ? e.wall_seconds_per_step(o.wall_reps) : 0.0;
  const PairCounts pc = count_pairs(e);
  const EngineStats st = e.stats();
  const long rebuilds = e.rebuilds() - r0;
  const double ps = o.steps > 0 && seconds > 0 ? static_cast<double>(n) * o.steps / seconds : 0.0;
  const double per = ph.steps > 0 ? 1.0 / static_cast<double>(ph.steps) : 0.0;
  // Per step: the engine's own parts; walls are replayed apart and taken out
  // of the particle loop; "other" is the driver's share (chunking, progress).
  const double s_neigh = ph.neighbour * per, s_pairs = ph.pairs * per;
  const double s_walls = std::min(walls, ph.particles * per);
  const double s_integ = (ph.drift + ph.particles) * per - s_walls;
  const double s_step = seconds * per;
  const double s_other = std::max(0.0, s_step - ph.total() * per);
  // Every rank's peak: the memory per particle of the whole run.
  const double rss = parallel::sum_all(io::peak_rss_bytes());
  const double rss_rank_max = parallel::max_all(io::peak_rss_bytes());
  const char* wp = std::getenv("OMP_WAIT_POLICY");
  const char* spin = std::getenv("GOMP_SPINCOUNT");
  const double load1 = io::load_average();
  const int ranks = parallel::size();

  nlohmann::json j = {
      {"config", c.source},
      {"particles", n},
      {"particles_A", m.counts.A},
      {"particles_B", m.counts.B},
      {"glued", bed.glued_rotating + bed.glued_still},
      {"dt", m.dt},
      {"skin", m.skin},
      {"steps", o.steps},
      {"chunk", o.chunk},
      {"threads", threads},
      {"ranks", ranks},
      {"kernel", pair_kernel_name(e.pair_kernel())},
      {"prefetch_from", e.profile().prefetch_from()},
      // the pair loop's prefetch at the end of the run, and (prefetch_from =
      // -1) the last timing trial's mean seconds per pair loop each way
      {"prefetch",
       {{"on", e.prefetching()}, {"tuned", e.profile().tunes() && e.profile().tuner().tuned()},
        {"trial_seconds_on", e.profile().tuner().mean_seconds(true)},
        {"trial_seconds_off", e.profile().tuner().mean_seconds(false)}}},
      {"wall_seconds", seconds},
      {"cpu_seconds", cpu},
      {"particle_steps_per_second", ps},
      {"particle_steps_per_cpu_second", cpu > 0 ? static_cast<double>(n) * o.steps / cpu : 0.0},
      {"seconds_per_step",
       {{"total", s_step}, {"neighbour_search", s_neigh}, {"contacts", s_pairs}, {"walls", s_walls},
        {"integration", s_integ}, {"other", s_other}}},
      // the engine's own clocks (PhaseTimes) of the two particle loops, walls
      // included: "integration" + "walls" split differently
      {"engine_seconds_per_step", {{"drift", ph.drift * per}, {"particles", ph.particles * per}}},
      {"neighbours_per_particle", n > 0 ? 2.0 * pc.listed / n : 0.0},
      {"contacts_per_particle", n > 0 ? 2.0 * pc.touching / n : 0.0},
      {"wall_contacts", st.contacts - pc.touching},
      {"rebuilds", rebuilds},
      {"steps_per_rebuild", rebuilds > 0 ? static_cast<double>(o.steps) / rebuilds : 0.0},
      {"engine_bytes_per_particle", n > 0 ? engine_bytes / n : 0.0},
      {"peak_rss_bytes_per_particle", n > 0 ? rss / n : 0.0},
      {"peak_rss_bytes_largest_rank", rss_rank_max},
      {"rss_bytes_per_particle", n > 0 ? rss_now / n : 0.0},
      {"rss_bytes_largest_rank", rss_now_rank_max},
      {"digest", e.digest()},
      {"source_version", io::source_version()},
      {"bed", {{"loaded_from_state", loaded}, {"digest", bed_digest}, {"prepared_by", bed.prepared_by}, {"settle_steps", bed.settle_steps}, {"settle_time", bed.settle_time},
               {"settle_wall_seconds", bed.settle_seconds}, {"filling_height", bed.filling_height}}},
      {"omp_wait_policy", wp ? wp : "default"},
      {"gomp_spincount", spin ? spin : "default"},
      {"cores", omp_get_num_procs()},
      {"load_average_start", load0},
      {"load_average_end", load1}};
  if (ranks > 1) {
    auto mm = [](const parallel::MeanMax& v) { return nlohmann::json{{"mean", v.mean}, {"largest", v.max}}; };
    j["bytes_sent_per_step_and_rank"] = {
        {"ghost_exchange", mm(traffic.halo)}, {"rebuilds", mm(traffic.rebuilds)}, {"whole_cell_gathers", mm(traffic.gathers)}};
    j["ghosts_per_rank"] = mm(traffic.ghosts);
    j["gather_to_root_seconds"] = gather_seconds;
  }
  if (!root) return 0;
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  auto ms = [](double s) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(4) << s * 1e3 << " ms";
    return os.str();
  };
  auto share = [&](double s) {
    std::ostringstream os;
    os << std::fixed << std::setprecision(1) << (s_step > 0 ? 100 * s / s_step : 0.0) << " %";
    return os.str();
  };
  std::cout << std::setprecision(4);
  std::cout << "config: " << c.source << "\n"
            << "particles: " << n << " (A " << m.counts.A << ", B " << m.counts.B << "; glued "
            << bed.glued_rotating + bed.glued_still << "), dt = " << m.dt << " s, skin = " << m.skin * 1e3 << " mm\n"
            << "timed: " << o.steps << " shear steps on "
            << (ranks > 1 ? std::to_string(ranks) + " ranks x " : std::string()) << threads << " threads (pair kernel "
            << pair_kernel_name(e.pair_kernel()) << ") in " << seconds << " s wall ("
            << cpu << " s CPU)\n"
            << "particle-steps/s: " << std::fixed << std::setprecision(0) << ps << std::defaultfloat
            << std::setprecision(4) << "\n"
            << "per step: " << ms(s_step) << (ranks > 1 ? " (phases: rank 0's)" : "") << "\n"
            << "  neighbour search  " << ms(s_neigh) << "  " << share(s_neigh) << "\n"
            << "  contacts          " << ms(s_pairs) << "  " << share(s_pairs) << "\n"
            << "  walls             " << ms(s_walls) << "  " << share(s_walls)
            << "  (wall loop replayed " << o.wall_reps << "x on the final state)\n"
            << "  integration       " << ms(s_integ) << "  " << share(s_integ)
            << "  (kicks, drift, force gather, gravity)\n"
            << "  other             " << ms(s_other) << "  " << share(s_other) << "\n"
            << "neighbours/particle: " << (n > 0 ? 2.0 * pc.listed / n : 0.0)
            << ", contacts/particle: " << (n > 0 ? 2.0 * pc.touching / n : 0.0) << " (+ "
            << st.contacts - pc.touching << " wall contacts)\n"
            << "rebuilds: " << rebuilds << " (" << (rebuilds > 0 ? static_cast<double>(o.steps) / rebuilds : 0.0)
            << " steps each)\n"
            << "memory: engine " << (n > 0 ? engine_bytes / n : 0.0) << " bytes/particle, RSS after the steps "
            << (n > 0 ? rss_now / n : 0.0) << ", peak RSS " << (n > 0 ? rss / n : 0.0) << " bytes/particle"
            << (ranks > 1 ? " (every rank's, summed)" : "") << "\n"
            << (ranks > 1 ? "ranks: " + traffic.describe() + "; one whole-cell gather to rank 0 " + ms(gather_seconds) + "\n"
                          : std::string())
            << "digest: " << e.digest() << "\n"
            << io::omp_wait_summary() << ", load average " << load0 << " -> " << load1
            << " on " << omp_get_num_procs() << " cores"
            << (load0 > 0.5 * omp_get_num_procs() ? " (the machine was busy: wall-clock figures are not representative)" : "")
            << "\n";
  return 0;
}
}  // namespace

void add_bench_command(CLI::App& app, CommandRegistry& reg) {
  auto o = std::make_shared<BenchOptions>();
  CLI::App* c = app.add_subcommand("bench", "prepare a config's bed (untimed), then time shear steps (docs/performance.md)");
  c->add_option("config", o->config, "TOML config (default: the quick preset)");
  c->add_option("--set", o->sets, "override a config key");
  c->add_option("--steps,-n", o->steps, "shear steps timed (default 2000; 0: prepare only)");
  c->add_option("--chunk", o->chunk,
                "steps per engine call (default 200, the run driver's longest); each call ends in storing the "
                "pairs' results and, on several MPI ranks, a whole-cell gather");
  c->add_option("--threads,-t", o->threads, "OpenMP threads (default: run.threads, then the OpenMP default)");
  c->add_flag("--json", o->json, "one JSON object on stdout");
  c->add_option("--state", o->state,
                "HDF5 file of the prepared bed: loaded if it exists (it must match the config), else written");
  c->add_option("--write-lammps", o->lammps,
                "write the bed as a LAMMPS data file (+ FILE.params) for bench/lammps and bench/liggghts");
  c->add_option("--kernel", o->kernel,
                 "pair-loop SIMD width: auto, scalar, sse2, avx2, avx512 (default: SHZ_PAIR_KERNEL, then auto; "
                 "all give the same results; avx512 also widens the neighbour search's candidate test)");
  c->add_option("--wall-reps", o->wall_reps, "replays of the wall loop that measure the wall share (default 20)")
      ->check(CLI::Range(1, 100000));
  c->callback([o, &reg]() { reg.action = [o]() { return run_bench(*o); }; });
}

}  // namespace shz::cli
