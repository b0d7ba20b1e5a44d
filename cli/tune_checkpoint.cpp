#include "tune_checkpoint.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "armtune/config/error.hpp"
#include "armtune/version.hpp"
#include "study_common.hpp"

namespace armtune::cli {

namespace fs = std::filesystem;

namespace {

constexpr const char* kFormat = "armtune tune checkpoint";
constexpr int kFormatVersion = 1;

// %a: every double (inf and nan included) as text that strtod reads back to the same bits.
std::string hex(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%a", v);
  return buf;
}

std::string hex_list(const std::vector<double>& v) {
  std::string s;
  for (std::size_t k = 0; k < v.size(); ++k) s += (k ? " " : "") + hex(v[k]);
  return s;
}

// Thrown inside the reader; read_tune_checkpoint turns it into one ConfigError line.
struct Unreadable {
  std::string what;
};

double parse_hex(const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw Unreadable{"\"" + s + "\" is not a number"};
  return v;
}

// Sizes are checked by the swarm that continues from them (run_swarm).
std::vector<double> parse_hex_list(const nlohmann::json& j) {
  std::istringstream in(j.get<std::string>());
  std::vector<double> v;
  for (std::string w; in >> w;) v.push_back(parse_hex(w));
  return v;
}

nlohmann::json counters_json(const CostCounters& c) {
  return {{"evaluations", c.evaluations},
          {"truncated", c.truncated},
          {"diverged", c.diverged},
          {"ticks_simulated", c.ticks_simulated},
          {"ticks_full", c.ticks_full}};
}

CostCounters counters_of(const nlohmann::json& j) {
  return {j.at("evaluations").get<long>(), j.at("truncated").get<long>(), j.at("diverged").get<long>(),
          j.at("ticks_simulated").get<long>(), j.at("ticks_full").get<long>()};
}

nlohmann::json record_json(const IterationRecord& r) {
  return {{"iteration", r.iteration},
          {"evaluations", r.evaluations},
          {"best", hex(r.best)},
          {"mean", hex(r.mean)},
          {"diversity", hex(r.diversity)},
          {"state", r.state},
          {"w", hex(r.w)},
          {"c1", hex(r.c1)},
          {"c2", hex(r.c2)},
          {"mutated", r.mutated},
          {"wall_seconds", hex(r.wall_seconds)}};
}

IterationRecord record_of(const nlohmann::json& j) {
  IterationRecord r;
  r.iteration = j.at("iteration").get<std::size_t>();
  r.evaluations = j.at("evaluations").get<std::size_t>();
  r.best = parse_hex(j.at("best").get<std::string>());
  r.mean = parse_hex(j.at("mean").get<std::string>());
  r.diversity = parse_hex(j.at("diversity").get<std::string>());
  r.state = j.at("state").get<std::string>();
  r.w = parse_hex(j.at("w").get<std::string>());
  r.c1 = parse_hex(j.at("c1").get<std::string>());
  r.c2 = parse_hex(j.at("c2").get<std::string>());
  r.mutated = j.at("mutated").get<std::size_t>();
  r.wall_seconds = parse_hex(j.at("wall_seconds").get<std::string>());
  return r;
}

nlohmann::json swarm_json(const SwarmCheckpoint& s) {
  return {{"iteration", s.iteration},
          {"evaluations", s.evaluations},
          {"stall", s.stall},
          {"no_improve", s.no_improve},
          {"gbest", s.gbest},
          {"gbest_f", hex(s.gbest_f)},
          {"d_max", hex(s.d_max)},
          {"x", hex_list(s.x)},
          {"v", hex_list(s.v)},
          {"pbest_x", hex_list(s.pbest_x)},
          {"pbest_f", hex_list(s.pbest_f)},
          {"rng", s.rng}};
}

SwarmCheckpoint swarm_of(const nlohmann::json& j) {
  SwarmCheckpoint s;
  s.iteration = j.at("iteration").get<std::size_t>();
  s.evaluations = j.at("evaluations").get<std::size_t>();
  s.stall = j.at("stall").get<std::size_t>();
  s.no_improve = j.at("no_improve").get<std::size_t>();
  s.gbest = j.at("gbest").get<std::size_t>();
  s.gbest_f = parse_hex(j.at("gbest_f").get<std::string>());
  s.d_max = parse_hex(j.at("d_max").get<std::string>());
  s.pbest_f = parse_hex_list(j.at("pbest_f"));
  s.x = parse_hex_list(j.at("x"));
  s.v = parse_hex_list(j.at("v"));
  s.pbest_x = parse_hex_list(j.at("pbest_x"));
  s.rng = j.at("rng").get<std::string>();
  return s;
}

nlohmann::json invocation_json(const TuneInvocation& i) {
  return {{"cwd", i.cwd},         {"config", i.x.config},     {"plant", i.x.plant}, {"law", i.x.law},
          {"sets", i.x.sets},     {"optimizer", i.optimizer}, {"seed", i.seed},     {"budget", i.budget},
          {"threads", i.threads}, {"lanes", i.lanes},         {"plots", i.plots}};
}

TuneInvocation invocation_of(const nlohmann::json& j) {
  TuneInvocation i;
  i.cwd = j.at("cwd").get<std::string>();
  i.x.config = j.at("config").get<std::string>();
  i.x.plant = j.at("plant").get<std::string>();
  i.x.law = j.at("law").get<std::string>();
  i.x.sets = j.at("sets").get<std::vector<std::string>>();
  i.optimizer = j.at("optimizer").get<std::string>();
  i.seed = j.at("seed").get<long>();
  i.budget = j.at("budget").get<std::size_t>();
  i.threads = j.at("threads").get<long>();
  i.lanes = j.at("lanes").get<long>();
  i.plots = j.at("plots").get<bool>();
  return i;
}

std::string read_whole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The complete lines of evaluations.tsv (a last line without its newline — a kill -9 in the
// middle of a write — is not one of them).
void read_trace(const std::string& path, TuneCheckpoint& c) {
  const std::string text = read_whole(path);
  c.trace_bytes = text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1;
  std::istringstream in(text.substr(0, c.trace_bytes));
  const std::size_t d = c.trace.dimension;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::vector<double> v;
    for (std::string w; ls >> w;) v.push_back(parse_hex(w));
    if (v.size() != d + 6)
      throw Unreadable{"evaluations.tsv: a line of " + std::to_string(v.size()) + " fields, not " +
                       std::to_string(d + 6)};
    c.trace.J.push_back(v[0]);
    c.trace.x.insert(c.trace.x.end(), v.begin() + 1, v.begin() + 1 + static_cast<std::ptrdiff_t>(d));
    const double* k = &v[d + 1];
    c.trace_counters.push_back({static_cast<long>(k[0]), static_cast<long>(k[1]), static_cast<long>(k[2]),
                                static_cast<long>(k[3]), static_cast<long>(k[4])});
  }
  if (!c.trace_counters.empty()) c.counters = c.trace_counters.back();
}

// Why D cannot be resumed when it has no checkpoint: a finished run, or nothing of tune at all.
[[noreturn]] void refuse_without_checkpoint(const std::string& dir) {
  const std::string rec = dir + "/record.json";
  if (fs::exists(rec)) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(read_whole(rec));
    } catch (const nlohmann::json::exception&) {
    }
    if (j.value("command", std::string()) == "tune" && j.value("status", std::string()) != "interrupted")
      throw ConfigError("--resume " + dir + ": it holds a finished run (record.json: stop_reason " +
                        j.value("stop_reason", std::string("?")) + "); there is nothing to resume");
  }
  throw ConfigError("--resume " + dir + ": no checkpoint of `armtune tune` there (" + checkpoint_state_path(dir) +
                    " is missing)");
}

}  // namespace

