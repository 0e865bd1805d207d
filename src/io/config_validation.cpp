#include "io/config_validation.hpp"

#include <cmath>

#include "io/config_loader.hpp"
#include "io/config_schema.hpp"
#include "io/config_text.hpp"

namespace shz::io::detail {

namespace {

class Checker {
 public:
  Checker(const SimConfig& c, const Origins& o, const std::string& source) : c_(c), o_(o), source_(source) {}

  // "where: key: shown (= SI) problem" — the value as the user wrote it, and
  // its SI form when that differs, so "'80 mm' (= 0.08 m)" explains itself.
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    const schema::Field* f = schema::find(key);
    const std::string si = f ? schema::value_text(*f, c_) + unit_suffix(*f) : "?";
    const auto it = o_.find(key);
    std::string msg;
    if (it == o_.end()) {
      msg = source_ + ": " + key + ": " + si + " (default) " + problem;
    } else {
      std::string shown = it->second.shown;
      // Unit strings get their SI form; numbers already are SI.
      if (f && !it->second.keyword && !shown.empty() && shown.front() == '\'') shown += " (= " + si + ")";
      msg = it->second.where + ": " + key + ": " + shown + " " + problem;
    }
    throw ConfigError(msg);
  }

  void require(bool ok, const std::string& key, const std::string& problem) const {
    if (!ok) fail(key, problem);
  }

  // A rule between two keys: blame the one the user set (the default of the
  // other is not what they need to change), `a` when both or neither were set.
  void require_pair(bool ok, const std::string& a, const std::string& problem_a, const std::string& b,
                    const std::string& problem_b) const {
    if (ok) return;
    if (!is_set(a) && is_set(b)) fail(b, problem_b);
    fail(a, problem_a);
  }

  bool is_set(const std::string& key) const { return o_.count(key) > 0; }
  // True when the user gave a number for a key that also takes a keyword; the
  // struct's sentinel for "auto" must then not be reachable by a number.
  bool number_given(const std::string& key) const {
    const auto it = o_.find(key);
    return it != o_.end() && !it->second.keyword;
  }
  std::string si(const std::string& key) const {
    const schema::Field* f = schema::find(key);
    return f ? schema::value_text(*f, c_) + unit_suffix(*f) : "?";
  }

 private:
  static std::string unit_suffix(const schema::Field& f) {
    return f.unit.empty() || f.kind != schema::Kind::Number ? "" : " " + f.unit;
  }
  const SimConfig& c_;
  const Origins& o_;
  const std::string& source_;
};

void check_species(const Checker& k, const Species& s, const std::string& p) {
  k.require(s.diameter > 0, p + "diameter", "must be > 0");
  k.require(s.polydispersity >= 0 && s.polydispersity < 0.5, p + "polydispersity", "must be in [0, 0.5)");
  k.require(s.density > 0, p + "density", "must be > 0");
  k.require(s.material.youngs_modulus > 0, p + "youngs_modulus", "must be > 0");
  k.require(s.material.poisson_ratio >= 0 && s.material.poisson_ratio < 0.5, p + "poisson_ratio",
            "must be in [0, 0.5)");
  k.require(s.material.friction >= 0, p + "friction", "must be >= 0");
}

}  // namespace

