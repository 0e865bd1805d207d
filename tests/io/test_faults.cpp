// Faults that must not lose work (issue 31): writers on a full filesystem
// (a small tmpfs of the test's own, where it may mount one) and with injected
// errors (SHZ_FAULT_INJECT, everywhere), and the run directory's lock.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "io/atomic_file.hpp"
#include "io/bundle_h5.hpp"
#include "io/csv_writer.hpp"
#include "io/file_lock.hpp"
#include "io/json_io.hpp"
#include "io/run_directory.hpp"
#include "small_tmpfs.hpp"

namespace fs = std::filesystem;
using namespace shz;
using namespace shz::io;
using shz::test::SmallTmpfs;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void spit(const std::string& path, const std::string& s) { std::ofstream(path, std::ios::binary) << s; }

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

bool has_temp_files(const fs::path& d) {
  for (const auto& e : fs::recursive_directory_iterator(d))
    if (is_atomic_temp_name(e.path().filename().string())) return true;
  return false;
}

std::string fresh_dir(const std::string& tag) {
  std::random_device rd;
  const fs::path p = fs::temp_directory_path() / ("shz_faults_" + tag + "_" + std::to_string(::getpid()) + "_" +
                                                  std::to_string(rd()));
  fs::create_directories(p);
  return p.string();
}

// A bundle of about `mib` MiB.
DataBundle bundle_of(double mib, double value = 1.0) {
  DataBundle b;
  b.f64["state/x"].assign(static_cast<std::size_t>(mib * 1048576 / 8), value);
  b.i64["state/ids"] = {1, 2, 3};
  b.attrs["what"] = "test";
  return b;
}

// SHZ_FAULT_INJECT set for one test, and cleared after it.
class FaultInjection : public ::testing::Test {
 protected:
  void inject(const std::string& rules) {
    setenv("SHZ_FAULT_INJECT", rules.c_str(), 1);
    reload_fault_injection();
  }
  void TearDown() override {
    unsetenv("SHZ_FAULT_INJECT");
    reload_fault_injection();
  }
};

}  // namespace

// ------------------------------------------------------ a full filesystem

TEST(FullDisk, AtomicWriteNamesFileAndReasonAndKeepsOldContent) {
  SmallTmpfs t(256 << 10);
  if (!t.mounted()) GTEST_SKIP() << t.why_not();
  const std::string p = t / "results.json";
  write_file_atomic(p, "old\n");
  ASSERT_GT(t.fill(), 0u);
  const std::string msg = error_of([&] { write_file_atomic(p, std::string(100000, 'n')); });
  EXPECT_EQ(msg, "cannot write '" + p + "': No space left on device");
  EXPECT_EQ(slurp(p), "old\n");
  EXPECT_FALSE(has_temp_files(t.dir()));
}

TEST(FullDisk, Hdf5WriteFailsCleanlyKeepsTheOldFileAndWorksAgainWithSpace) {
  SmallTmpfs t(2 << 20);
  if (!t.mounted()) GTEST_SKIP() << t.why_not();
  const std::string old_ckpt = t / "ckpt_1.h5", new_ckpt = t / "ckpt_2.h5";
  write_bundle_h5(old_ckpt, bundle_of(0.5, 1.0));
  t.fill();
  // A runtime_error naming the file and the OS reason, not BundleCorrupt,
  // and no crash later (HDF5 used to segfault at exit after this).
  try {
    write_bundle_h5(new_ckpt, bundle_of(1.0, 2.0));
    ADD_FAILURE() << "the write on a full filesystem succeeded";
  } catch (const BundleCorrupt& e) {
    ADD_FAILURE() << "a write failure reported as damage: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + new_ckpt + "': No space left on device");
  }
  EXPECT_FALSE(fs::exists(new_ckpt));
  EXPECT_FALSE(has_temp_files(t.dir()));
  EXPECT_EQ(read_bundle_h5(old_ckpt).doubles("state/x").front(), 1.0);  // intact, checksum verified
  t.unfill();
  write_bundle_h5(new_ckpt, bundle_of(1.0, 2.0));
  EXPECT_EQ(read_bundle_h5(new_ckpt).doubles("state/x").back(), 2.0);
}

