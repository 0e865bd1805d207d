// The local scheduler of `shearzone study` (N cases at once, each a child
// `shearzone run|resume` process) and `--case-index K` (one case, in this
// process: a Slurm array task).
//
// Children run in their own process group, so a Ctrl-C at the terminal
// reaches only the study, which forwards it exactly once to every child: each
// then writes a checkpoint and exits 130 (a second Ctrl-C is forwarded too and
// stops them at once, as for `run`). A child whose parent dies gets SIGTERM
// (PR_SET_PDEATHSIG). A lock file per case keeps two studies on the same
// directory from running the same case: the process that runs a case holds
// STUDY_DIR/locks/NAME.lock, and the case's run process holds the case
// directory's own lock (io/run_directory.hpp), so neither two studies nor a
// study and a hand-started run or resume write one case at once. A case is
// planned again once its lock is held: another process may have finished it
// in the meantime.
#include <fcntl.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "io/config_loader.hpp"
#include "io/file_lock.hpp"
#include "io/process_clock.hpp"
#include "io/progress.hpp"
#include "io/run_directory.hpp"
#include "io/runtime_env.hpp"
#include "io/signal_guard.hpp"
#include "parallel/communicator.hpp"
#include "run/simulation.hpp"
#include "study/study.hpp"

extern char** environ;

namespace shz::study {

namespace fs = std::filesystem;

namespace {

std::string timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  localtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%dT%H:%M:%S", &tm);
  return b;
}

// A study file that cannot be written is reported once, not for every line;
// the study goes on (the cases' own outputs are checked by their runs).
void warn_study_file(const std::string& path, int err) {
  static bool warned = false;
  if (warned) return;
  warned = true;
  std::fprintf(stderr, "study: warning: cannot write '%s': %s\n", path.c_str(), std::strerror(err));
}

// STUDY_DIR/study.log: one line per event, appended by every process of the
// study (local scheduler, array tasks, collect).
void study_log(const StudySpec& s, const std::string& line) {
  std::error_code ec;
  fs::create_directories(s.out, ec);
  const std::string path = s.out + "/study.log";
  errno = 0;
  std::ofstream f(path, std::ios::app);
  if (f) f << timestamp() << " " << line << "\n" << std::flush;
  if (!f) warn_study_file(path, errno ? errno : EIO);
}

// Exclusive lock on STUDY_DIR/locks/NAME.lock, held while this process runs
// the case. `busy`: another process holds it (`holder` says which). Where the
// filesystem cannot lock, the study warns and proceeds without.
struct CaseLock {
  std::shared_ptr<io::FileLock> lock;
  bool busy = false;
  io::LockHolder holder;
};
CaseLock lock_case(const StudySpec& s, const StudyCase& c) {
  std::error_code ec;
  fs::create_directories(s.out + "/locks", ec);
  const std::string path = s.out + "/locks/" + c.name + ".lock";
  CaseLock r;
  try {
    r.lock = std::make_shared<io::FileLock>(io::FileLock::acquire(path, "shearzone study, case " + c.name));
    if (!r.lock->held())
      std::fprintf(stderr, "study: warning: cannot lock '%s' (%s): nothing stops another study from running %s too\n",
                   path.c_str(), r.lock->unsupported().c_str(), c.name.c_str());
  } catch (const io::LockBusy& e) {
    r.busy = true;
    r.holder = e.holder;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "study: warning: %s: nothing stops another study from running %s too\n", e.what(),
                 c.name.c_str());
  }
  return r;
}

// Who holds the case directory's own lock (a run or resume started by hand,
// or the child of another study), if anyone.
io::LockProbe case_dir_lock(const StudySpec& s, const StudyCase& c) {
  return io::FileLock::probe(case_dir(s, c) + "/" + io::RunDirectory::kLockFile);
}

