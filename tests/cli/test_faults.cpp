// Faults that must not lose work (issue 31), end to end: a full disk at a
// checkpoint, a snapshot and results.json (a small tmpfs of the test's own
// where it may mount one; injected errors everywhere), and a second process
// on a run directory or a study. The runs are named *Slow*: the ASan suite
// skips them.
#include <gtest/gtest.h>

#include <algorithm>
#include <nlohmann/json.hpp>

#include "../io/small_tmpfs.hpp"
#include "cli_harness.hpp"
#include "io/atomic_file.hpp"
#include "io/bundle_h5.hpp"
#include "io/json_io.hpp"

namespace shz::test {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kRun = " --quiet --threads 1";

// The uninterrupted tiny run's digest (one thread; the digest does not
// depend on the thread count).
const std::string& reference_digest() {
  static std::string d;
  if (d.empty()) {
    const std::string dir = fresh_dir("faults_ref");
    const CmdResult r = run_cli("run " + tiny_config() + " --out " + dir + kRun);
    EXPECT_EQ(r.code, 0) << r.out;
    d = digest_of(dir);
  }
  return d;
}

CmdResult run_injected(const std::string& rules, const std::string& args) {
  setenv("SHZ_FAULT_INJECT", rules.c_str(), 1);
  CmdResult r = run_cli(args);
  unsetenv("SHZ_FAULT_INJECT");
  return r;
}

pid_t spawn_injected(const std::string& rules, const std::vector<std::string>& args, const std::string& log) {
  setenv("SHZ_FAULT_INJECT", rules.c_str(), 1);
  const pid_t pid = spawn_cli(args, log);
  unsetenv("SHZ_FAULT_INJECT");
  return pid;
}

// Waits until the child stops itself (a STOP rule); false if it exits first.
bool wait_stopped(pid_t pid) {
  int st = 0;
  return waitpid(pid, &st, WUNTRACED) == pid && WIFSTOPPED(st);
}

json results(const std::string& dir) {
  if (!fs::exists(dir + "/results.json")) return json::object();
  return io::read_json(dir + "/results.json");
}

std::vector<std::string> checkpoints(const std::string& dir) {
  std::vector<std::string> v;
  if (!fs::exists(dir + "/checkpoints")) return v;
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints")) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}

bool has_temp_files(const std::string& dir) {
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (io::is_atomic_temp_name(e.path().filename().string())) return true;
  return false;
}

std::string no_space(const std::string& file) { return "shearzone: error: cannot write '" + file + "': No space left on device"; }
// Whether `out` reports the failed write of a checkpoint of `dir` on a full disk.
bool names_checkpoint(const std::string& out, const std::string& dir, const std::string& reason) {
  const std::string head = "shearzone: error: cannot write '" + dir + "/checkpoints/ckpt_";
  const auto k = out.find(head);
  const std::string tail = ".h5': " + reason;  // after the 12-digit step
  return k != std::string::npos && out.compare(k + head.size() + 12, tail.size(), tail) == 0;
}

std::size_t count_of(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto k = text.find(what); k != std::string::npos; k = text.find(what, k + 1)) ++n;
  return n;
}

// ------------------------------------------------------ a full tmpfs

TEST(FaultsSlow, FirstCheckpointOnASmallTmpfsFailsCleanly) {
  SmallTmpfs t(256 << 10);  // room for everything but a checkpoint (~1 MB)
  if (!t.mounted()) GTEST_SKIP() << t.why_not();
  const std::string dir = t / "run";
  const CmdResult r = run_cli("run " + tiny_config() + " --out " + dir + kRun);
  EXPECT_EQ(r.code, 1) << r.out;  // not 139: HDF5 used to crash at exit here
  EXPECT_TRUE(names_checkpoint(r.out, dir, "No space left on device")) << r.out;
  EXPECT_TRUE(checkpoints(dir).empty());
  EXPECT_FALSE(has_temp_files(dir));
  const json j = results(dir);
  EXPECT_EQ(j.value("status", ""), "failed") << j.dump();
  EXPECT_NE(j.value("status_message", "").find("No space left on device"), std::string::npos) << j.dump();
  const CmdResult info = run_cli("info " + dir);
  EXPECT_NE(info.out.find("state: failed"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("no checkpoint to resume from"), std::string::npos) << info.out;
}

TEST(FaultsSlow, SnapshotOnASmallTmpfsFailsCleanly) {
  SmallTmpfs t(64 << 10);  // a settling snapshot of the tiny cell is ~115 kB
  if (!t.mounted()) GTEST_SKIP() << t.why_not();
  const std::string dir = t / "run";
  const CmdResult r =
      run_cli("run " + tiny_config() + " --out " + dir + kRun + " --set output.settle_snapshot_interval=0.05");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(no_space(dir + "/snapshots/snap_000000.vtu")), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(dir + "/snapshots"));
  EXPECT_EQ(read_file(dir + "/snapshots.pvd").find("<DataSet"), std::string::npos);  // lists no missing file
  EXPECT_EQ(results(dir).value("status", ""), "failed");
}

// results.json is the first file the run creates after settling (without
// interval checkpoints): a tmpfs one page short of what the run had used
// when it got there fails exactly that write.
TEST(FaultsSlow, ResultsOnAFullTmpfsFailsCleanly) {
  SmallTmpfs t(8 << 20);
  if (!t.mounted()) GTEST_SKIP() << t.why_not();
  const std::vector<std::string> args = {"run", tiny_config(), "--quiet", "--threads", "1",
                                         "--set", "checkpoint.interval_s=1e6"};
  auto with_out = [&](const std::string& d) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", d});
    return a;
  };
  const std::string probe = t / "run_a", dir = t / "run_b", log = fresh_dir("results_probe") + ".log";
  const pid_t pid = spawn_injected("STOP:results.json", with_out(probe), log);
  ASSERT_TRUE(wait_stopped(pid)) << read_file(log);
  const std::size_t used = t.used_bytes();  // with the first page of results.json's temp file
  kill(pid, SIGKILL);
  wait_exit(pid);
  fs::remove_all(probe);
  fs::remove(log);
  ASSERT_TRUE(t.resize(used - 4096));
  const CmdResult r = run_cli("run " + tiny_config() + " --out " + dir + kRun + " --set checkpoint.interval_s=1e6");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find(no_space(dir + "/results.json")), std::string::npos) << r.out;
  // The failure cannot be recorded there either, and says so; `info` then
  // tells a run that ended without recording why.
  EXPECT_NE(r.out.find("warning: could not record status \"failed\" in results.json"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(dir + "/results.json"));
  EXPECT_NE(run_cli("info " + dir).out.find("state: died"), std::string::npos);
}

