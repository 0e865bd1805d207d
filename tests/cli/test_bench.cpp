// `shearzone bench`: the report's fields, the cached bed (--state) and the
// LAMMPS export, on the tiny test cell.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "io/bundle_h5.hpp"
#include "io/source_version.hpp"

namespace fs = std::filesystem;
using namespace shz::test;

namespace {
nlohmann::json bench_json(const std::string& args, int& code) {
  const CmdResult r = run_cli("bench " + tiny_config() + " --json " + args);
  code = r.code;
  // --json prints one object on stdout; run_cli merges stderr, which stays
  // empty with --json except for errors.
  const auto b = r.out.find('{');
  if (r.code != 0 || b == std::string::npos) {
    ADD_FAILURE() << r.out;
    return {};
  }
  return nlohmann::json::parse(r.out.substr(b));
}
}  // namespace

TEST(BenchCommand, ReportsPhasesAndReusesTheBedAcrossThreadCounts) {
  const std::string dir = fresh_dir("bench");
  fs::create_directories(dir);
  const std::string state = dir + "/bed.h5";
  int code = -1;
  const nlohmann::json a = bench_json("--steps 200 --threads 1 --state " + state, code);
  ASSERT_EQ(code, 0);
  EXPECT_FALSE(a["bed"]["loaded_from_state"].get<bool>());
  EXPECT_TRUE(fs::exists(state));
  EXPECT_EQ(a["steps"].get<long>(), 200);
  EXPECT_EQ(a["threads"].get<int>(), 1);
  const long n = a["particles"].get<long>();
  EXPECT_GT(n, 50);
  EXPECT_GT(a["particle_steps_per_second"].get<double>(), 0);
  // The parts of a step add up to the measured step (other = the remainder,
  // never negative), to rounding.
  const auto& s = a["seconds_per_step"];
  const double parts = s["neighbour_search"].get<double>() + s["contacts"].get<double>() + s["walls"].get<double>() +
                       s["integration"].get<double>() + s["other"].get<double>();
  EXPECT_NEAR(parts, s["total"].get<double>(), 1e-9 + 1e-9 * s["total"].get<double>());
  for (const char* k : {"neighbour_search", "contacts", "walls", "integration", "other"}) EXPECT_GE(s[k].get<double>(), 0) << k;
  // A settled bed: every particle has neighbours in the list, most touch.
  EXPECT_GT(a["neighbours_per_particle"].get<double>(), a["contacts_per_particle"].get<double>());
  EXPECT_GT(a["contacts_per_particle"].get<double>(), 2.0);
  EXPECT_LT(a["engine_bytes_per_particle"].get<double>(), 1024.0);  // issue #6's memory target
  // The prefetch was timed both ways before the timed steps (untimed, on
  // the bed, which was then restored), so its decision holds for all of them.
  EXPECT_TRUE(a["prefetch"]["tuned"].get<bool>());
  EXPECT_GT(a["prefetch"]["trial_seconds_on"].get<double>(), 0.0);
  EXPECT_GT(a["prefetch"]["trial_seconds_off"].get<double>(), 0.0);

  // Same bed from the file on 2 threads: identical trajectory (determinism
  // across thread counts, SPEC/DEVELOPERS).
  const nlohmann::json b = bench_json("--steps 200 --threads 2 --state " + state, code);
  ASSERT_EQ(code, 0);
  EXPECT_TRUE(b["bed"]["loaded_from_state"].get<bool>());
  EXPECT_EQ(b["particles"].get<long>(), n);
  EXPECT_EQ(b["digest"].get<std::string>(), a["digest"].get<std::string>());
  // The bed's digest: the same bed both times, and not the state 200 steps on.
  EXPECT_EQ(b["bed"]["digest"].get<std::string>(), a["bed"]["digest"].get<std::string>());
  EXPECT_NE(a["bed"]["digest"].get<std::string>(), a["digest"].get<std::string>());
  // Which build timed it and which prepared the bed (this one, both times).
  EXPECT_EQ(a["source_version"].get<std::string>(), shz::io::source_version());
  EXPECT_EQ(b["bed"]["prepared_by"].get<std::string>(), shz::io::source_version());
  fs::remove_all(dir);
}