std::string checkpoint_dir(const std::string& dir) { return dir + "/checkpoint"; }
std::string checkpoint_state_path(const std::string& dir) { return checkpoint_dir(dir) + "/state.json"; }
std::string checkpoint_trace_path(const std::string& dir) { return checkpoint_dir(dir) + "/evaluations.tsv"; }

std::string tune_fingerprint(const Loaded& l, const TuningConfig& t, std::uint64_t seed) {
  nlohmann::json extra = {{"seed", seed}, {"optimizer", t.optimizer}};
  if (l.ensemble.configured()) extra["ensemble"] = ensemble_settings(l.ensemble);
  return settings_fingerprint(run_settings(l.x, t, extra));
}

std::string tune_build() { return std::string("armtune ") + kVersion + " (" + git_revision() + ")"; }

std::string checkpoint_json(const TuneInvocation& inv, const std::string& fingerprint, const std::string& optimizer,
                            const std::string& kernel, std::size_t dimension, const CostCounters& counters,
                            const SwarmCheckpoint* swarm, const std::vector<IterationRecord>* log) {
  nlohmann::json j = {{"format", kFormat},
                      {"format_version", kFormatVersion},
                      {"build", tune_build()},
                      {"fingerprint", fingerprint},
                      {"invocation", invocation_json(inv)},
                      {"optimizer", optimizer},
                      {"kernel", kernel},
                      {"dimension", dimension},
                      {"counters", counters_json(counters)}};
  if (swarm) {
    j["swarm"] = swarm_json(*swarm);
    nlohmann::json records = nlohmann::json::array();
    for (const IterationRecord& r : *log) records.push_back(record_json(r));
    j["log"] = records;
  }
  return j.dump(1) + "\n";
}