TEST(FullDisk, CsvRowNamesFileAndReason) {
  SmallTmpfs t(64 << 10);
  if (!t.mounted()) GTEST_SKIP() << t.why_not();
  const std::string p = t / "timeseries.csv";
  CsvWriter w(p, {"t", "x"});
  t.fill();
  // Rows go on into the file's last page; the first that needs a new one fails.
  std::string msg = "(no error)";
  for (int i = 0; i < 1000 && msg == "(no error)"; ++i) msg = error_of([&] { w.row({double(i), 1.0 / 3.0}); });
  EXPECT_EQ(msg, "cannot write '" + p + "': No space left on device");
}

// ------------------------------------------------------- injected faults

TEST_F(FaultInjection, AtomicWritesFailWithTheInjectedErrorAfterSkip) {
  const std::string d = fresh_dir("inject");
  const std::string victim = d + "/victim.json", other = d + "/other.json";
  spit(victim, "old");
  inject("EIO:victim:2");
  write_file_atomic(victim, "one");
  write_file_atomic(victim, "two");
  EXPECT_EQ(error_of([&] { write_file_atomic(victim, "three"); }), "cannot write '" + victim + "': Input/output error");
  EXPECT_EQ(error_of([&] { write_file_atomic(victim, "four"); }), "cannot write '" + victim + "': Input/output error");
  EXPECT_EQ(slurp(victim), "two");
  write_file_atomic(other, "fine");
  EXPECT_EQ(slurp(other), "fine");
  inject("EDQUOT:victim");
  EXPECT_EQ(error_of([&] { write_file_atomic(victim, "x"); }), "cannot write '" + victim + "': Disk quota exceeded");
  EXPECT_FALSE(has_temp_files(d));
  fs::remove_all(d);
}

TEST_F(FaultInjection, Hdf5AndCsvWritesNameTheFile) {
  const std::string d = fresh_dir("inject_h5");
  inject("ENOSPC:ckpt_,ENOSPC:rows.csv:2");
  EXPECT_EQ(error_of([&] { write_bundle_h5(d + "/ckpt_7.h5", bundle_of(0.01)); }),
            "cannot write '" + d + "/ckpt_7.h5': No space left on device");
  EXPECT_FALSE(fs::exists(d + "/ckpt_7.h5"));
  {
    CsvWriter w(d + "/rows.csv", {"t", "x"});
    w.row({1, 2});
    w.row({2, 3});
    EXPECT_EQ(error_of([&] { w.row({3, 4}); }), "cannot write '" + d + "/rows.csv': No space left on device");
  }
  // Half a row landed, as on a real full disk; a resume's truncation drops it.
  const std::string torn = slurp(d + "/rows.csv");
  EXPECT_EQ(torn.substr(0, 14), "t,x\n1,2\n2,3\n3,");
  EXPECT_NE(torn.back(), '\n');
  unsetenv("SHZ_FAULT_INJECT");
  reload_fault_injection();
  EXPECT_EQ(CsvWriter::truncate_rows_after(d + "/rows.csv", 10), 2u);
  EXPECT_EQ(slurp(d + "/rows.csv"), "t,x\n1,2\n2,3\n");
  fs::remove_all(d);
}

TEST_F(FaultInjection, BadRulesAreRefusedNamingTheVariable) {
  for (const char* bad : {"ENOSPC", "EFOO:x", "EIO::1", "EIO:x:-1", "EIO:x:y"}) {
    setenv("SHZ_FAULT_INJECT", bad, 1);
    const std::string msg = error_of([] { reload_fault_injection(); });
    EXPECT_NE(msg.find("SHZ_FAULT_INJECT='" + std::string(bad) + "'"), std::string::npos) << msg;
  }
}