TEST(BenchCommand, ABedOfOtherCodeIsUsedWithANote) {
  const std::string dir = fresh_dir("bench_source");
  fs::create_directories(dir);
  const std::string state = dir + "/bed.h5";
  int code = -1;
  bench_json("--steps 0 --state " + state, code);
  ASSERT_EQ(code, 0);
  const CmdResult same = run_cli("bench " + tiny_config() + " --steps 10 --state " + state);
  ASSERT_EQ(same.code, 0) << same.out;
  EXPECT_EQ(same.out.find("prepared by source"), std::string::npos) << same.out;
  // The same bed as if another build had prepared it: still used, with a
  // note naming both builds, and named in the JSON.
  shz::DataBundle bed = shz::io::read_bundle_h5(state);
  bed.attrs["bed/source_version"] = "0123456789ab-other";
  shz::io::write_bundle_h5(state, bed);
  const CmdResult other = run_cli("bench " + tiny_config() + " --steps 10 --state " + state);
  ASSERT_EQ(other.code, 0) << other.out;
  EXPECT_NE(other.out.find("prepared by source 0123456789ab-other, this build is " +
                           std::string(shz::io::source_version())),
            std::string::npos)
      << other.out;
  const nlohmann::json j = bench_json("--steps 10 --state " + state, code);
  ASSERT_EQ(code, 0);
  EXPECT_TRUE(j["bed"]["loaded_from_state"].get<bool>());
  EXPECT_EQ(j["bed"]["prepared_by"].get<std::string>(), "0123456789ab-other");
  fs::remove_all(dir);
}

TEST(VersionFlag, NamesTheSource) {
  const CmdResult r = run_cli("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find(std::string("shearzone 0.1.0 (source ") + shz::io::source_version() + ")"), std::string::npos)
      << r.out;
}

TEST(BenchCommand, RefusesAStateOfAnotherConfigAndKeepsIt) {
  const std::string dir = fresh_dir("bench_state");
  fs::create_directories(dir);
  const std::string state = dir + "/bed.h5";
  int code = -1;
  bench_json("--steps 0 --state " + state, code);
  ASSERT_EQ(code, 0);
  const auto size = fs::file_size(state);
  const auto mtime = fs::last_write_time(state);
  const CmdResult r = run_cli("bench " + tiny_config() + " --steps 10 --set sample.seed=6 --state " + state);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("another configuration"), std::string::npos) << r.out;
  EXPECT_EQ(fs::file_size(state), size);
  EXPECT_EQ(fs::last_write_time(state), mtime);
  fs::remove_all(dir);
}

