// `make bench`: a fixed, deterministic sheared-cell workload.
//
// The quick preset's model (30-degree periodic wedge of the paper's cell,
// X = 0.5, real materials) is prepared by the driver's own preparation steps
// (run::prepare_bed: insertion, damped settling, floor gluing, disk drive),
// then N shear steps are timed on 1 thread and on all threads from the
// same saved state. Prints particles, pairs, steps, wall seconds,
// particle-steps/s, steps per rebuild and bytes per particle, and checks that
// both thread counts end with the same state digest.
//
// Options (see --help): --threads, --steps, --repeat, --json, --set KEY=VALUE,
// --full-cell (also time the 12x-replicated full cell that bench/lammps runs),
// --write-lammps FILE (dump that full-cell packing for LAMMPS), --micro
// (Google Benchmark micro-benchmarks of the contact law; further arguments go
// to Google Benchmark).
#include <benchmark/benchmark.h>
#include <omp.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "contact/contact_law.hpp"
#include "core/constants.hpp"
#include "core/rng.hpp"
#include "engine/engine.hpp"
#include "io/config_loader.hpp"
#include "io/process_clock.hpp"
#include "io/runtime_env.hpp"
#include "run/bed_preparation.hpp"
#include "run/lammps_export.hpp"
#include "run/model.hpp"
#include "setup/insertion.hpp"
#include "setup/preparation.hpp"

namespace {

using namespace shz;

struct Options {
  int threads = 0;              // "all threads"; 0 = omp_get_max_threads()
  long steps = 20000;
  long full_steps = 2000;       // for --full-cell
  int repeat = 3;
  bool json = false;
  bool full_cell = false;
  bool micro = false;
  bool only_all = false;        // skip the 1-thread timing
  double settle_energy = 1e-5;  // KE / (m g d) at which settling stops (the preset's 1e-7 takes longer)
  std::string lammps_file;
  std::vector<std::string> overrides;
  std::vector<char*> bench_args;
};

void usage() {
  std::cout <<
      "bench_shear_cell [options]\n"
      "  --threads N        thread count of the 'all threads' timing (default: OpenMP default)\n"
      "  --steps N          shear steps timed (default 20000)\n"
      "  --repeat N         time each case N times from the same state, report the best (default 3)\n"
      "  --one-thread-off   skip the 1-thread timing\n"
      "  --settle-energy E  stop settling at KE/(m g d) < E (default 1e-5)\n"
      "  --set KEY=VALUE    config override on the quick preset (e.g. run.skin=0.2)\n"
      "  --full-cell        also time the full cell built from 12 rotated copies of the wedge\n"
      "  --full-steps N     steps timed for --full-cell (default 2000)\n"
      "  --write-lammps F   write that full-cell packing as a LAMMPS data file F and\n"
      "                     the matching parameters as F.params (see bench/lammps/README.md)\n"
      "  --json             one JSON object on stdout instead of the table\n"
      "  --micro            run the Google Benchmark micro-benchmarks of the contact law\n";
}

Options parse(int argc, char** argv) {
  Options o;
  o.bench_args.push_back(argv[0]);
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    auto next = [&]() -> std::string {
      if (k + 1 >= argc) { std::cerr << "bench_shear_cell: " << a << " needs a value\n"; std::exit(2); }
      return argv[++k];
    };
    if (a == "--threads") o.threads = std::stoi(next());
    else if (a == "--steps") o.steps = std::stol(next());
    else if (a == "--full-steps") o.full_steps = std::stol(next());
    else if (a == "--repeat") o.repeat = std::max(1, std::stoi(next()));
    else if (a == "--settle-energy") o.settle_energy = std::stod(next());
    else if (a == "--set") o.overrides.push_back(next());
    else if (a == "--json") o.json = true;
    else if (a == "--full-cell") o.full_cell = true;
    else if (a == "--one-thread-off") o.only_all = true;
    else if (a == "--write-lammps") o.lammps_file = next();
    else if (a == "--micro") o.micro = true;
    else if (a == "--help" || a == "-h") { usage(); std::exit(0); }
    else if (o.micro) o.bench_args.push_back(argv[k]);
    else { std::cerr << "bench_shear_cell: unknown option '" << a << "' (see --help)\n"; std::exit(2); }
  }
  return o;
}

double now() { return io::wall_seconds_now(); }
double cpu_now() { return io::process_cpu_seconds_now(); }
using io::load_average;

// ---------------------------------------------------------------------------
// Micro-benchmarks of the contact law (only with --micro).