TEST(AtomicTempName, MatchesOnlyTheWritersTempFiles) {
  EXPECT_TRUE(is_atomic_temp_name("ckpt_000000012318.h5.tmp.4242"));
  EXPECT_TRUE(is_atomic_temp_name("results.json.tmp.1"));
  EXPECT_FALSE(is_atomic_temp_name("notes.tmp.txt"));
  EXPECT_FALSE(is_atomic_temp_name("results.json.tmp."));
  EXPECT_FALSE(is_atomic_temp_name(".tmp.12"));
  EXPECT_FALSE(is_atomic_temp_name("results.json"));
}

// ------------------------------------------------------------------ locks

namespace {

// A child process that takes `path`'s lock (or, with `run_dir`, creates that
// run directory) and holds it until killed. Returns its pid once it holds it.
pid_t holder_process(const std::string& path, bool run_dir) {
  int p[2];
  if (::pipe(p) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(p[0]);
    try {
      if (run_dir) {
        static RunDirectory d = RunDirectory::create(path, false, "test holder");
      } else {
        static FileLock l = FileLock::acquire(path, "test holder");
      }
    } catch (...) {
      _exit(3);
    }
    const char ok = 'k';
    (void)!::write(p[1], &ok, 1);
    for (;;) ::pause();
  }
  ::close(p[1]);
  char c = 0;
  const bool ready = ::read(p[0], &c, 1) == 1;
  ::close(p[0]);
  if (!ready) {
    ::waitpid(pid, nullptr, 0);
    return -1;
  }
  return pid;
}

void kill_and_reap(pid_t pid) {
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

}  // namespace

TEST(FileLock, AnotherProcessIsNamedAndTheKernelDropsTheLockOnSigkill) {
  const std::string d = fresh_dir("lock");
  const std::string p = d + "/x.lock";
  const pid_t child = holder_process(p, false);
  ASSERT_GT(child, 0);
  try {
    (void)FileLock::acquire(p, "second");
    ADD_FAILURE() << "a held lock was taken twice";
  } catch (const LockBusy& e) {
    EXPECT_EQ(e.holder.pid, child);
    EXPECT_EQ(e.holder.command, "test holder");
    EXPECT_NE(std::string(e.what()).find("process " + std::to_string(child)), std::string::npos) << e.what();
  }
  const LockProbe held = FileLock::probe(p);
  EXPECT_EQ(held.state, LockProbe::Held);
  EXPECT_FALSE(held.mine);
  EXPECT_EQ(held.holder.pid, child);
  kill_and_reap(child);
  EXPECT_EQ(FileLock::probe(p).state, LockProbe::Free);
  const FileLock mine = FileLock::acquire(p, "second");
  EXPECT_TRUE(mine.held());
  const auto rec = nlohmann::json::parse(slurp(p));
  EXPECT_EQ(rec["pid"], static_cast<long>(::getpid()));
  EXPECT_EQ(rec["command"], "second");
  fs::remove_all(d);
}

TEST(FileLock, OneProcessSharesItsLockAndReleasesItWithTheLastOwner) {
  const std::string d = fresh_dir("lock_self");
  const std::string p = d + "/x.lock";
  EXPECT_EQ(FileLock::probe(p).state, LockProbe::Free);  // no file yet
  {
    const FileLock a = FileLock::acquire(p, "a");
    {
      const FileLock b = FileLock::acquire(p, "b");
      EXPECT_TRUE(a.held() && b.held());
    }
    const LockProbe pr = FileLock::probe(p);
    EXPECT_EQ(pr.state, LockProbe::Held);
    EXPECT_TRUE(pr.mine);
  }
  EXPECT_EQ(FileLock::probe(p).state, LockProbe::Free);
  fs::remove_all(d);
}

TEST(RunDirectoryLock, HeldDirectoryIsRefusedEvenWithForceAndLeftUntouched) {
  const std::string d = fresh_dir("rundir");
  const std::string run = d + "/run";
  const pid_t child = holder_process(run, true);
  ASSERT_GT(child, 0);
  spit(run + "/config.toml", "x");
  spit(run + "/log.txt", "kept\n");
  for (bool force : {false, true}) {
    const std::string msg = error_of([&] { RunDirectory::create(run, force); });
    EXPECT_NE(msg.find("run directory '" + run + "' is in use by process " + std::to_string(child)), std::string::npos)
        << msg;
    EXPECT_EQ(msg.find("--force does not override") != std::string::npos, force) << msg;
  }
  EXPECT_THROW(RunDirectory::open_for_writing(run, "resume"), LockBusy);
  EXPECT_EQ(slurp(run + "/config.toml"), "x");  // --force removed nothing
  EXPECT_EQ(slurp(run + "/log.txt"), "kept\n");
  const RunStatus st = RunDirectory::status(run);
  EXPECT_EQ(st.state, "running");
  EXPECT_EQ(st.lock.holder.pid, child);
  kill_and_reap(child);
  EXPECT_EQ(RunDirectory::status(run).state, "died");  // config.toml, no end recorded, no holder
  EXPECT_NO_THROW(RunDirectory::open_for_writing(run, "resume"));
  fs::remove_all(d);
}

TEST(RunDirectoryLock, LockHolderRemovesTempFilesOfAKilledWriter) {
  const std::string d = fresh_dir("stale");
  fs::create_directories(d + "/checkpoints");
  fs::create_directories(d + "/samples");
  for (const char* f : {"checkpoints/ckpt_000000000100.h5.tmp.999", "results.json.tmp.12",
                        "samples/sample_000001.h5.tmp.7", "notes.tmp.txt", "checkpoints/ckpt_000000000050.h5"})
    spit(d + "/" + f, "x");
  const RunDirectory rd = RunDirectory::open_for_writing(d, "resume");
  for (const char* gone : {"checkpoints/ckpt_000000000100.h5.tmp.999", "results.json.tmp.12",
                           "samples/sample_000001.h5.tmp.7"})
    EXPECT_FALSE(fs::exists(d + "/" + gone)) << gone;
  for (const char* kept : {"notes.tmp.txt", "checkpoints/ckpt_000000000050.h5"})
    EXPECT_TRUE(fs::exists(d + "/" + kept)) << kept;
  fs::remove_all(d);
}

TEST(RunDirectoryStatus, RecordedStatusAndLockGiveTheState) {
  const std::string d = fresh_dir("status");
  EXPECT_EQ(RunDirectory::status(d).state, "not started");
  const RunDirectory rd = RunDirectory::open(d);
  spit(d + "/config.toml", "x");
  EXPECT_EQ(RunDirectory::status(d).state, "died");  // a run that never got past its preparation
  for (const char* s : {"finished", "interrupted", "failed"}) {
    rd.record_status(s, std::string("why ") + s);
    const RunStatus st = RunDirectory::status(d);
    EXPECT_EQ(st.state, s);
    EXPECT_EQ(st.recorded, s);
    EXPECT_EQ(st.message, std::string("why ") + s);
  }
  rd.record_status("running", "");
  EXPECT_EQ(RunDirectory::status(d).state, "died");
  {
    const RunDirectory mine = RunDirectory::open_for_writing(d, "run");
    EXPECT_EQ(RunDirectory::status(d).state, "running");
  }
  // A run from before the status was recorded: its digest says finished.
  write_json_atomic(d + "/results.json", {{"final_state_digest", "0123456789abcdef"}});
  EXPECT_EQ(RunDirectory::status(d).state, "finished");
  // The status merges into results.json without touching the rest.
  rd.record_status("failed", "disk full");
  const auto j = read_json(d + "/results.json");
  EXPECT_EQ(j["final_state_digest"], "0123456789abcdef");
  EXPECT_EQ(j["status"], "failed");
  fs::remove_all(d);
}
