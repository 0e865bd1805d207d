// Checkpoint/resume end to end (issue 4): SIGKILL, SIGTERM and a damaged
// newest checkpoint all resume to the bit-identical final state.
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <random>

#include "cli_harness.hpp"
#include "io/bundle_h5.hpp"
#include "io/source_version.hpp"

namespace shz::test {
namespace {

namespace fs = std::filesystem;

// The interrupted runs shear to lambda = 2 rather than the tiny cell's 0.4:
// that shear phase takes ~2.3 s on the machines of this work, where 0.4 took
// ~0.5 s and a signal 200-1 400 ms into it mostly came after the run had
// finished (the tests then skipped instead of testing the resume).
const char* const kInterruptedLambda = "2";

// The uninterrupted reference run to run.lambda_end = `lambda_end`, computed
// once per value and test process. Runs use one thread: ctest runs tests in
// parallel, and oversubscribed OpenMP threads spin; the digest is
// thread-count independent anyway.
const std::string& reference_digest(const std::string& lambda_end = "0.4") {
  static std::map<std::string, std::string> cache;
  auto it = cache.find(lambda_end);
  if (it == cache.end()) {
    const std::string dir = fresh_dir("ref" + lambda_end);
    const CmdResult r = run_cli("run " + tiny_config() + " --out " + dir + " --quiet --threads 1 --set run.lambda_end=" +
                                lambda_end);
    EXPECT_EQ(r.code, 0) << r.out;
    it = cache.emplace(lambda_end, digest_of(dir)).first;
  }
  return it->second;
}

// Starts a run to kInterruptedLambda, waits until it is shearing (the
// preparation checkpoint exists) plus `extra_ms`, then sends `sig`.
int interrupted_run(const std::string& dir, int sig, int extra_ms, std::string* out) {
  const std::string log = dir + ".log";
  const pid_t pid = spawn_cli({"run", tiny_config(), "--out", dir, "--quiet", "--threads", "1", "--set",
                               std::string("run.lambda_end=") + kInterruptedLambda},
                              log);
  const bool shearing = wait_for_file(dir + "/results.json", pid, 600);
  EXPECT_TRUE(shearing) << read_file(log);
  std::this_thread::sleep_for(std::chrono::milliseconds(extra_ms));
  kill(pid, sig);
  const int code = wait_exit(pid);
  if (out) *out = read_file(log);
  return code;
}

TEST(ResumeSlow, SigkillDuringShearResumesBitIdentical) {
  const std::string ref = reference_digest(kInterruptedLambda);
  ASSERT_FALSE(ref.empty());
  std::mt19937 rng(static_cast<unsigned>(getpid()));
  const int delay = 200 + static_cast<int>(rng() % 1200);  // a random moment of the shear phase
  const std::string dir = fresh_dir("kill");
  const int code = interrupted_run(dir, SIGKILL, delay, nullptr);
  if (code == 0) GTEST_SKIP() << "run finished before the kill (machine too fast for the delay)";
  EXPECT_EQ(code, 128 + SIGKILL);
  EXPECT_TRUE(digest_of(dir).empty());  // it really did not finish
  const CmdResult r = run_cli("resume " + dir + " --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(digest_of(dir), ref) << "kill after " << delay << " ms";
}

TEST(ResumeSlow, SigtermWritesCheckpointAndResumesIdentically) {
  const std::string ref = reference_digest(kInterruptedLambda);
  const std::string dir = fresh_dir("term");
  std::string out;
  const int code = interrupted_run(dir, SIGTERM, 300, &out);
  if (code == 0) GTEST_SKIP() << "run finished before the signal";
  EXPECT_EQ(code, 130) << out;
  EXPECT_NE(out.find("shearzone resume"), std::string::npos) << out;  // tells how to resume
  const CmdResult r = run_cli("resume " + dir + " --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(digest_of(dir), ref);
}

TEST(ResumeSlow, DamagedNewestCheckpointFallsBackToPrevious) {
  const std::string ref = reference_digest(kInterruptedLambda);
  const std::string dir = fresh_dir("corrupt");
  const int code = interrupted_run(dir, SIGTERM, 700, nullptr);
  if (code == 0) GTEST_SKIP() << "run finished before the signal";
  std::vector<fs::path> ck;
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints"))
    if (e.path().filename().string().rfind("ckpt_", 0) == 0) ck.push_back(e.path());
  std::sort(ck.begin(), ck.end());
  ASSERT_GE(ck.size(), 2u);
  {  // flip bytes in the middle of the newest checkpoint
    std::fstream f(ck.back(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(fs::file_size(ck.back()) / 2));
    const char junk[16] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
    f.write(junk, sizeof junk);
  }
  const CmdResult r = run_cli("resume " + dir + " --quiet --threads 1");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("unusable"), std::string::npos) << r.out;  // says it fell back
  EXPECT_EQ(digest_of(dir), ref);
}

TEST(ResumeSlow, ResumeRefusesPhysicsChangeButExtendsLambda) {
  const std::string dir = fresh_dir("extend");
  ASSERT_EQ(run_cli("run " + tiny_config() + " --out " + dir + " --quiet --threads 1 --set run.lambda_end=0.2").code, 0);
  const std::string before = read_file(dir + "/results.json");
  const CmdResult bad = run_cli("resume " + dir + " --quiet --threads 1 --set species.A.friction=0.3");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("species.A.friction"), std::string::npos) << bad.out;
  EXPECT_EQ(read_file(dir + "/results.json"), before);  // nothing touched
  // The build that ran it is recorded, in the results and the log.
  const std::string own = std::string("\"source_version\": \"") + io::source_version() + "\"";
  EXPECT_NE(before.find(own), std::string::npos) << before;
  EXPECT_NE(read_file(dir + "/log.txt").find(std::string("shearzone run (source ") + io::source_version() + ")"),
            std::string::npos);
  // A checkpoint that another build wrote still resumes, with a warning
  // naming both builds (bit-identity holds only under the same code).
  std::vector<fs::path> ck;
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints"))
    if (e.path().filename().string().rfind("ckpt_", 0) == 0) ck.push_back(e.path());
  ASSERT_FALSE(ck.empty());
  std::sort(ck.begin(), ck.end());
  DataBundle b = io::read_bundle_h5(ck.back().string());
  EXPECT_EQ(b.attrs.at("source_version"), io::source_version());
  b.attrs["source_version"] = "0123456789ab-other";
  io::write_bundle_h5(ck.back().string(), b);
  // Extending lambda_end continues the same trajectory: equal to a run to 0.4.
  const CmdResult ext = run_cli("resume " + dir + " --quiet --threads 1 --set run.lambda_end=0.4");
  ASSERT_EQ(ext.code, 0) << ext.out;
  EXPECT_NE(ext.out.find("written by source 0123456789ab-other; this build is source " +
                         std::string(io::source_version())),
            std::string::npos)
      << ext.out;
  EXPECT_EQ(digest_of(dir), reference_digest());
}

// The newest and the older checkpoint of a finished run in dir, rewritten by f.
void rewrite_checkpoints(const std::string& dir, const std::function<void(DataBundle&)>& f) {
  for (const auto& e : fs::directory_iterator(dir + "/checkpoints")) {
    if (e.path().filename().string().rfind("ckpt_", 0) != 0) continue;
    DataBundle b = io::read_bundle_h5(e.path().string());
    f(b);
    io::write_bundle_h5(e.path().string(), b);
  }
}

// A build that adds a config key changes every config's hash; a checkpoint
// whose stored config differs only by that key (at its default) resumes,
// one that differs in a physics key does not, and says which.
TEST(ResumeSlow, ACheckpointOfAnOlderSchemaResumesAndADifferentOneIsNamed) {
  const std::string dir = fresh_dir("schema");
  ASSERT_EQ(run_cli("run " + tiny_config() + " --out " + dir + " --quiet --threads 1 --set run.lambda_end=0.2").code, 0);
  const std::string saved = dir + "-saved";
  fs::remove_all(saved);
  fs::copy(dir, saved, fs::copy_options::recursive);
  // As an older build wrote it: no output.vtu_pieces_from line, another hash.
  rewrite_checkpoints(dir, [](DataBundle& b) {
    std::string t = b.attrs.at("config");
    const auto at = t.find("vtu_pieces_from");
    ASSERT_NE(at, std::string::npos);
    t.erase(at, t.find('\n', at) + 1 - at);
    b.attrs["config"] = t;
    b.attrs["config_hash"] = "0123456789abcdef";
  });
  const CmdResult ok = run_cli("resume " + dir + " --quiet --threads 1 --set run.lambda_end=0.4");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(digest_of(dir), reference_digest());  // the uninterrupted run to 0.4

  // Stored under other physics (species.A.friction 0.005 -> 0.3): refused, named.
  rewrite_checkpoints(saved, [](DataBundle& b) {
    std::string t = b.attrs.at("config");
    const auto at = t.find("friction = 0.005");
    ASSERT_NE(at, std::string::npos);
    t.replace(at, std::string("friction = 0.005").size(), "friction = 0.3");
    b.attrs["config"] = t;
    b.attrs["config_hash"] = "0123456789abcdef";
  });
  const std::string before = read_file(saved + "/results.json");
  const CmdResult bad = run_cli("resume " + saved + " --quiet --threads 1 --set run.lambda_end=0.4");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("written under a different configuration (differs in species.A.friction)"), std::string::npos)
      << bad.out;
  EXPECT_EQ(read_file(saved + "/results.json"), before);
}

}  // namespace
}  // namespace shz::test