// The disk fills in the middle of the shear phase (the run stops itself half
// way through its first sample file, the test fills the tmpfs, the run goes
// on): the run ends with exit 1, its newest checkpoint is intact, and once
// there is space again the resume ends bit-identical to an uninterrupted run.
TEST(FaultsSlow, FullTmpfsInTheShearPhaseResumesBitIdenticalOnceThereIsSpace) {
  const std::string ref = reference_digest();
  ASSERT_FALSE(ref.empty());
  SmallTmpfs t(16 << 20);
  if (!t.mounted()) GTEST_SKIP() << t.why_not();
  const std::string dir = t / "run", log = fresh_dir("full_shear") + ".log";
  const pid_t pid =
      spawn_injected("STOP:samples/sample_", {"run", tiny_config(), "--out", dir, "--quiet", "--threads", "1"}, log);
  ASSERT_TRUE(wait_stopped(pid)) << read_file(log);
  ASSERT_GT(t.fill(), 0u);
  kill(pid, SIGCONT);
  EXPECT_EQ(wait_exit(pid), 1);
  const std::string out = read_file(log);
  fs::remove(log);
  EXPECT_NE(out.find(no_space(dir + "/samples/sample_000000.h5")), std::string::npos) << out;
  EXPECT_FALSE(has_temp_files(dir));
  const auto ck = checkpoints(dir);
  ASSERT_FALSE(ck.empty());
  EXPECT_NO_THROW(io::read_bundle_h5(dir + "/checkpoints/" + ck.back()));  // checksum verified
  EXPECT_EQ(results(dir).value("status", ""), "failed");
  t.unfill();
  const CmdResult r = run_cli("resume " + dir + kRun);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(digest_of(dir), ref);
  EXPECT_EQ(results(dir).value("status", ""), "finished");
}

// ---------------------------------------------------- injected errors

