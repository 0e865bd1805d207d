// `shearzone study STUDY.toml --slurm`: a job array with one task per case
// and a collect job that runs after it (docs/cluster.md). Only a filesystem
// shared by the login and compute nodes is assumed: every path in the
// scripts is absolute, and each task finds its case's state in the case
// directory itself (finished cases exit at once, interrupted ones resume).
#include <sys/stat.h>

#include <filesystem>
#include <sstream>

#include "io/atomic_file.hpp"
#include "study/study.hpp"

namespace shz::study {

namespace fs = std::filesystem;

namespace {

std::string sq(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Slurm job names: letters, digits, '_', '-', '.'.
std::string job_name(const std::string& s) {
  std::string n = "shz-";
  for (char c : s) n += std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ? c : '_';
  return n;
}

void common_options(std::ostringstream& os, const SlurmSettings& sl) {
  if (!sl.partition.empty()) os << "#SBATCH --partition=" << sl.partition << "\n";
  if (!sl.account.empty()) os << "#SBATCH --account=" << sl.account << "\n";
  if (!sl.qos.empty()) os << "#SBATCH --qos=" << sl.qos << "\n";
  for (const auto& o : sl.sbatch) os << "#SBATCH " << o << "\n";
}

void setup_lines(std::ostringstream& os, const SlurmSettings& sl) {
  for (const auto& l : sl.setup) os << l << "\n";
}

void write_script(const std::string& path, const std::string& text) {
  io::write_file_atomic(path, text);
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                            fs::perms::others_read | fs::perms::others_exec);
}

}  // namespace

std::string write_slurm(const StudySpec& s, const std::vector<StudyCase>& cases, const std::string& exe) {
  const std::string dir = s.out + "/slurm";
  fs::create_directories(dir + "/logs");
  fs::create_directories(s.out + "/cases");
  const SlurmSettings& sl = s.slurm;
  const std::size_t n = cases.size();
  const std::string name = job_name(s.name);

  std::ostringstream a;
  a << "#!/bin/bash\n"
    << "# Written by 'shearzone study " << s.file << " --slurm': one array task per case of the study.\n"
    << "# Task K runs case K (" << n << " cases, order in docs/study.md; 'shearzone study STUDY --list' shows them).\n"
    << "# A finished case exits at once; an interrupted one (time limit, preemption) resumes from its\n"
    << "# newest checkpoint: submitting again (submit.sh) continues the study.\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --array=0-" << (n - 1);
  if (sl.max_parallel > 0) a << "%" << sl.max_parallel;
  a << "\n"
    << "#SBATCH --ntasks=" << sl.ranks << "\n"
    << "#SBATCH --cpus-per-task=" << sl.cpus_per_task << "\n";
  if (!sl.time.empty()) a << "#SBATCH --time=" << sl.time << "\n";
  if (!sl.mem.empty()) a << "#SBATCH --mem=" << sl.mem << "\n";
  // On the time limit Slurm sends SIGTERM, waits KillWait (30 s by default)
  // and kills; shearzone writes its checkpoint within a few steps of the TERM.
  a << "#SBATCH --output=" << dir << "/logs/case_%a.out\n"
    << "#SBATCH --open-mode=append\n";
  common_options(a, sl);
  a << "\nset -eu\n";
  setup_lines(a, sl);
  a << "export OMP_NUM_THREADS=\"${SLURM_CPUS_PER_TASK:-1}\"\n"
    // Several ranks: one case on all of them, one cell split by sectors (docs/mpi.md).
    << "exec " << (sl.ranks > 1 ? "srun --ntasks=" + std::to_string(sl.ranks) + " " : std::string()) << sq(exe)
    << " study " << sq(s.file) << " --out " << sq(s.out)
    << " --case-index \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-1}\"\n";
  write_script(dir + "/array.sbatch", a.str());

  std::ostringstream c;
  c << "#!/bin/bash\n"
    << "# Written by 'shearzone study " << s.file << " --slurm': aggregates the study after the array\n"
    << "# (submit.sh makes it depend on the array with afterany, so it also runs when some cases failed).\n"
    << "#SBATCH --job-name=" << name << "-collect\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --time=" << sl.collect_time << "\n"
    << "#SBATCH --output=" << dir << "/logs/collect.out\n"
    << "#SBATCH --open-mode=append\n";
  common_options(c, sl);
  c << "\nset -eu\n";
  setup_lines(c, sl);
  c << "exec " << sq(exe) << " study " << sq(s.file) << " --out " << sq(s.out) << " --collect\n";
  write_script(dir + "/collect.sbatch", c.str());

  std::ostringstream sub;
  sub << "#!/bin/bash\n"
      << "# Submits the case array and the collect job that waits for it. Run again to continue an\n"
      << "# interrupted study: finished cases are skipped, interrupted ones resume.\n"
      << "set -eu\n"
      << "cd " << sq(dir) << "\n"
      << "jid=$(sbatch --parsable array.sbatch)\n"
      << "jid=${jid%%;*}   # --parsable prints 'jobid' or 'jobid;cluster'\n"
      << "cid=$(sbatch --parsable --dependency=afterany:$jid collect.sbatch)\n"
      << "echo \"submitted case array $jid (" << n << " tasks) and collect job ${cid%%;*}\"\n"
      << "echo \"progress: " << exe << " study " << s.file << " --out " << s.out << " --list\"\n";
  write_script(dir + "/submit.sh", sub.str());

  std::fprintf(stderr,
               "study: wrote %s/array.sbatch (%zu array tasks, %d rank%s of %d CPUs each), collect.sbatch and submit.sh\n"
               "  submit with: bash %s/submit.sh\n"
               "  (cases in %s/cases, task logs in %s/logs)\n",
               dir.c_str(), n, sl.ranks, sl.ranks == 1 ? "" : "s", sl.cpus_per_task, dir.c_str(), s.out.c_str(),
               dir.c_str());
  return dir + "/array.sbatch";
}

}  // namespace shz::study