PairParams bb_params() {
  const Material B{5e6, 0.4, 0.2};
  return make_pair_params(B, B, 4.1e-6);
}

void BM_SphereContactTouching(benchmark::State& st) {
  const PairParams pp = bb_params();
  SphereState a{{0, 0, 0}, {1e-3, 2e-3, -1e-3}, {3, -1, 2}, 1.5e-3};
  SphereState b{{2.99e-3, 1e-5, -2e-5}, {-1e-3, 0, 1e-3}, {-2, 1, 0}, 1.5e-3};
  Vec3 h{1e-4, -2e-4, 3e-5};
  for (auto _ : st) {
    benchmark::DoNotOptimize(a.x);
    const PairContactResult r = sphere_contact(a, b, pp, h, 1.8e-5);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SphereContactTouching);

void BM_SphereContactApart(benchmark::State& st) {
  const PairParams pp = bb_params();
  SphereState a{{0, 0, 0}, {}, {}, 1.5e-3};
  SphereState b{{3.2e-3, 0, 0}, {}, {}, 1.5e-3};
  const Vec3 h{};
  for (auto _ : st) {
    benchmark::DoNotOptimize(a.x);
    const PairContactResult r = sphere_contact(a, b, pp, h, 1.8e-5);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_SphereContactApart);

void BM_WallContact(benchmark::State& st) {
  const PairParams pp = bb_params();
  SphereState a{{0.07, 0.01, 0.01}, {1e-3, 2e-3, -1e-3}, {3, -1, 2}, 1.5e-3};
  Vec3 h{0, 1e-4, 2e-5};
  for (auto _ : st) {
    benchmark::DoNotOptimize(a.x);
    const WallContactResult r = wall_contact(a, {-1, 0, 0}, 1e-5, {}, pp, h, 1.8e-5);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_WallContact);

// ---------------------------------------------------------------------------
// The whole-run workload.

struct Timing {
  int threads = 0;
  long steps = 0;
  double best_seconds = 0, median_seconds = 0;
  double best_cpu_seconds = 0;                  // process CPU time of the fastest-CPU repetition
  double particle_steps_per_second = 0;         // per wall second, best repetition
  double particle_steps_per_cpu_second = 0;
  double steps_per_rebuild = 0;
  std::string digest;
};

struct Prepared {
  run::Model model;
  DataBundle state;           // engine state at the start of shearing
  long particles = 0, glued_rotating = 0, glued_still = 0;
  long settle_steps = 0;
  double settle_time = 0, settle_measure = 0, settle_seconds = 0, filling_height = 0;
};

Engine make_engine(const run::Model& m) { return run::make_engine(m); }

Prepared prepare(const Options& o) {
  Prepared p;
  p.model = run::build_model(io::load_default_config(o.overrides));
  const run::PreparedBed b = run::prepare_bed(p.model, o.settle_energy);
  p.state = b.state;
  p.particles = b.particles;
  p.glued_rotating = b.glued_rotating;
  p.glued_still = b.glued_still;
  p.settle_steps = b.settle_steps;
  p.settle_time = b.settle_time;
  p.settle_measure = b.settle_measure;
  p.settle_seconds = b.settle_seconds;
  p.filling_height = b.filling_height;
  return p;
}

struct RunInfo {
  long pairs = 0, contacts = 0;
  std::size_t bytes = 0;
  double kinetic_energy = 0;  // free particles, translational + rotational, at the end [J]
  double translational_ke = 0;  // free particles, translational only (what LAMMPS' compute ke reports)
};

double translational_ke(const Particles& p) {
  double k = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.motion[i] == static_cast<std::uint8_t>(Motion::Free)) k += 0.5 * p.mass[i] * norm2(p.v[i]);
  return k;
}

Timing time_run(const Options& o, const run::Model& m, const DataBundle& state, int threads, long steps,
                RunInfo* info, Engine (*make)(const run::Model&)) {
  omp_set_num_threads(threads);
  Timing t;
  t.threads = threads;
  t.steps = steps;
  std::vector<double> secs, cpus;
  for (int r = 0; r < o.repeat; ++r) {
    Engine e = make(m);
    e.restore(state);
    const long s0 = e.steps(), r0 = e.rebuilds();
    const double c0 = cpu_now();
    const double t0 = now();
    e.run(steps);
    secs.push_back(now() - t0);
    cpus.push_back(cpu_now() - c0);
    const std::string d = e.digest();
    if (!t.digest.empty() && d != t.digest) {
      std::cerr << "bench_shear_cell: repeated run gave a different digest\n";
      std::exit(1);
    }
    t.digest = d;
    t.steps_per_rebuild = static_cast<double>(e.steps() - s0) / std::max(1L, e.rebuilds() - r0);
    if (info) {
      info->pairs = static_cast<long>(e.pairs().size());
      info->contacts = e.stats().contacts;
      info->bytes = e.memory_bytes();
      info->kinetic_energy = e.stats().kinetic_energy;
      info->translational_ke = translational_ke(e.particles());
    }
  }
  std::sort(secs.begin(), secs.end());
  std::sort(cpus.begin(), cpus.end());
  t.best_seconds = secs.front();
  t.median_seconds = secs[secs.size() / 2];
  t.best_cpu_seconds = cpus.front();
  const long n = static_cast<long>(state.ints("engine/id").size());
  t.particle_steps_per_second = static_cast<double>(n) * steps / t.best_seconds;
  t.particle_steps_per_cpu_second = static_cast<double>(n) * steps / t.best_cpu_seconds;
  return t;
}

// ---------------------------------------------------------------------------
// Full cell: 12 rotated copies of the settled wedge (particles only; contact
// histories start from zero, as they do in LAMMPS reading the data file).

const run::Model* g_full_model = nullptr;

Engine make_full_engine(const run::Model& m) {
  Wedge full;  // 2 pi: no periodicity
  WallSet w = m.cell.walls();  // floor, outer cylinder, inner cylinder at r_in (now a real wall)
  return Engine(Particles{}, w, full, m.table, m.engine_config());
}

void print_table(const Prepared& p, const RunInfo& info, const std::vector<Timing>& ts, const char* title) {
  std::cout << title << "\n";
  std::cout << "  particles            " << p.particles << " (" << p.glued_rotating << " glued rotating, "
            << p.glued_still << " glued still)\n";
  std::cout << "  pairs in list        " << info.pairs << " (" << info.contacts << " contacts incl. walls at the end)\n";
  std::cout << "  bytes per particle   " << std::fixed << std::setprecision(1)
            << static_cast<double>(info.bytes) / p.particles << "\n";
  std::cout << "  kinetic energy       " << std::scientific << std::setprecision(4) << info.kinetic_energy
            << " J at the end (translational " << info.translational_ke << " J)\n" << std::fixed;
  for (const Timing& t : ts) {
    std::cout << "  threads " << t.threads << ": " << t.steps << " steps, " << std::setprecision(3) << t.best_seconds
              << " s wall (median " << t.median_seconds << " s), " << std::setprecision(0)
              << t.particle_steps_per_second << " particle-steps/s; " << std::setprecision(3) << t.best_cpu_seconds
              << " s CPU, " << std::setprecision(0) << t.particle_steps_per_cpu_second
              << " particle-steps per CPU-s; " << std::setprecision(1) << t.steps_per_rebuild
              << " steps per rebuild; digest " << t.digest << "\n";
  }
  std::cout.unsetf(std::ios::fixed);
}

std::string timings_json(const std::vector<Timing>& ts) {
  std::ostringstream os;
  os << std::setprecision(10) << "[";
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const Timing& t = ts[k];
    os << (k ? "," : "") << "{\"threads\":" << t.threads << ",\"steps\":" << t.steps
       << ",\"wall_seconds\":" << t.best_seconds << ",\"median_wall_seconds\":" << t.median_seconds
       << ",\"cpu_seconds\":" << t.best_cpu_seconds
       << ",\"particle_steps_per_second\":" << t.particle_steps_per_second
       << ",\"particle_steps_per_cpu_second\":" << t.particle_steps_per_cpu_second
       << ",\"steps_per_rebuild\":" << t.steps_per_rebuild << ",\"digest\":\"" << t.digest << "\"}";
  }
  os << "]";
  return os.str();
}

}  // namespace

