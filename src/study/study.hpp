#pragma once
// `shearzone study STUDY.toml`: a parametric study (the paper's 35 runs: 7
// mixing ratios x 5 material cases) from one file, run locally (--jobs N),
// as a Slurm job array (--slurm, --case-index K) and aggregated (--collect).
// The study file, the case order and the outputs are described in
// docs/study.md ("Studies"); the cluster workflow in docs/cluster.md.
// spec.cpp reads the file and lists the cases, plan.cpp judges a case
// directory, local.cpp runs cases here, slurm.cpp writes the job scripts,
// collect.cpp the tables, archive.cpp the archive's copies.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace shz::study {

// The material cases of SPEC §5 / paper Table 3, in the table's order (the
// order of the `sample.case` keywords).
const std::vector<std::string>& material_cases();

// One extra sweep axis, `[sweep] label = [...]`: each value is one or more
// --set strings applied together.
struct SweepAxis {
  std::string label;
  std::vector<std::vector<std::string>> values;
};

// Resources of the Slurm scripts, `[slurm]` in the study file.
struct SlurmSettings {
  int cpus_per_task = 4;
  int ranks = 1;              // MPI ranks per case (srun), each with cpus_per_task threads (docs/mpi.md)
  std::string time;           // per array task, e.g. "12:00:00"; empty: cluster default
  std::string collect_time = "00:30:00";
  std::string partition, account, qos, mem;
  int max_parallel = 0;       // 0: no limit; else "--array=0-N%max_parallel"
  std::vector<std::string> sbatch;  // extra sbatch options, e.g. "--constraint=avx2"
  std::vector<std::string> setup;   // shell lines run before shearzone (module load ...)
};

struct StudySpec {
  std::string file;           // the study file, absolute
  std::string name;           // its file name without extension (job names)
  std::string description;
  std::string base;           // base config as written in the file
  std::string base_path;      // absolute
  std::string out;            // the study directory, absolute
  std::vector<double> X;
  std::vector<std::string> cases;
  std::vector<long> seeds;    // empty: the base config's sample.seed
  // [seeds_by_case]: a material case's own seed list, replacing `seeds` for it.
  std::map<std::string, std::vector<long>> seeds_by_case;
  // Run a case whose model is identical to an earlier case's (model_fingerprint)
  // once: the later one reads the earlier one's results (StudyCase::same_as).
  bool reuse_identical = true;
  // Where each finished case's small outputs are copied (archive_case), and
  // where --collect finds the cases whose directory is gone; empty: none.
  // Absolute; relative in the file to the study file.
  std::string archive;
  // A script run by --collect after the tables and figures, with the archive
  // (else the study directory) as its argument (/usr/bin/python3 SCRIPT DIR);
  // empty: none. Absolute; relative in the file to the study file.
  std::string report;
  std::vector<std::string> sets;    // applied to every case
  std::vector<SweepAxis> sweeps;
  int jobs = 1;               // default of --jobs
  int threads = 0;            // threads per case; 0: cores / jobs
  SlurmSettings slurm;
};

// One run of the study. Cases are enumerated case-major: material case (in
// the file's order), then X, then seed (the case's own list), then the sweep
// axes (the last axis fastest); with one seed list for every case,
// index = ((c * nX + x) * nSeeds + s) * nSweep + k.
struct StudyCase {
  int index = 0;
  std::string name;           // directory name under STUDY_DIR/cases, e.g. "real_X0.5"
  std::string material_case;
  double X = 0;
  std::optional<long> seed;   // empty: the base config's
  std::vector<int> sweep;     // value index on each sweep axis
  std::vector<std::string> overrides;  // --set list: study set, sweep values, sample.X/case/seed
  int same_as = -1;           // index of the earlier case with the same model (reuse_identical), else -1
};

// Parses and validates the study file. Relative `base` is relative to the
// study file, relative `out` to the current directory; `out_override`
// (--out) replaces `out`. Throws io::ConfigError naming the file, line and key.
StudySpec load_study(const std::string& path, const std::string& out_override = "");

std::vector<StudyCase> enumerate_cases(const StudySpec& s);
std::string case_dir(const StudySpec& s, const StudyCase& c);
// The case's directory in the archive (empty without one).
std::string archive_dir(const StudySpec& s, const StudyCase& c);
// Where the case's results are: its own directory when its run finished there,
// else the archive's copy when that is finished, else its own directory. For a
// case that shares another's run (same_as), that case's.
std::string result_dir(const StudySpec& s, const std::vector<StudyCase>& cases, const StudyCase& c);
// Copies a finished case's small outputs (results, config, profiles, blocks,
// evolution, segregation, log; timeseries.csv.gz; fields.csv.gz: the fields
// the figures need) into archive_dir, results.json last (it marks the copy
// finished); no-op without an archive.
void archive_case(const StudySpec& s, const StudyCase& c);

// What a case directory holds (from the files alone).
enum class CaseState {
  NotStarted,   // no run there
  Started,      // a run began but left no checkpoint: starts over
  Interrupted,  // checkpoints but no final state: resumes
  Finished,     // results.json has final_state_digest
};
CaseState case_state(const std::string& dir);
const char* state_name(CaseState s);

// What the study does with a case, after comparing the directory's stored
// config with the study's.
struct CasePlan {
  enum Action { Skip, Resume, Fresh } action = Fresh;
  CaseState state = CaseState::NotStarted;
  std::vector<std::string> resume_sets;  // e.g. run.lambda_end=... when only that grew
  std::string note;
};
// Throws io::ConfigError if the case's config does not load, or if the
// directory holds a run of a different configuration and !restart_stale.
CasePlan plan_case(const StudySpec& s, const StudyCase& c, bool restart_stale);

// Estimated cost (particle-steps) of a case, for scheduling and the ETA.
double case_cost(const StudySpec& s, const StudyCase& c);

// --collect: reads every case directory and writes study_results.csv/.json,
// study_fits.csv and study_timing.csv in the study directory; with `plot`,
// draws the figures (scripts/plot_study.py). Returns the number of finished
// cases. Missing results are null / nan in the tables, with a warning.
int collect(const StudySpec& s, const std::vector<StudyCase>& cases, bool plot);

// --slurm: writes STUDY_DIR/slurm/{array.sbatch,collect.sbatch,submit.sh}
// for the binary `exe`. Returns the path of array.sbatch.
std::string write_slurm(const StudySpec& s, const std::vector<StudyCase>& cases, const std::string& exe);

// Local scheduler and single-case entry points (exit codes of run/resume).
struct LocalOptions {
  int jobs = 1;
  int threads = 0;
  bool restart_stale = false;
  bool plot = true;
  bool quiet = false;
};
int run_local(const StudySpec& s, const std::vector<StudyCase>& cases, const LocalOptions& o);
int run_case_index(const StudySpec& s, const std::vector<StudyCase>& cases, int index, int threads,
                   bool restart_stale);

// Number of CPUs this process may run on (affinity mask).
int available_cpus();
// The environment of a case's child process: this process's, with
// OMP_NUM_THREADS=threads and without OMP_PROC_BIND, OMP_PLACES and
// GOMP_CPU_AFFINITY (several cases bound to the same places would stack).
std::vector<std::string> child_env(int threads);
// Absolute path of the running shearzone binary.
std::string self_exe();

}  // namespace shz::study