TEST(FaultsSlow, InjectedCheckpointFailureKeepsTheNewestAndResumes) {
  const std::string ref = reference_digest();
  const std::string dir = fresh_dir("inj_ckpt");
  // The first checkpoint is written, the second fails (a run writes at
  // least two: end of preparation, end of shearing).
  const CmdResult r = run_injected("ENOSPC:checkpoints/ckpt_:1", "run " + tiny_config() + " --out " + dir + kRun);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(names_checkpoint(r.out, dir, "No space left on device")) << r.out;
  const auto ck = checkpoints(dir);
  ASSERT_EQ(ck.size(), 1u);
  EXPECT_NO_THROW(io::read_bundle_h5(dir + "/checkpoints/" + ck[0]));
  EXPECT_EQ(results(dir).value("status", ""), "failed");
  const CmdResult res = run_cli("resume " + dir + kRun);
  ASSERT_EQ(res.code, 0) << res.out;
  EXPECT_EQ(digest_of(dir), ref);
}

TEST(FaultsSlow, InjectedSnapshotResultsAndTimeseriesFailuresNameFileAndReason) {
  {
    const std::string dir = fresh_dir("inj_snap");
    const CmdResult r = run_injected("EIO:snapshots/snap_", "run " + tiny_config() + " --out " + dir + kRun);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("cannot write '" + dir + "/snapshots/snap_000000.vtu': Input/output error"),
              std::string::npos)
        << r.out;
    EXPECT_TRUE(fs::is_empty(dir + "/snapshots"));
    EXPECT_EQ(results(dir).value("status", ""), "failed");
  }
  {
    const std::string dir = fresh_dir("inj_results");
    const CmdResult r = run_injected("EDQUOT:results.json", "run " + tiny_config() + " --out " + dir + kRun);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find("cannot write '" + dir + "/results.json': Disk quota exceeded"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("could not record status \"failed\""), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir + "/results.json"));
  }
  {
    const std::string dir = fresh_dir("inj_ts");
    const CmdResult r = run_injected("ENOSPC:timeseries.csv:20", "run " + tiny_config() + " --out " + dir + kRun);
    EXPECT_EQ(r.code, 1) << r.out;
    EXPECT_NE(r.out.find(no_space(dir + "/timeseries.csv")), std::string::npos) << r.out;
    EXPECT_EQ(results(dir).value("status", ""), "failed");
  }
}

// ---------------------------------------------- one process per directory

TEST(LocksSlow, OthersAreRefusedWhileARunHoldsItsDirectoryAndTheKernelReleasesIt) {
  const std::string dir = fresh_dir("lock_run");
  const std::string log = dir + ".log";
  const std::vector<std::string> run = {"run", tiny_config(), "--out", dir, "--quiet", "--threads", "1",
                                        "--set", "run.lambda_end=2"};
  const pid_t pid = spawn_cli(run, log);
  ASSERT_TRUE(wait_for_file(dir + "/results.json", pid, 300)) << read_file(log);
  const std::string holder = "is in use by process " + std::to_string(pid);
  const CmdResult forced = run_cli("run " + tiny_config() + " --out " + dir + " --force" + kRun);
  EXPECT_EQ(forced.code, 2) << forced.out;
  EXPECT_NE(forced.out.find(holder), std::string::npos) << forced.out;
  EXPECT_NE(forced.out.find("--force does not override a running process"), std::string::npos) << forced.out;
  for (const std::string& cmd : {"resume " + dir + kRun, "analyze " + dir}) {
    const CmdResult r = run_cli(cmd);
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find(holder), std::string::npos) << cmd << "\n" << r.out;
  }
  const CmdResult info = run_cli("info " + dir);
  EXPECT_NE(info.out.find("state: running (process " + std::to_string(pid)), std::string::npos) << info.out;
  // SIGTERM: a checkpoint, status "interrupted", the lock gone with the process.
  kill(pid, SIGTERM);
  const int code = wait_exit(pid);
  if (code == 0) GTEST_SKIP() << "the run finished before the signal";
  EXPECT_EQ(code, 130) << read_file(log);
  const std::string text = read_file(dir + "/log.txt");
  EXPECT_EQ(count_of(text, "shearzone run (source"), 1u);  // the refused ones wrote nothing
  EXPECT_EQ(count_of(text, "shearzone resume (source"), 0u);
  const json inter = json::parse(run_cli("info " + dir + " --json").out);
  EXPECT_EQ(inter["state"], "interrupted");
  EXPECT_EQ(inter["locked_by"], nullptr);
  EXPECT_NE(inter["status_message"].get<std::string>().find("resume with: shearzone resume " + dir),
            std::string::npos);
  // A resume killed with SIGKILL: no end recorded, the kernel dropped its lock.
  const pid_t again = spawn_cli({"resume", dir, "--quiet", "--threads", "1"}, log);
  const auto t0 = std::chrono::steady_clock::now();
  pid_t ended = 0;
  while (results(dir).value("status", "") != "running" && (ended = waitpid(again, nullptr, WNOHANG)) == 0 &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (ended == again) GTEST_SKIP() << "the resume ended before it was killed";
  kill(again, SIGKILL);
  if (wait_exit(again) == 0) GTEST_SKIP() << "the resume finished before the kill";
  EXPECT_EQ(json::parse(run_cli("info " + dir + " --json").out)["state"], "died");
  const CmdResult done = run_cli("resume " + dir + kRun);
  ASSERT_EQ(done.code, 0) << done.out;
  const CmdResult fin = run_cli("info " + dir);
  EXPECT_NE(fin.out.find("state: finished"), std::string::npos) << fin.out;
  EXPECT_NE(fin.out.find("final_state_digest: " + digest_of(dir)), std::string::npos) << fin.out;
}