// Fraction of the shear phase done, from the newest "[shear] ... lambda a/b"
// milestone in the case's log.txt (io::Progress writes one every 5 %).
double shear_fraction(const std::string& dir) {
  std::ifstream f(dir + "/log.txt", std::ios::binary);
  if (!f) return 0;
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  const std::streamoff from = std::max<std::streamoff>(0, size - 8192);
  f.seekg(from);
  std::string tail(static_cast<std::size_t>(size - from), '\0');
  f.read(tail.data(), static_cast<std::streamsize>(tail.size()));
  const auto k = tail.rfind("[shear] ");
  if (k == std::string::npos) return 0;
  const auto l = tail.find("lambda ", k);
  if (l == std::string::npos || l > k + 40) return 0;
  double a = 0, b = 0;
  if (std::sscanf(tail.c_str() + l + 7, "%lf/%lf", &a, &b) != 2 || !(b > 0)) return 0;
  return std::clamp(a / b, 0.0, 1.0);
}

std::string last_lines(const std::string& path, int n) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(f, l)) {
    lines.push_back(l);
    if (static_cast<int>(lines.size()) > n) lines.erase(lines.begin());
  }
  std::string out;
  for (const auto& x : lines) out += "    " + x + "\n";
  return out;
}

struct Child {
  pid_t pid = -1;
  std::shared_ptr<io::FileLock> lock;
  std::size_t k = 0;  // index into the case list
  double t_start = 0;
  double f0 = 0, f = 0;
};

// fork + exec of `argv` with stdout/stderr appended to `log`, stdin from
// /dev/null, in a new process group. The vectors are built before fork so
// the child only makes async-signal-safe calls.
pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const std::vector<std::string>& env,
            const std::string& log) {
  std::vector<char*> argv, envp;
  std::vector<std::string> a = args, e = env;
  std::string bin = exe;
  argv.push_back(bin.data());
  for (auto& x : a) argv.push_back(x.data());
  argv.push_back(nullptr);
  for (auto& x : e) envp.push_back(x.data());
  envp.push_back(nullptr);
  // The child starts on every CPU of the study's mask, not on the one
  // place libgomp bound this thread to (io/runtime_env.hpp); computed here,
  // since between fork and exec only system calls are safe.
  cpu_set_t all_cpus;
  const bool widen = io::cpus_of_all_places(all_cpus);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (widen) sched_setaffinity(0, sizeof all_cpus, &all_cpus);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(run::kExitInterrupted);
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(SIGINT, &dfl, nullptr);
    sigaction(SIGTERM, &dfl, nullptr);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) dup2(in, 0);
    execve(bin.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  if (pid > 0) setpgid(pid, pid);  // also here: no window where a signal reaches it via the old group
  return pid;
}

}  // namespace

int available_cpus() {
  cpu_set_t set;
  // With OMP_PROC_BIND / OMP_PLACES libgomp has bound this thread to one
  // place; the places together are the process's CPUs (io/runtime_env.hpp).
  if (io::cpus_of_all_places(set)) return CPU_COUNT(&set);
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    const int n = CPU_COUNT(&set);
    if (n > 0) return n;
  }
  const auto n = std::thread::hardware_concurrency();
  return n > 0 ? static_cast<int>(n) : 1;
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot locate the shearzone binary (/proc/self/exe): " + ec.message());
  return p.string();
}

std::vector<std::string> child_env(int threads) {
  std::vector<std::string> env;
  for (char** p = environ; p && *p; ++p) {
    if (std::strncmp(*p, "OMP_NUM_THREADS=", 16) == 0) continue;
    // Binding each of several cases at once to the same places would stack
    // them on the first CPUs (docs/study.md).
    if (std::strncmp(*p, "OMP_PROC_BIND=", 14) == 0 || std::strncmp(*p, "OMP_PLACES=", 11) == 0 ||
        std::strncmp(*p, "GOMP_CPU_AFFINITY=", 18) == 0)
      continue;
    env.emplace_back(*p);
  }
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  return env;
}

namespace {

std::vector<std::string> child_args(const StudySpec& s, const StudyCase& c, const CasePlan& p, int threads) {
  std::vector<std::string> a;
  const std::string dir = case_dir(s, c);
  if (p.action == CasePlan::Resume) {
    a = {"resume", dir, "--quiet", "--threads", std::to_string(threads)};
    for (const auto& v : p.resume_sets) a.insert(a.end(), {"--set", v});
  } else {
    a = {"run", s.base_path, "--out", dir, "--force", "--quiet", "--threads", std::to_string(threads)};
    for (const auto& v : c.overrides) a.insert(a.end(), {"--set", v});
  }
  return a;
}

std::string shell_line(const std::string& exe, const std::vector<std::string>& args) {
  std::string s = exe;
  for (const auto& a : args) {
    const bool plain = a.find_first_of(" \t\"'$\\;&|<>*?()") == std::string::npos && !a.empty();
    s += " ";
    if (plain) {
      s += a;
    } else {
      s += "'";
      for (char ch : a) s += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
      s += "'";
    }
  }
  return s;
}

// The study-level progress: a live line on a terminal, event lines always.
class StudyProgress {
 public:
  StudyProgress(std::size_t n, double total_cost, bool live) : n_(n), total_(total_cost), live_(live), t0_(io::wall_seconds_now()) {}

