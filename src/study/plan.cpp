// What a case directory holds, what the study does with it, and what a
// case costs.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "io/config_loader.hpp"
#include "io/config_text.hpp"
#include "io/json_io.hpp"
#include "run/checkpoints.hpp"
#include "run/model.hpp"
#include "study/study.hpp"

namespace shz::study {

namespace fs = std::filesystem;
using io::ConfigError;

std::string case_dir(const StudySpec& s, const StudyCase& c) { return s.out + "/cases/" + c.name; }

CaseState case_state(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  if (fs::exists(d / "results.json", ec)) {
    try {
      const nlohmann::json j = io::read_json((d / "results.json").string());
      if (j.is_object() && j.contains("final_state_digest") && j["final_state_digest"].is_string() &&
          !j["final_state_digest"].get<std::string>().empty())
        return CaseState::Finished;
    } catch (const std::exception&) {
    }
  }
  if (!run::checkpoint_files(dir).empty()) return CaseState::Interrupted;
  if (fs::exists(d / "config.toml", ec) || fs::exists(d / "results.json", ec)) return CaseState::Started;
  return CaseState::NotStarted;
}

const char* state_name(CaseState s) {
  switch (s) {
    case CaseState::NotStarted: return "not started";
    case CaseState::Started: return "started";
    case CaseState::Interrupted: return "interrupted";
    case CaseState::Finished: return "finished";
  }
  return "?";
}

namespace {
std::string case_context(const StudySpec& s, const StudyCase& c) {
  return s.file + ": case " + std::to_string(c.index) + " (" + c.name + ")";
}

SimConfig case_config(const StudySpec& s, const StudyCase& c) {
  try {
    return io::load_config_file(s.base_path, c.overrides);
  } catch (const ConfigError& e) {
    throw ConfigError(case_context(s, c) + ": " + e.what());
  }
}
}  // namespace

CasePlan plan_case(const StudySpec& s, const StudyCase& c, bool restart_stale) {
  const SimConfig wanted = case_config(s, c);
  try {
    (void)run::build_model(wanted);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(case_context(s, c) + ": " + e.what());
  }
  CasePlan p;
  const std::string dir = case_dir(s, c);
  p.state = case_state(dir);
  if (p.state == CaseState::NotStarted) {
    p.action = CasePlan::Fresh;
    return p;
  }
  // Compare with the configuration the directory's run was started with.
  std::vector<std::string> diffs;
  bool unreadable = false;
  const std::string stored_path = dir + "/config.toml";
  if (fs::exists(stored_path)) {
    try {
      const SimConfig stored = io::load_config_file(stored_path);
      diffs = io::config_differences(stored, wanted);
      diffs.erase(std::remove_if(diffs.begin(), diffs.end(),
                                 [](const std::string& k) {
                                   return k == "run.threads" || k.rfind("checkpoint.", 0) == 0;
                                 }),
                  diffs.end());
      if (diffs.size() == 1 && diffs[0] == "run.lambda_end" && p.state != CaseState::Started) {
        if (wanted.run.lambda_end > stored.run.lambda_end) {
          p.resume_sets.push_back("run.lambda_end=" + io::text::format_double(wanted.run.lambda_end));
          diffs.clear();
          p.note = "run.lambda_end raised to " + io::text::format_double(wanted.run.lambda_end);
        }
      }
    } catch (const std::exception&) {
      unreadable = true;
    }
  } else {
    unreadable = true;
  }
  if (p.state == CaseState::Started) {
    p.action = CasePlan::Fresh;  // nothing to continue from
    p.note = "no checkpoint: starting over";
    return p;
  }
  if (unreadable || !diffs.empty()) {
    std::string what = unreadable ? "holds no readable config.toml" : "holds a run of a different configuration (";
    if (!unreadable) {
      for (std::size_t i = 0; i < diffs.size(); ++i) what += (i ? ", " : "") + diffs[i];
      what += ")";
    }
    if (!restart_stale)
      throw ConfigError(case_context(s, c) + ": " + dir + " " + what +
                        "; rerun with --restart-stale to start such cases over, or delete the directory");
    p.action = CasePlan::Fresh;
    p.note = "stale (" + what + "): starting over";
    return p;
  }
  p.action = p.state == CaseState::Finished && p.resume_sets.empty() ? CasePlan::Skip : CasePlan::Resume;
  return p;
}

double case_cost(const StudySpec& s, const StudyCase& c) {
  try {
    const run::Model m = run::build_model(case_config(s, c));
    const double settle_steps = run::estimate_settle_time(m) / m.dt;
    return static_cast<double>(m.counts.total()) * (static_cast<double>(m.shear_steps()) + settle_steps);
  } catch (const std::exception&) {
    return 1.0;
  }
}

}  // namespace shz::study