std::string two_case_study(const std::string& dir) {
  fs::create_directories(dir);
  const std::string p = dir + "/s.toml";
  std::ofstream(p) << "base = \"" << tiny_config() << "\"\nout = \"" << dir
                   << "/study\"\nX = [0]\nseeds = [5, 6]\nset = [\"run.lambda_end=0.3\", "
                      "\"analysis.lambda_window=[0.1, 0.3]\"]\n";
  return p;
}

// Two studies on one study directory, started together: every case is run
// exactly once, by one of them, and both end well.
TEST(LocksSlow, TwoStudiesAtOnceRunEachCaseOnce) {
  const std::string dir = fresh_dir("two_studies");
  const std::string p = two_case_study(dir);
  const pid_t a = spawn_cli({"study", p, "--jobs", "1", "--threads", "1", "--no-plot"}, dir + "/a.log");
  const pid_t b = spawn_cli({"study", p, "--jobs", "1", "--threads", "1", "--no-plot"}, dir + "/b.log");
  EXPECT_EQ(wait_exit(a), 0) << read_file(dir + "/a.log");
  EXPECT_EQ(wait_exit(b), 0) << read_file(dir + "/b.log");
  for (const char* c : {"real_X0_s5", "real_X0_s6"}) {
    const std::string cd = dir + "/study/cases/" + c;
    EXPECT_FALSE(digest_of(cd).empty()) << c;
    EXPECT_EQ(count_of(read_file(cd + "/log.txt"), "shearzone run (source"), 1u) << c;
    EXPECT_EQ(count_of(read_file(cd + "/log.txt"), "shearzone resume (source"), 0u) << c;
  }
  const std::string slog = read_file(dir + "/study/study.log");
  EXPECT_EQ(count_of(slog, "starting case"), 2u) << slog;
  EXPECT_EQ(count_of(slog, "FAILED"), 0u) << slog;
}

// A case directory a hand-started run holds is left alone by the study,
// which names the run's process. (The run, with the case's own settings,
// stops itself in the middle of its first checkpoint, so it is still there.)
TEST(LocksSlow, StudySkipsACaseThatARunStartedByHandHolds) {
  const std::string dir = fresh_dir("study_busy");
  const std::string p = two_case_study(dir);
  const std::string cd = dir + "/study/cases/real_X0_s5";
  const pid_t run = spawn_injected("STOP:checkpoints/ckpt_",
                                   {"run", tiny_config(), "--out", cd, "--quiet", "--threads", "1", "--set",
                                    "run.lambda_end=0.3", "--set", "analysis.lambda_window=[0.1, 0.3]", "--set",
                                    "sample.X=0", "--set", "sample.case=\"real\"", "--set", "sample.seed=5"},
                                   dir + "/run.log");
  ASSERT_TRUE(wait_stopped(run)) << read_file(dir + "/run.log");
  const CmdResult st = run_cli("study " + p + " --jobs 1 --threads 1 --no-plot");
  kill(run, SIGKILL);
  wait_exit(run);
  EXPECT_EQ(st.code, 0) << st.out;
  EXPECT_NE(st.out.find("real_X0_s5 is being run by process " + std::to_string(run)), std::string::npos) << st.out;
  EXPECT_NE(st.out.find("left to another process"), std::string::npos) << st.out;
  EXPECT_EQ(count_of(read_file(cd + "/log.txt"), "shearzone run (source"), 1u);  // the study did not start it
  EXPECT_TRUE(digest_of(cd).empty());
  EXPECT_FALSE(digest_of(dir + "/study/cases/real_X0_s6").empty());
}

}  // namespace
}  // namespace shz::test
