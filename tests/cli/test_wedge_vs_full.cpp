// A 90-degree wedge with rotational periodicity and the full cell give the
// same statistics for a short sheared run (SPEC §3: "results must agree with
// the full cell within error").
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "cli_harness.hpp"

namespace shz::test {
namespace {

struct Fields {
  std::vector<std::string> cols;
  std::vector<std::vector<double>> rows;
  int col(const std::string& prefix) const {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k].rfind(prefix + "[", 0) == 0 || cols[k] == prefix) return static_cast<int>(k);
    return -1;
  }
};

Fields read_csv(const std::string& path) {
  Fields f;
  std::istringstream in(read_file(path));
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) f.cols.push_back(c);
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> row;
    for (std::string c; std::getline(ls, c, ',');) row.push_back(c.empty() ? NAN : std::strtod(c.c_str(), nullptr));
    f.rows.push_back(row);
  }
  return f;
}

double json_number(const std::string& json, const std::string& key) {
  const auto k = json.find("\"" + key + "\"");
  return k == std::string::npos ? NAN : std::strtod(json.c_str() + json.find(':', k) + 1, nullptr);
}

// omega/omega_o averaged over 8 < z < 12 mm, in 4 mm radial bins.
std::map<int, double> omega_profile(const std::string& dir) {
  const Fields f = read_csv(dir + "/fields.csv");
  const int cr = f.col("r"), cz = f.col("z"), co = f.col("omega");
  std::map<int, std::pair<double, int>> acc;
  for (const auto& row : f.rows) {
    const double r = row[cr], z = row[cz], w = row[co];
    if (z < 0.008 || z > 0.012 || !std::isfinite(w) || r < 0.008 || r > 0.028) continue;
    auto& a = acc[static_cast<int>(r / 0.004)];
    a.first += w / 0.52;
    a.second += 1;
  }
  std::map<int, double> out;
  for (const auto& [k, a] : acc) out[k] = a.first / a.second;
  return out;
}

TEST(WedgeVsFullSlow, SameShearProfileAndFillingHeight) {
  // Frictional soft particles (case E_real_mu_hard: mu = 0.2): the band forms
  // within the short window. (With mu = 0.005 the slippery core spins up
  // slowly and erratically during the first radian, and such a short run
  // compares start-up transients, not statistics; see docs/presets.md.)
  const std::string wedge = fresh_dir("wedge90"), full = fresh_dir("full360");
  const std::string common = " --quiet --threads 1 --set sample.case=E_real_mu_hard";
  ASSERT_EQ(run_cli("run " + tiny_config() + " --out " + wedge + common).code, 0);
  const CmdResult r = run_cli("run " + tiny_config() + " --out " + full + common + " --set cell.wedge_angle=360");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string jw = read_file(wedge + "/results.json"), jf = read_file(full + "/results.json");
  // Four times the particles in the full cell (Table 1 counts scaled by floor area).
  EXPECT_NEAR(json_number(jf, "total") / json_number(jw, "total"), 4.0, 0.25);
  // Filling height: same packing physics; 3 % covers the random surface of a
  // ~1000-particle wedge (about a tenth of a diameter).
  EXPECT_NEAR(json_number(jw, "filling_height"), json_number(jf, "filling_height"),
              0.03 * json_number(jf, "filling_height"));
  const auto pw = omega_profile(wedge), pf = omega_profile(full);
  ASSERT_GE(pw.size(), 4u);
  for (const auto& [bin, w] : pw) {
    ASSERT_TRUE(pf.count(bin));
    // Co-rotating core, shear zone and still outside must agree. Measured
    // differences up to 0.11 between the two random packings after this
    // short window (5 samples over lambda 0.2-0.4, a developing band); 0.15
    // allows that scatter; the profile spans 0 to ~0.95, so a periodic
    // boundary that lost or doubled contacts would show far larger gaps.
    EXPECT_NEAR(w, pf.at(bin), 0.15) << "r bin " << bin * 4 << "-" << bin * 4 + 4 << " mm";
    std::printf("r %2d-%2d mm: wedge %.3f full %.3f\n", bin * 4, bin * 4 + 4, w, pf.at(bin));
  }
}

}  // namespace
}  // namespace shz::test