std::string trace_header(std::size_t d) {
  return "# armtune tune: NLopt's evaluations in order (method.md 7.7), hex floats: J, x_1..x_" + std::to_string(d) +
         ", then the cost's counters after it (evaluations truncated diverged ticks_simulated ticks_full)\n";
}

std::string trace_line(const double* x, std::size_t d, double J, const CostCounters& c) {
  std::string s = hex(J);
  for (std::size_t k = 0; k < d; ++k) s += "\t" + hex(x[k]);
  for (long v : {c.evaluations, c.truncated, c.diverged, c.ticks_simulated, c.ticks_full})
    s += "\t" + hex(static_cast<double>(v));
  return s + "\n";
}

TuneCheckpoint read_tune_checkpoint(const std::string& dir) {
  if (!fs::is_directory(dir)) throw ConfigError("--resume " + dir + ": no such folder");
  const std::string path = checkpoint_state_path(dir);
  if (!fs::exists(path)) refuse_without_checkpoint(dir);
  TuneCheckpoint c;
  c.dir = dir;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_whole(path));
    if (j.value("format", std::string()) != kFormat || j.value("format_version", 0) != kFormatVersion)
      throw Unreadable{"not a checkpoint of this format (" + std::string(kFormat) + " " +
                       std::to_string(kFormatVersion) + ")"};
    if (j.at("build").get<std::string>() != tune_build())
      throw ConfigError(path + ": written by " + j.at("build").get<std::string>() + ", this is " + tune_build() +
                        "; another build may not reproduce the run, so it cannot be continued (start it afresh)");
    c.invocation = invocation_of(j.at("invocation"));
    c.fingerprint = j.at("fingerprint").get<std::string>();
    c.kernel = j.at("kernel").get<std::string>();
    c.counters = counters_of(j.at("counters"));
    c.swarm = j.contains("swarm");
    if (c.swarm) {
      c.state = swarm_of(j.at("swarm"));
      for (const nlohmann::json& r : j.at("log")) c.log.push_back(record_of(r));
    } else {
      c.trace.dimension = j.at("dimension").get<std::size_t>();
      read_trace(checkpoint_trace_path(dir), c);
    }
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(path + ": unreadable checkpoint (" + e.what() + ")");
  } catch (const Unreadable& e) {
    throw ConfigError(path + ": unreadable checkpoint (" + e.what + ")");
  }
  const TuneInvocation& inv = c.invocation;
  if (fs::path(inv.x.config).is_relative() && fs::current_path().string() != inv.cwd)
    throw ConfigError("--resume " + dir + ": the run was started in " + inv.cwd + " with --config " + inv.x.config +
                      " (a relative path); resume it from there");
  return c;
}

}  // namespace armtune::cli