  // done: finished cases (all sessions); cost_done: their cost plus the done
  // part of running cases; session: cost done by this session.
  void set(std::size_t done, std::size_t running, std::size_t failed, double cost_done, double session) {
    done_ = done;
    running_ = running;
    failed_ = failed;
    cost_done_ = cost_done;
    session_ = session;
  }
  std::string line() const {
    const double pct = total_ > 0 ? 100.0 * std::min(1.0, cost_done_ / total_) : 100.0;
    const double t = io::wall_seconds_now() - t0_;
    std::string eta = "--";
    if (session_ > 0 && t > 0) eta = io::format_duration(std::max(0.0, total_ - cost_done_) * t / session_);
    char b[200];
    std::snprintf(b, sizeof b, "[study] %zu/%zu cases done, %zu running%s  %.1f%%  elapsed %s  ETA %s", done_, n_,
                  running_, failed_ ? (", " + std::to_string(failed_) + " failed").c_str() : "", pct,
                  io::format_duration(t).c_str(), eta.c_str());
    return b;
  }
  void event(const std::string& s) {
    if (live_ && drawn_) std::fprintf(stderr, "\r\x1b[K");
    std::fprintf(stderr, "%s\n", s.c_str());
    drawn_ = false;
    draw(true);
  }
  void draw(bool force = false) {
    if (!live_) return;
    const double t = io::wall_seconds_now();
    if (!force && t - last_ < 0.5) return;
    std::fprintf(stderr, "\r%s\x1b[K", line().c_str());
    std::fflush(stderr);
    drawn_ = true;
    last_ = t;
  }
  void end() {
    if (live_ && drawn_) std::fprintf(stderr, "\r%s\x1b[K\n", line().c_str());
    drawn_ = false;
  }
  double elapsed() const { return io::wall_seconds_now() - t0_; }

 private:
  std::size_t n_, done_ = 0, running_ = 0, failed_ = 0;
  double total_, cost_done_ = 0, session_ = 0;
  bool live_;
  bool drawn_ = false;
  double t0_, last_ = -1e300;
};

}  // namespace