int main(int argc, char** argv) {
  shz::io::reexec_with_runtime_defaults(argv);  // as the shearzone binary (io/runtime_env.hpp)
  Options o = parse(argc, argv);
  if (o.micro) {
    int bargc = static_cast<int>(o.bench_args.size());
    benchmark::Initialize(&bargc, o.bench_args.data());
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
  }
  const int all = o.threads > 0 ? o.threads : omp_get_max_threads();
  omp_set_num_threads(all);
  const double load0 = load_average();
  if (!o.json) std::cerr << "bench_shear_cell: inserting and settling the quick preset on " << all << " threads...\n";
  Prepared p = prepare(o);
  const run::Model& m = p.model;
  if (!o.json) {
    std::cerr << "bench_shear_cell: settled in " << p.settle_steps << " steps (" << p.settle_time << " s simulated, "
              << p.settle_seconds << " s wall), KE/(m g d) = " << p.settle_measure
              << ", H = " << p.filling_height * 1e3 << " mm; timing " << o.steps << " shear steps\n";
  }
  std::vector<int> counts;
  if (!o.only_all) counts.push_back(1);
  if (all != 1 || counts.empty()) counts.push_back(all);
  RunInfo info;
  std::vector<Timing> ts;
  for (int th : counts) ts.push_back(time_run(o, m, p.state, th, o.steps, &info, make_engine));
  bool same = true;
  for (const Timing& t : ts) same = same && t.digest == ts.front().digest;

  std::vector<Timing> fts;
  RunInfo finfo;
  Prepared fp;
  if (o.full_cell || !o.lammps_file.empty()) {
    int copies = 0;
    const DataBundle full = run::replicate_to_full_cell(m, p.state, copies);
    if (!o.lammps_file.empty())
      run::write_lammps_data(o.lammps_file, m, full,
                             "LAMMPS data file from bench_shear_cell: quick-preset wedge settled by shearzone, replicated to the full cell");
    if (o.full_cell) {
      g_full_model = &m;
      fp.particles = static_cast<long>(full.ints("engine/id").size());
      fp.glued_rotating = p.glued_rotating * copies;
      fp.glued_still = p.glued_still * copies;
      for (int th : counts) fts.push_back(time_run(o, m, full, th, o.full_steps, &finfo, make_full_engine));
      for (const Timing& t : fts) same = same && t.digest == fts.front().digest;
    }
  }

  const double load1 = load_average();
  const int cores = omp_get_num_procs();
  // The load at the start is other jobs' (at the end it includes this run).
  const bool loaded = load0 > 0.5 * cores;
  const std::string wait_policy = shz::io::omp_wait_summary();
  if (o.json) {
    std::cout << std::setprecision(10) << "{\"workload\":\"quick preset, 30-degree wedge, settled, sheared\""
              << ",\"cores\":" << cores << ",\"omp_wait\":\"" << wait_policy << "\""
              << ",\"load_average_start\":" << load0 << ",\"load_average_end\":" << load1
              << ",\"particles\":" << p.particles << ",\"glued_rotating\":" << p.glued_rotating
              << ",\"glued_still\":" << p.glued_still << ",\"pairs\":" << info.pairs
              << ",\"contacts\":" << info.contacts << ",\"dt\":" << m.dt << ",\"skin\":" << m.skin
              << ",\"settle_steps\":" << p.settle_steps << ",\"settle_wall_seconds\":" << p.settle_seconds
              << ",\"filling_height\":" << p.filling_height
              << ",\"bytes_per_particle\":" << static_cast<double>(info.bytes) / p.particles
              << ",\"kinetic_energy\":" << info.kinetic_energy << ",\"translational_ke\":" << info.translational_ke << ",\"timings\":" << timings_json(ts);
    if (!fts.empty())
      std::cout << ",\"full_cell\":{\"particles\":" << fp.particles << ",\"pairs\":" << finfo.pairs
                << ",\"bytes_per_particle\":" << static_cast<double>(finfo.bytes) / fp.particles
                << ",\"kinetic_energy\":" << finfo.kinetic_energy << ",\"translational_ke\":" << finfo.translational_ke << ",\"timings\":" << timings_json(fts) << "}";
    std::cout << ",\"digests_agree\":" << (same ? "true" : "false") << "}\n";
  } else {
    std::cout << "shearzone bench: quick preset (30-degree wedge, X = 0.5), dt = " << m.dt << " s, skin = " << m.skin
              << " m\n";
    print_table(p, info, ts, "wedge:");
    if (!fts.empty()) print_table(fp, finfo, fts, "full cell (12 rotated copies of the wedge, as bench/lammps runs):");
    std::cout << "  digests for all thread counts " << (same ? "agree" : "DIFFER") << "\n";
    std::cout << "  " << wait_policy << "; load average " << std::setprecision(2) << load0 << " -> "
              << load1 << " on " << cores << " cores"
              << (loaded ? ": the machine was busy, wall-clock figures (and all multi-thread figures) are not "
                           "representative; see docs/performance.md"
                         : "")
              << "\n";
    if (!o.lammps_file.empty()) std::cout << "  LAMMPS data written to " << o.lammps_file << " (+ .params)\n";
  }
  return same ? 0 : 1;
}
