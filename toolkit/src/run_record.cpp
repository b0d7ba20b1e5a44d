#include "armtune/toolkit/run_record.hpp"

#include <unistd.h>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "armtune/config/document.hpp"
#include "armtune/plants/library_versions.hpp"
#include "armtune/version.hpp"

namespace armtune {

void write_file_atomic(const std::string& path, const std::string& content) {
  namespace fs = std::filesystem;
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  const fs::path tmp = p.string() + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << content;
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp);
      throw std::runtime_error("cannot write " + tmp.string());
    }
  }
  std::error_code ec;
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error("cannot move " + tmp.string() + " to " + path + ": " + ec.message());
  }
}

nlohmann::json versions_json() {
  nlohmann::json v;
  v["armtune"] = kVersion;
  v["git_revision"] = git_revision();
  v["compiler"] = std::string("g++ ") + __VERSION__;
  v["eigen"] = eigen_library_version();
  v["ode"] = ode_library_version();
  v["tomlplusplus"] = toml_library_version();
  v["nlohmann_json"] = std::to_string(NLOHMANN_JSON_VERSION_MAJOR) + "." + std::to_string(NLOHMANN_JSON_VERSION_MINOR) +
                       "." + std::to_string(NLOHMANN_JSON_VERSION_PATCH);
  return v;
}

nlohmann::json to_json_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

namespace {
// JSON has no NaN/inf: a non-finite value (never expected) is written as null, not as a number.
nlohmann::json num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
}  // namespace

nlohmann::json result_json(const RunResult& r) {
  nlohmann::json j;
  j["status"] = run_status_to_string(r.status);
  if (!r.reason.empty()) j["reason"] = r.reason;
  j["t_stop"] = num(r.t_stop);
  j["ticks"] = r.ticks;
  nlohmann::json per = nlohmann::json::array();
  for (const JointMetrics& m : r.metrics) {
    per.push_back({{"mae_ss", num(m.mae_ss)},
                   {"mae_ss_excl", num(m.mae_ss_excl)},
                   {"max_abs_e", num(m.max_abs_e)},
                   {"max_abs_e_ss", num(m.max_abs_e_ss)},
                   {"rms_e", num(m.rms_e)},
                   {"chatter_pp", num(m.chatter_pp)},
                   {"torque_tv", num(m.torque_tv)},
                   {"max_abs_tau", num(m.max_abs_tau)},
                   {"max_tau_ratio", num(m.max_tau_ratio)},
                   {"saturated_time", num(m.saturated_time)},
                   {"impact_peak", num(m.impact_peak)},
                   {"recovery_time", num(m.recovery_time)},
                   {"settling_time", num(m.settling_time)},
                   {"overshoot", num(m.overshoot)}});
  }
  j["metrics"]["per_joint"] = per;
  j["cost"] = {{"J", num(r.J)},
               {"J_ss", num(r.cost.J_ss)},
               {"J_tv", num(r.cost.J_tv)},
               {"J_os", num(r.cost.J_os)},
               {"J_ts", num(r.cost.J_ts)}};
  if (r.status != RunStatus::ok) j["cost"]["J_terms_of_partial_run"] = num(r.cost.J);
  return j;
}

nlohmann::json record_head(const std::string& command, const Experiment& x) {
  nlohmann::json j;
  j["command"] = command;
  j["config_path"] = x.config_path;
  j["config"] = nlohmann::json::parse(x.doc->to_json());
  j["seed"] = x.seed;
  j["controller"] = law_to_string(x.controller);
  j["plant"] = std::string(plant_kind_to_string(x.plant.kind));
  j["versions"] = versions_json();
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  j["started_utc"] = buf;
  return j;
}

std::string timeseries_csv_header(const Trace& tr) {
  const Eigen::Index n = tr.q.cols();
  std::string out = "t";
  auto head = [&](const char* name) {
    for (Eigen::Index i = 0; i < n; ++i) out += std::string(",") + name + std::to_string(i + 1);
  };
  head("q");
  head("dq");
  head("qref");
  head("e");
  head("tau");
  if (tr.s.rows() > 0) head("s");
  out += "\n";
  return out;
}

void append_timeseries_rows(const Trace& tr, Eigen::Index from, Eigen::Index to, std::string& out) {
  const Eigen::Index n = tr.q.cols();
  const bool has_s = tr.s.rows() > 0;
  // A row's numbers go into one buffer, appended once: std::to_chars with a precision prints
  // exactly what printf's %.9g / %.6f print (the standard defines it so), without parsing a
  // format or taking the locale. 32 characters hold any %.9g and a %.6f below 1e24 s.
  std::vector<char> buf(static_cast<std::size_t>(32 * (1 + 6 * n) + 1));
  char* const end = buf.data() + buf.size();
  const auto number = [&](char* at, double v, std::chars_format format, int precision) {
    const std::to_chars_result c = std::to_chars(at, end, v, format, precision);
    if (c.ec != std::errc()) throw std::runtime_error("timeseries.csv: a value does not fit its column");
    return c.ptr;
  };
  for (Eigen::Index r = from; r < to; ++r) {
    char* p = buf.data();
    const Eigen::Index at = tr.slot(r);
    p = number(p, tr.t[static_cast<std::size_t>(at)], std::chars_format::fixed, 6);
    const auto put = [&](const SampleMatrix& m) {
      for (Eigen::Index i = 0; i < n; ++i) {
        *p++ = ',';
        p = number(p, m(at, i), std::chars_format::general, 9);
      }
    };
    for (const SampleMatrix* m : {&tr.q, &tr.dq, &tr.q_ref, &tr.e, &tr.tau}) put(*m);
    if (has_s) put(tr.s);
    *p++ = '\n';
    out.append(buf.data(), p);
  }
}

std::string timeseries_csv(const Trace& tr) {
  std::string out = timeseries_csv_header(tr);
  out.reserve(static_cast<std::size_t>(tr.rows) * static_cast<std::size_t>(tr.q.cols()) * 6 * 14 + 256);
  append_timeseries_rows(tr, 0, tr.rows, out);
  return out;
}

}  // namespace armtune
