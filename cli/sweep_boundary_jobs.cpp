#include "sweep_boundary_jobs.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <utility>

#include "armtune/config/config.hpp"

namespace armtune::cli {

namespace {

// Every JointMetrics field, by its record name (as result_json writes them).
const std::vector<std::pair<const char*, double JointMetrics::*>>& metric_fields() {
  static const std::vector<std::pair<const char*, double JointMetrics::*>> f = {
      {"mae_ss", &JointMetrics::mae_ss},
      {"mae_ss_excl", &JointMetrics::mae_ss_excl},
      {"max_abs_e", &JointMetrics::max_abs_e},
      {"max_abs_e_ss", &JointMetrics::max_abs_e_ss},
      {"rms_e", &JointMetrics::rms_e},
      {"chatter_pp", &JointMetrics::chatter_pp},
      {"torque_tv", &JointMetrics::torque_tv},
      {"max_abs_tau", &JointMetrics::max_abs_tau},
      {"max_tau_ratio", &JointMetrics::max_tau_ratio},
      {"saturated_time", &JointMetrics::saturated_time},
      {"impact_peak", &JointMetrics::impact_peak},
      {"recovery_time", &JointMetrics::recovery_time},
      {"settling_time", &JointMetrics::settling_time},
      {"overshoot", &JointMetrics::overshoot}};
  return f;
}

// JSON has no NaN or inf; the summary prints them ("nan", "inf"), so they are kept as text.
nlohmann::json exact(double v) {
  if (std::isfinite(v)) return v;
  return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
}

double exact_back(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.is_string() ? j.get<std::string>() : "nan";
  if (s == "inf") return HUGE_VAL;
  if (s == "-inf") return -HUGE_VAL;
  return std::nan("");
}

RunStatus status_from(const std::string& s, const std::string& file) {
  for (RunStatus r : {RunStatus::ok, RunStatus::diverged, RunStatus::truncated})
    if (s == run_status_to_string(r)) return r;
  throw ConfigError(file + ": status = " + s + ": not a run status; remove the file to recompute the point");
}

nlohmann::json read_point_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return nlohmann::json::parse(ss.str());
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path + ": not a valid JSON file (" + e.what() + "); remove it to recompute the point");
  }
}

}  // namespace

nlohmann::json sweep_point_settings(const Experiment& x, const BoundarySweepSettings& s,
                                    const std::string& params_file) {
  nlohmann::json config = nlohmann::json::parse(x.doc->to_json());
  for (const char* k : {"base", "study", "sweep_weights", "sweep_boundary"}) config.erase(k);
  std::string params_text;
  if (!params_file.empty()) {
    std::ifstream in(params_file);
    std::stringstream ss;
    ss << in.rdbuf();
    params_text = ss.str();
  }
  return {{"config", config},
          {"plant", plant_kind_to_string(x.plant.kind)},
          {"controller", law_to_string(x.controller)},
          {"params", params_text},
          {"param", s.param},
          {"span", s.span},
          {"points", s.points}};
}

SweepPointJobs::SweepPointJobs(const Experiment& x, BoundarySweepPlan plan, std::string out, std::string fingerprint)
    : x_(x), plan_(std::move(plan)), out_(std::move(out)), fingerprint_(std::move(fingerprint)) {}

std::string SweepPointJobs::label(std::size_t k) const {
  char buf[96];
  std::snprintf(buf, sizeof buf, "point %zu/%zu (multiplier %.4g)", k + 1, size(), plan_.sweep.points[k].multiplier);
  return buf;
}

bool SweepPointJobs::finished(std::size_t k) const {
  const std::string path = dir(k) + "/point.json";
  if (!Unit::committed(dir(k), "point.json")) return false;
  const nlohmann::json j = read_point_file(path);
  if (j.value("fingerprint", std::string()) != fingerprint_)
    throw ConfigError(path + ": a point of another sweep (fingerprint " + j.value("fingerprint", std::string()) +
                      "); remove it or use another --out");
  return true;
}

JobResult SweepPointJobs::run(std::size_t k) const {
  BoundarySweepPoint p = plan_.sweep.points[k];
  ClosedLoop loop = x_.make_loop();
  simulate_sweep_point(x_, loop, plan_.specs[k], p);
  nlohmann::json metrics = nlohmann::json::array();
  for (const JointMetrics& m : p.metrics) {
    nlohmann::json jm;
    for (const auto& [name, member] : metric_fields()) jm[name] = exact(m.*member);
    metrics.push_back(jm);
  }
  const nlohmann::json j = {{"fingerprint", fingerprint_}, {"index", p.index},
                            {"multiplier", p.multiplier},  {"status", run_status_to_string(p.status)},
                            {"reason", p.reason},          {"J", exact(p.J)},
                            {"metrics", metrics},          {"wall_seconds", p.wall_seconds}};
  char buf[96];
  std::snprintf(buf, sizeof buf, "%s, J %.6g in %.1f s", run_status_to_string(p.status), p.J, p.wall_seconds);
  return {{{"point.json", j.dump(2) + "\n"}}, buf};
}

BoundarySweep SweepPointJobs::read_back(int threads_used) const {
  BoundarySweep sw = plan_.sweep;
  sw.threads_used = threads_used;
  for (std::size_t k = 0; k < sw.points.size(); ++k) {
    const std::string path = dir(k) + "/point.json";
    const nlohmann::json j = read_point_file(path);
    BoundarySweepPoint& p = sw.points[k];
    p.status = status_from(j.value("status", std::string()), path);
    p.reason = j.value("reason", std::string());
    p.J = exact_back(j.value("J", nlohmann::json()));
    p.wall_seconds = exact_back(j.value("wall_seconds", nlohmann::json()));
    for (const nlohmann::json& jm : j.value("metrics", nlohmann::json::array())) {
      JointMetrics m;
      for (const auto& [name, member] : metric_fields()) m.*member = exact_back(jm.value(name, nlohmann::json()));
      p.metrics.push_back(m);
    }
  }
  return sw;
}

}  // namespace armtune::cli