TEST(BenchCommand, ABedOfAnOlderSchemaServesTheSamePhysics) {
  // An older build wrote the bed: its resolved config lacks a key added since
  // (analysis.blocks stands in for one) and its stored hash is that build's.
  // The physics is the same, so the bed is used; a physics change is named.
  const std::string dir = fresh_dir("bench_schema");
  fs::create_directories(dir);
  const std::string state = dir + "/bed.h5";
  int code = -1;
  bench_json("--steps 0 --state " + state, code);
  ASSERT_EQ(code, 0);
  shz::DataBundle bed = shz::io::read_bundle_h5(state);
  std::string& text = bed.attrs.at("bench/config");
  const std::size_t at = text.find("\nblocks = ");
  ASSERT_NE(at, std::string::npos) << text;
  text.erase(at, text.find('\n', at + 1) - at);
  bed.attrs["bench/bed_hash"] = "0000000000000000";
  shz::io::write_bundle_h5(state, bed);
  const nlohmann::json j = bench_json("--steps 10 --state " + state, code);
  ASSERT_EQ(code, 0);
  EXPECT_TRUE(j["bed"]["loaded_from_state"].get<bool>());
  const CmdResult r = run_cli("bench " + tiny_config() + " --steps 10 --set sample.seed=6 --state " + state);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("another configuration (differs in sample.seed)"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

TEST(BenchCommand, WritesTheFullCellForLammps) {
  const std::string dir = fresh_dir("bench_lammps");
  fs::create_directories(dir);
  const std::string data = dir + "/bed.data";
  int code = -1;
  const nlohmann::json a = bench_json("--steps 0 --write-lammps " + data, code);
  ASSERT_EQ(code, 0);
  // tiny.toml is a 90-degree wedge: the data file holds 4 rotated copies.
  const std::string text = read_file(data);
  const std::string want = std::to_string(4 * a["particles"].get<long>()) + " atoms\n";
  EXPECT_NE(text.find(want), std::string::npos) << text.substr(0, 300);
  const std::string params = read_file(data + ".params");
  EXPECT_NE(params.find("variable dt equal"), std::string::npos);
  EXPECT_NE(params.find("variable Rs equal 0.02"), std::string::npos);
  fs::remove_all(dir);
}

// --kernel and SHZ_PAIR_KERNEL choose the pair loop's SIMD width: any choice
// gives the same trajectory (engine/pair_kernel.hpp); bad names stop the
// command with exit 2 and a message naming the value.
TEST(BenchCommand, KernelChoiceKeepsTheDigestAndBadNamesFail) {
  const std::string dir = fresh_dir("bench_kernel");
  fs::create_directories(dir);
  const std::string state = dir + "/bed.h5";
  int code = -1;
  const nlohmann::json a = bench_json("--steps 150 --threads 1 --kernel scalar --state " + state, code);
  ASSERT_EQ(code, 0);
  EXPECT_EQ(a["kernel"].get<std::string>(), "scalar");
  const nlohmann::json b = bench_json("--steps 150 --threads 2 --kernel auto --state " + state, code);
  ASSERT_EQ(code, 0);
  EXPECT_NE(b["kernel"].get<std::string>(), "auto");  // resolved to a width
  EXPECT_EQ(b["digest"].get<std::string>(), a["digest"].get<std::string>());

  const CmdResult bad = run_cli("bench " + tiny_config() + " --steps 10 --kernel avx1024 --state " + state);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("avx1024"), std::string::npos) << bad.out;
  setenv("SHZ_PAIR_KERNEL", "bogus", 1);
  const CmdResult env = run_cli("bench " + tiny_config() + " --steps 10 --state " + state);
  unsetenv("SHZ_PAIR_KERNEL");
  EXPECT_EQ(env.code, 2);
  EXPECT_NE(env.out.find("SHZ_PAIR_KERNEL"), std::string::npos) << env.out;
  EXPECT_NE(env.out.find("bogus"), std::string::npos) << env.out;
  EXPECT_TRUE(fs::exists(state));  // nothing lost
  fs::remove_all(dir);
}

TEST(BenchCommand, RejectsNegativeSteps) {
  const CmdResult r = run_cli("bench " + tiny_config() + " --steps -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("--steps"), std::string::npos) << r.out;
}

// Thread binding asked for by the user (OMP_PROC_BIND, OMP_PLACES) keeps
// every CPU: libgomp binds the starting thread to the first place as it
// loads, and shearzone's re-execution (io/runtime_env.hpp) used to inherit
// that one CPU as its whole mask, so both threads ran on CPU 0 ("cores" is
// omp_get_num_procs(), the CPUs of the re-executed process's mask). Needs
// a machine with 2 CPUs or more.
TEST(BenchCommand, ThreadBindingKeepsEveryCpu) {
  const std::string dir = fresh_dir("bench_bind");
  fs::create_directories(dir);
  const std::string state = dir + "/bed.h5";
  int code = -1;
  const nlohmann::json plain = bench_json("--steps 20 --threads 2 --state " + state, code);
  ASSERT_EQ(code, 0);
  const int cores = plain["cores"].get<int>();
  if (cores < 2) GTEST_SKIP() << "one CPU: binding cannot narrow the mask";
  setenv("OMP_PROC_BIND", "true", 1);
  setenv("OMP_PLACES", "cores", 1);
  const nlohmann::json bound = bench_json("--steps 20 --threads 2 --state " + state, code);
  unsetenv("OMP_PROC_BIND");
  unsetenv("OMP_PLACES");
  ASSERT_EQ(code, 0);
  EXPECT_EQ(bound["cores"].get<int>(), cores);
  EXPECT_EQ(bound["digest"].get<std::string>(), plain["digest"].get<std::string>());
  fs::remove_all(dir);
}