int run_local(const StudySpec& s, const std::vector<StudyCase>& cases, const LocalOptions& o) {
  fs::create_directories(s.out + "/cases");
  fs::create_directories(s.out + "/logs");
  // Every case's config is checked before anything runs.
  std::vector<CasePlan> plans;
  std::vector<double> cost;
  for (const auto& c : cases) {
    plans.push_back(plan_case(s, c, o.restart_stale));
    cost.push_back(c.same_as >= 0 ? 0.0 : case_cost(s, c));
  }
  for (std::size_t k = 0; k < cases.size(); ++k)
    if (cases[k].same_as < 0 && plans[k].action == CasePlan::Skip) archive_case(s, cases[k]);
  std::vector<std::size_t> todo;
  std::size_t finished = 0;
  std::size_t shared = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    if (cases[k].same_as >= 0) ++shared;  // runs as the case it shares a model with
    else if (plans[k].action == CasePlan::Skip) ++finished;
    else todo.push_back(k);
  }
  // Longest first: the last cases to finish are then short ones, which keeps
  // the N slots busy to the end.
  std::stable_sort(todo.begin(), todo.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
  const std::size_t n = cases.size();
  if (todo.empty()) {
    std::fprintf(stderr, "study: all %zu cases of %s are finished\n", n, s.out.c_str());
    study_log(s, "all cases finished; collecting");
    collect(s, cases, o.plot);
    return run::kExitOk;
  }
  const std::string exe = self_exe();
  const int cpus = available_cpus();
  const int jobs = static_cast<int>(std::min<std::size_t>(std::max(1, o.jobs), todo.size()));
  const int threads = o.threads > 0 ? o.threads : std::max(1, cpus / jobs);
  std::size_t n_resume = 0;
  for (std::size_t k : todo) n_resume += plans[k].action == CasePlan::Resume;
  {
    std::ostringstream os;
    os << "study " << s.name << ": " << n << " cases in " << s.out << ": " << finished << " finished, " << n_resume
       << " to resume, " << todo.size() - n_resume << " to start";
    if (shared) os << ", " << shared << " sharing another case's run";
    os << "; " << jobs << " at once x " << threads
       << " thread" << (threads > 1 ? "s" : "") << " (" << cpus << " cores)";
    std::fprintf(stderr, "%s\n", os.str().c_str());
    study_log(s, os.str());
  }
  if (jobs * threads > cpus)
    std::fprintf(stderr, "study: warning: %d jobs x %d threads oversubscribe the %d cores\n", jobs, threads, cpus);
  const std::vector<std::string> env = child_env(threads);

  double total_cost = 0, cost_done = 0, session_done = 0;
  for (std::size_t k = 0; k < n; ++k) {
    total_cost += cost[k];
    if (plans[k].action == CasePlan::Skip) cost_done += cost[k];
  }
  const bool live = !o.quiet && isatty(fileno(stderr));
  StudyProgress prog(n, total_cost, live);
  std::vector<Child> running;
  std::size_t next = 0, failed = 0, interrupted_cases = 0, busy = 0;
  std::vector<std::string> failed_names;
  int forwarded = 0;
  const io::SignalGuard signals;

  auto refresh = [&]() {
    double part = 0, part_session = 0;
    for (auto& ch : running) {
      ch.f = std::max(ch.f, shear_fraction(case_dir(s, cases[ch.k])));
      part += cost[ch.k] * ch.f;
      part_session += cost[ch.k] * (ch.f - ch.f0);
    }
    prog.set(finished, running.size(), failed, cost_done + part, session_done + part_session);
  };
  auto status = [&]() {
    refresh();
    return prog.line().substr(8);  // without "[study] "
  };

  while (true) {
    const bool stopping = io::SignalGuard::count() > 0;
    while (!stopping && running.size() < static_cast<std::size_t>(jobs) && next < todo.size()) {
      const std::size_t k = todo[next++];
      const StudyCase& c = cases[k];
      CaseLock lock = lock_case(s, c);
      io::LockProbe dir_lock;
      if (!lock.busy) dir_lock = case_dir_lock(s, c);
      if (lock.busy || dir_lock.state == io::LockProbe::Held) {
        prog.event("study: " + c.name + " is being run by " + (lock.busy ? lock.holder : dir_lock.holder).describe() +
                   ": skipped");
        cost_done += cost[k];
        ++busy;
        continue;
      }
      // Planned again under the lock: another process may have run the case
      // since this study looked at it.
      try {
        plans[k] = plan_case(s, c, o.restart_stale);
      } catch (const std::exception& e) {
        ++failed;
        failed_names.push_back(c.name);
        cost_done += cost[k];
        prog.event("study: FAILED " + c.name + ": " + e.what());
        continue;
      }
      if (plans[k].action == CasePlan::Skip) {
        ++finished;
        cost_done += cost[k];
        prog.event("study: " + c.name + " was finished by another process meanwhile; " + status());
        continue;
      }
      const std::string dir = case_dir(s, c);
      const auto args = child_args(s, c, plans[k], threads);
      const std::string log = s.out + "/logs/" + c.name + ".log";
      {
        errno = 0;
        std::ofstream lf(log, std::ios::app);
        lf << "==== " << timestamp() << " study case " << c.index << ": " << shell_line(exe, args) << "\n" << std::flush;
        if (!lf) warn_study_file(log, errno ? errno : EIO);
      }
      Child ch;
      ch.k = k;
      ch.lock = lock.lock;
      ch.t_start = io::wall_seconds_now();
      ch.f0 = ch.f = plans[k].action == CasePlan::Resume ? shear_fraction(dir) : 0.0;
      ch.pid = spawn(exe, args, env, log);
      if (ch.pid < 0) {
        ++failed;
        failed_names.push_back(c.name);
        cost_done += cost[k];
        prog.event("study: cannot start " + c.name + ": " + std::strerror(errno));
        continue;
      }
      running.push_back(ch);
      refresh();
      std::string what = plans[k].action == CasePlan::Resume ? "resuming" : "starting";
      if (!plans[k].note.empty()) what += " (" + plans[k].note + ")";
      study_log(s, what + " case " + std::to_string(c.index) + " " + c.name + " (pid " + std::to_string(ch.pid) + ")");
      prog.event("study: " + what + " " + c.name + " [" + std::to_string(c.index) + "]");
    }
    if (running.empty()) break;

    // Forward each signal the study received (once per signal) to the children.
    const int sigs = io::SignalGuard::count();
    if (sigs > forwarded) {
      for (const auto& ch : running) kill(ch.pid, io::SignalGuard::last());
      if (forwarded == 0) {
        prog.event("study: interrupted; waiting for " + std::to_string(running.size()) +
                   " running case(s) to write a checkpoint");
        study_log(s, "interrupted by signal " + std::to_string(io::SignalGuard::last()));
      }
      forwarded = sigs;
    }

    for (std::size_t i = 0; i < running.size();) {
      int st = 0;
      const pid_t r = waitpid(running[i].pid, &st, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) {
        ++i;
        continue;
      }
      Child ch = running[i];
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      ch.lock.reset();
      const StudyCase& c = cases[ch.k];
      const int code = r < 0 ? run::kExitFailure : WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      const std::string dur = io::format_duration(io::wall_seconds_now() - ch.t_start);
      const bool done = code == 0 && case_state(case_dir(s, c)) == CaseState::Finished;
      // Exit 2 with the case directory held by someone else: the child found
      // it taken between the check above and its start.
      const io::LockProbe taken = code == run::kExitBadInput ? case_dir_lock(s, c) : io::LockProbe{};
      if (taken.state == io::LockProbe::Held) {
        cost_done += cost[ch.k];
        ++busy;
        prog.event("study: " + c.name + " is being run by " + taken.holder.describe() + ": skipped");
      } else if (done) {
        archive_case(s, c);
        ++finished;
        cost_done += cost[ch.k];
        session_done += cost[ch.k] * (1.0 - ch.f0);
        study_log(s, "finished case " + std::to_string(c.index) + " " + c.name + " in " + dur);
        prog.event("study: finished " + c.name + " in " + dur + "; " + status());
      } else if (code == run::kExitInterrupted || (io::SignalGuard::count() > 0 && code > 128)) {
        ++interrupted_cases;
        study_log(s, "interrupted case " + std::to_string(c.index) + " " + c.name);
        prog.event("study: interrupted " + c.name + " after " + dur + " (resumes on the next run)");
      } else {
        ++failed;
        failed_names.push_back(c.name);
        cost_done += cost[ch.k];
        const std::string log = s.out + "/logs/" + c.name + ".log";
        study_log(s, "FAILED case " + std::to_string(c.index) + " " + c.name + " (exit " + std::to_string(code) + ")");
        prog.event("study: FAILED " + c.name + " (exit " + std::to_string(code) + ") after " + dur + "; " + log +
                   " ends:\n" + last_lines(log, 4));
      }
    }
    refresh();
    prog.draw();
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  refresh();
  prog.end();

  const std::string elapsed = io::format_duration(prog.elapsed());
  if (io::SignalGuard::count() > 0 || interrupted_cases > 0) {
    std::fprintf(stderr,
                 "study: interrupted after %s with %zu/%zu cases finished; rerun 'shearzone study %s%s' to resume\n",
                 elapsed.c_str(), finished, n, s.file.c_str(), "");
    study_log(s, "stopped: " + std::to_string(finished) + "/" + std::to_string(n) + " finished");
    return run::kExitInterrupted;
  }
  std::fprintf(stderr, "study: %zu/%zu cases finished in %s%s\n", finished, n, elapsed.c_str(),
               failed ? (", " + std::to_string(failed) + " failed").c_str() : "");
  if (busy)
    std::fprintf(stderr, "study: %zu case(s) were left to another process running them; collect again when it is done\n",
                 busy);
  study_log(s, std::to_string(finished) + "/" + std::to_string(n) + " finished, " + std::to_string(failed) +
                   " failed; collecting");
  collect(s, cases, o.plot);
  if (failed) {
    std::string names;
    for (const auto& x : failed_names) names += (names.empty() ? "" : ", ") + x;
    std::fprintf(stderr, "study: failed cases: %s (logs in %s/logs/)\n", names.c_str(), s.out.c_str());
    return run::kExitFailure;
  }
  return run::kExitOk;
}

int run_case_index(const StudySpec& s, const std::vector<StudyCase>& cases, int index, int threads,
                   bool restart_stale) {
  if (index < 0 || index >= static_cast<int>(cases.size()))
    throw std::invalid_argument("--case-index " + std::to_string(index) + ": the study has " +
                                std::to_string(cases.size()) + " cases (indices 0 to " +
                                std::to_string(static_cast<long>(cases.size()) - 1) + ")");
  const StudyCase& c = cases[static_cast<std::size_t>(index)];
  // On several MPI ranks (srun, docs/mpi.md) every rank runs the case's cell
  // together; rank 0 alone locks, logs, prints and archives, and the ranks
  // agree on the plan before any of them writes.
  const bool root = parallel::is_root();
  if (c.same_as >= 0) {
    if (root)
      std::fprintf(stderr, "study: case %d (%s) has the model of case %d (%s) and shares its run; nothing to do\n",
                   index, c.name.c_str(), c.same_as, cases[static_cast<std::size_t>(c.same_as)].name.c_str());
    return run::kExitOk;
  }
  if (threads <= 0) {
    if (const char* e = std::getenv("SLURM_CPUS_PER_TASK")) threads = std::max(0, std::atoi(e));
  }
  if (threads <= 0) threads = s.threads;
  CaseLock lock;
  if (root) {
    fs::create_directories(s.out + "/cases");
    lock = lock_case(s, c);
  }
  if (parallel::root_says(lock.busy)) {
    if (root)
      std::fprintf(stderr, "study: case %d (%s) is being run by %s; nothing to do\n", index, c.name.c_str(),
                   lock.holder.describe().c_str());
    return run::kExitOk;
  }
  const CasePlan p = plan_case(s, c, restart_stale);
  if (parallel::root_value(static_cast<long>(p.action)) != static_cast<long>(p.action))
    parallel::abort_all("the ranks see case " + c.name + " in different states (is " + s.out +
                        " on a file system every node shares?)");
  parallel::barrier();  // every rank has read the case's state before rank 0 writes to it
  const std::string dir = case_dir(s, c);
  std::string job;
  if (const char* j = std::getenv("SLURM_JOB_ID")) job = std::string(" (slurm job ") + j + ")";
  if (p.action == CasePlan::Skip) {
    if (root) {
      std::fprintf(stderr, "study: case %d/%zu %s is finished; nothing to do\n", index, cases.size(), c.name.c_str());
      archive_case(s, c);
    }
    return run::kExitOk;
  }
  const char* what = p.action == CasePlan::Resume ? "resuming" : "starting";
  if (root) {
    std::fprintf(stderr, "study: case %d/%zu %s: %s%s in %s\n", index, cases.size(), c.name.c_str(), what,
                 p.note.empty() ? "" : (" (" + p.note + ")").c_str(), dir.c_str());
    study_log(s, std::string(what) + " case " + std::to_string(index) + " " + c.name + job);
  }
  run::RunRequest req{dir, threads, p.action == CasePlan::Fresh, false};
  int rc;
  try {
    if (p.action == CasePlan::Resume) {
      rc = run::resume_simulation(dir, p.resume_sets, req);
    } else {
      SimConfig cfg = io::load_config_file(s.base_path, c.overrides);
      rc = run::run_simulation(cfg, req);
    }
  } catch (const io::LockBusy& e) {  // a run or resume started by hand on the case directory
    std::fprintf(stderr, "study: case %d (%s): %s; nothing to do\n", index, c.name.c_str(), e.what());
    return run::kExitOk;
  }
  if (root) {
    study_log(s, "case " + std::to_string(index) + " " + c.name + " exit " + std::to_string(rc) + job);
    if (rc == run::kExitOk) archive_case(s, c);
  }
  return rc;
}

}  // namespace shz::study
