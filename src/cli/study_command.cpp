// `shearzone study STUDY.toml` (study/study.hpp, docs/study.md): the
// command's options and --list.
#include <cstdio>
#include <memory>

#include "cli/commands.hpp"
#include "io/config_text.hpp"
#include "run/simulation.hpp"
#include "study/study.hpp"

namespace shz::cli {

namespace {
struct StudyOptions {
  std::string file;
  std::string out;
  int jobs = 0;
  int threads = 0;
  int case_index = -1;
  bool slurm = false, collect = false, list = false, no_plot = false, restart_stale = false, quiet = false;
};

int list_cases(const study::StudySpec& s, const std::vector<study::StudyCase>& cases) {
  std::printf("study %s: %zu cases in %s\n", s.file.c_str(), cases.size(), s.out.c_str());
  std::printf("%5s  %-32s  %-14s  %6s  %12s  %s\n", "index", "name", "case", "X", "cost", "state");
  double total = 0;
  int finished = 0;
  for (const auto& c : cases) {
    if (c.same_as >= 0) {
      const auto& src = cases[static_cast<std::size_t>(c.same_as)];
      std::printf("%5d  %-32s  %-14s  %6s  %12s  same model as %d (%s)\n", c.index, c.name.c_str(),
                  c.material_case.c_str(), io::text::format_double(c.X).c_str(), "-", src.index, src.name.c_str());
      continue;
    }
    const double cost = study::case_cost(s, c);
    total += cost;
    const std::string dir = study::result_dir(s, cases, c);
    const study::CaseState st = study::case_state(dir);
    finished += st == study::CaseState::Finished;
    const bool archived = dir != study::case_dir(s, c);
    std::printf("%5d  %-32s  %-14s  %6s  %12.3g  %s%s\n", c.index, c.name.c_str(), c.material_case.c_str(),
                io::text::format_double(c.X).c_str(), cost, study::state_name(st), archived ? " (archive)" : "");
  }
  std::size_t shared = 0;
  for (const auto& c : cases) shared += c.same_as >= 0;
  std::printf("%d/%zu finished (%zu share another case's run); cost: %.3g particle-steps in all (settling estimated as by `shearzone info`);\n"
              "divide by the particle-steps/s of `shearzone info` for a wall-time estimate\n",
              finished, cases.size() - shared, shared, total);
  return 0;
}
}  // namespace

void add_study_command(CLI::App& app, CommandRegistry& reg) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* c = app.add_subcommand(
      "study", "run a parametric study (X values x material cases x sweeps) locally or on Slurm; see docs/study.md");
  c->add_option("study", o->file, "study file (TOML; see configs/study-laptop.toml)")->required();
  c->add_option("--jobs,-j", o->jobs, "cases run at once on this machine (default: the file's jobs, else 1)")
      ->check(CLI::PositiveNumber);
  c->add_option("--threads,-t", o->threads,
                "OpenMP threads per case (default: the file's threads, else cores/jobs; "
                "with --case-index: SLURM_CPUS_PER_TASK)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--out,-o", o->out, "study directory (default: the file's out)");
  auto* sl = c->add_flag("--slurm", o->slurm, "write a Slurm job array + collect job to STUDY_DIR/slurm/ and exit");
  auto* ci = c->add_option("--case-index", o->case_index, "run only the case with this index (a Slurm array task)")
                 ->check(CLI::NonNegativeNumber);
  auto* co = c->add_flag("--collect", o->collect, "aggregate finished cases into study_results.csv/.json and figures");
  auto* li = c->add_flag("--list", o->list, "list the cases with their index and state, and exit");
  sl->excludes(ci)->excludes(co)->excludes(li);
  ci->excludes(co)->excludes(li);
  co->excludes(li);
  c->add_flag("--no-plot", o->no_plot, "collect tables without drawing the figures");
  c->add_flag("--restart-stale", o->restart_stale,
              "start over cases whose directory holds a run of a different configuration");
  c->add_flag("--quiet,-q", o->quiet, "no live progress line (event lines only)");
  c->callback([o, &reg]() {
    reg.action = [o]() {
      const study::StudySpec s = study::load_study(o->file, o->out);
      const auto cases = study::enumerate_cases(s);
      if (o->list) return list_cases(s, cases);
      if (o->collect) {
        study::collect(s, cases, !o->no_plot);
        return run::kExitOk;
      }
      if (o->slurm) {
        for (const auto& k : cases) (void)study::plan_case(s, k, true);  // every config loads
        const std::string path = study::write_slurm(s, cases, study::self_exe());
        (void)path;
        return run::kExitOk;
      }
      if (o->case_index >= 0) return study::run_case_index(s, cases, o->case_index, o->threads, o->restart_stale);
      study::LocalOptions lo;
      lo.jobs = o->jobs > 0 ? o->jobs : s.jobs;
      lo.threads = o->threads > 0 ? o->threads : s.threads;
      lo.restart_stale = o->restart_stale;
      lo.plot = !o->no_plot;
      lo.quiet = o->quiet;
      return study::run_local(s, cases, lo);
    };
  });
}

}  // namespace shz::cli