void validate(const SimConfig& c, const Origins& origins, const std::string& source) {
  const Checker k(c, origins, source);

  const auto& cell = c.cell;
  k.require(cell.outer_radius > 0, "cell.outer_radius", "must be > 0");
  k.require(cell.split_radius > 0, "cell.split_radius", "must be > 0");
  k.require_pair(cell.split_radius < cell.outer_radius, "cell.split_radius",
                 "must be less than cell.outer_radius (" + k.si("cell.outer_radius") + ")", "cell.outer_radius",
                 "must be greater than cell.split_radius (" + k.si("cell.split_radius") + ")");
  const double alpha = cell.wedge_angle_deg;
  k.require(alpha > 0 && alpha <= 360, "cell.wedge_angle", "must be in (0, 360] degrees");
  // A periodic wedge wider than a half turn would be its own neighbour's
  // neighbour across the axis; only the full cell is allowed above 180.
  k.require(alpha <= 180 || alpha == 360, "cell.wedge_angle", "must be 360 or at most 180 degrees");
  const double copies = 360.0 / alpha;
  k.require(std::abs(copies - std::round(copies)) <= 1e-9, "cell.wedge_angle",
            "must divide 360 degrees a whole number of times (e.g. 30, 45, 90, 180, 360)");
  if (k.number_given("cell.inner_radius"))
    k.require(cell.inner_radius >= 0, "cell.inner_radius", "must be >= 0 or \"auto\"");
  if (cell.inner_radius >= 0)
    k.require_pair(cell.inner_radius < cell.split_radius, "cell.inner_radius",
                   "must be less than cell.split_radius (" + k.si("cell.split_radius") + ")", "cell.split_radius",
                   "must be greater than cell.inner_radius (" + k.si("cell.inner_radius") + ")");
  k.require(cell.gravity >= 0, "cell.gravity", "must be >= 0 (it acts along -z)");

  const auto& w = c.walls;
  if (w.youngs_modulus) k.require(*w.youngs_modulus > 0, "walls.youngs_modulus", "must be > 0");
  if (w.poisson_ratio)
    k.require(*w.poisson_ratio >= 0 && *w.poisson_ratio < 0.5, "walls.poisson_ratio", "must be in [0, 0.5)");
  if (w.friction) k.require(*w.friction >= 0, "walls.friction", "must be >= 0");

  const auto& s = c.sample;
  k.require(s.X >= 0 && s.X <= 1, "sample.X", "must be in [0, 1]");
  k.require(s.count_A >= -1, "sample.count_A", "must be >= 0, or -1 / \"auto\" for the automatic count");
  k.require(s.count_B >= -1, "sample.count_B", "must be >= 0, or -1 / \"auto\" for the automatic count");
  k.require_pair(!(s.count_A == 0 && s.count_B == 0), "sample.count_B", "and sample.count_A are both 0: no particles",
                 "sample.count_A", "and sample.count_B are both 0: no particles");

  const auto& p = c.prepare;
  k.require(p.insert_packing > 0 && p.insert_packing < 0.64, "prepare.insert_packing",
            "must be in (0, 0.64): random insertion cannot exceed random close packing");
  k.require(p.settle_energy > 0, "prepare.settle_energy", "must be > 0");
  k.require(p.settle_max_time > 0, "prepare.settle_max_time", "must be > 0");
  k.require(p.settle_min_time >= 0, "prepare.settle_min_time", "must be >= 0");
  k.require_pair(p.settle_min_time <= p.settle_max_time, "prepare.settle_min_time",
                 "must not exceed prepare.settle_max_time (" + k.si("prepare.settle_max_time") + ")",
                 "prepare.settle_max_time",
                 "must not be below prepare.settle_min_time (" + k.si("prepare.settle_min_time") + ")");
  k.require(p.glue_gap >= 0 && p.glue_gap <= 1, "prepare.glue_gap", "must be in [0, 1] (a fraction of d)");

  if (c.species.size() == 2) {
    check_species(k, c.species[0], "species.A.");
    check_species(k, c.species[1], "species.B.");
  }

  const auto& ct = c.contact;
  k.require(ct.A_n >= 0, "contact.A_n", "must be >= 0");
  if (ct.restitution)
    k.require(*ct.restitution > 0 && *ct.restitution <= 1, "contact.restitution", "must be in (0, 1]");
  if (ct.restitution_speed) k.require(*ct.restitution_speed > 0, "contact.restitution_speed", "must be > 0");

  const auto& r = c.run;
  k.require(r.lambda_end > 0, "run.lambda_end", "must be > 0");
  if (k.number_given("run.dt")) k.require(r.dt > 0, "run.dt", "must be > 0 or \"auto\"");
  k.require(r.dt_fraction > 0 && r.dt_fraction <= 0.5, "run.dt_fraction", "must be in (0, 0.5]");
  k.require(r.skin > 0, "run.skin", "must be > 0");
  k.require(r.threads >= 0, "run.threads", "must be >= 0 (0 = OpenMP default)");
  k.require(r.max_overlap > 0 && r.max_overlap < 1, "run.max_overlap", "must be in (0, 1)");

  const auto& o = c.output;
  k.require(o.snapshot_interval >= 0, "output.snapshot_interval", "must be >= 0 (0 = none)");
  k.require(o.timeseries_interval > 0, "output.timeseries_interval", "must be > 0");
  k.require(o.settle_snapshot_interval >= 0, "output.settle_snapshot_interval", "must be >= 0 (0 = none)");

  k.require(c.checkpoint.interval_s > 0, "checkpoint.interval_s", "must be > 0");
  k.require(c.checkpoint.keep >= 1, "checkpoint.keep", "must be >= 1");
  k.require(c.output.sample_snapshot_every >= 0, "output.sample_snapshot_every", "must be >= 0");
  k.require(c.output.vtu_pieces_from >= 0, "output.vtu_pieces_from", "must be >= 0 (0 = always in pieces on several ranks)");

  const auto& a = c.analysis;
  k.require(a.width > 0, "analysis.width", "must be > 0");
  k.require(a.grid > 0, "analysis.grid", "must be > 0");
  k.require(a.lambda_window_begin >= 0, "analysis.lambda_window", "must start at lambda >= 0");
  k.require(a.lambda_window_begin < a.lambda_window_end, "analysis.lambda_window",
            "must be [begin, end] with begin < end");
  k.require(a.samples >= 1, "analysis.samples", "must be >= 1");
  if (k.number_given("analysis.z_top")) k.require(a.z_top > 0, "analysis.z_top", "must be > 0 or \"auto\"");
  if (k.number_given("analysis.blocks")) {
    k.require(a.blocks >= 1 && a.blocks <= a.samples, "analysis.blocks", "must be in [1, analysis.samples] or \"auto\"");
    k.require(a.samples % a.blocks == 0, "analysis.blocks",
              "must divide analysis.samples (" + std::to_string(a.samples) + ") so that every block holds as many samples");
  }
  k.require(a.evolution_interval >= 0, "analysis.evolution_interval", "must be >= 0 (0 = none)");
  k.require(a.evolution_samples >= 1, "analysis.evolution_samples", "must be >= 1");
}

}  // namespace shz::io::detail
