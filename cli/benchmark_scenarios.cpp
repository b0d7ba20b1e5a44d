#include "benchmark_scenarios.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "armtune/config/document.hpp"
#include "armtune/config/format.hpp"
#include "armtune/toolkit/lanes/lane_batch.hpp"
#include "load.hpp"

namespace armtune::cli {

namespace {

// The config of a loaded scenario without what does not change a re-simulation.
nlohmann::json scenario_config(const Experiment& x) {
  nlohmann::json c = nlohmann::json::parse(x.doc->to_json());
  for (const char* k : {"base", "study", "sweep_weights", "sweep_boundary", "benchmark", "tuning", "controller"})
    c.erase(k);
  return c;
}

// Means and maxima over the joints of one run's metrics (NaN without metrics).
void fill_metrics(const RunResult& r, BenchmarkRow& row) {
  if (r.metrics.empty()) return;
  double mae_sum = 0.0, mae_max = 0.0, chatter_sum = 0.0, ratio = 0.0;
  for (const JointMetrics& m : r.metrics) {
    mae_sum += m.mae_ss;
    mae_max = std::max(mae_max, m.mae_ss);
    chatter_sum += m.chatter_pp;
    ratio = std::max(ratio, m.max_tau_ratio);
  }
  const double n = static_cast<double>(r.metrics.size());
  row.mae_ss_mean = mae_sum / n;
  row.mae_ss_max = mae_max;
  row.chatter_pp_mean = chatter_sum / n;
  row.max_tau_ratio = ratio;
}

double parse_cell(const std::string& text, const std::string& path) {
  if (text.empty()) return kMissing;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0') throw ConfigError(path + ": '" + text + "' is not a number; remove it");
  return v;
}

}  // namespace

std::vector<BenchmarkScenario> load_benchmark_scenarios(const ExperimentArgs& train, const BenchmarkConfig& b,
                                                        const std::string& law) {
  std::vector<BenchmarkScenario> out;
  ExperimentArgs t = train;
  t.law = law;
  out.push_back({kTrainingScenario, load_config(t).x});
  for (const ValidationScenario& v : b.validation) {
    ExperimentArgs a;
    a.controller = law;  // not --law: a validation file needs no [tuning] table
    if (v.config.empty()) {
      a.config = train.config;
      a.sets = train.sets;
      // --plant as an override placed before the scenario's own `set`, so a scenario can name
      // its plant (plant.kind = "ode") whatever the training plant is
      if (!train.plant.empty()) a.sets.push_back("plant.kind=\"" + train.plant + "\"");
    } else {
      a.config = v.config;
    }
    a.sets.insert(a.sets.end(), v.set.begin(), v.set.end());
    try {
      out.push_back({v.name, load_config(a).x});
    } catch (const ConfigError& e) {
      throw ConfigError(std::string("benchmark.validation \"") + v.name + "\": " + e.what());
    }
  }
  return out;
}

nlohmann::json scenarios_settings(const std::vector<BenchmarkScenario>& scenarios, const BenchmarkConfig& b) {
  nlohmann::json j = nlohmann::json::array();
  for (std::size_t k = 0; k < b.validation.size(); ++k)
    j.push_back({{"name", b.validation[k].name},
                 {"set", b.validation[k].set},
                 {"config", scenario_config(scenarios.at(k + 1).x)}});
  return j;
}

std::vector<BenchmarkRow> resimulate_run(const std::vector<BenchmarkScenario>& scenarios, const ParameterSpace& space,
                                         const ControllerSpec& tuned, std::size_t run, std::uint64_t seed,
                                         const std::string& progress_label, int lanes) {
  std::vector<BenchmarkRow> rows;
  const std::string law = law_to_string(space.law());
  for (const BenchmarkScenario& s : scenarios) {
    ControllerSpec spec = s.x.controllers.at(space.law());
    for (const ParameterDef& d : space.definitions())
      set_parameter(spec, d.name, d.joint, d.tuned ? get_parameter(tuned, d.name, d.joint) : d.value);
    ClosedLoop loop = s.x.make_loop();
    RunOptions ro;
    ro.record = true;  // the metrics
    ro.decimation = s.x.decimation;
    RunResult r = loop.run(spec, ro);
    if (lanes != 1 && lanes::lanes_unsupported(s.x.plant, spec).empty()) {
      lanes::LaneOptions lo;
      lo.lanes = lanes;
      lanes::LaneBatch batch(s.x.nominal, s.x.true_model, s.x.scenario, s.x.plant, s.x.metrics, s.x.cost, spec, lo);
      r.J = lanes::run_all(batch, {spec}).front().J;
    }
    BenchmarkRow row;
    row.law = law;
    row.run = run;
    row.seed = seed;
    row.scenario = s.name;
    row.J = r.J;
    row.status = run_status_to_string(r.status);
    fill_metrics(r, row);
    std::fprintf(stderr, "%s: %s: J %.6g (%s)\n", progress_label.c_str(), s.name.c_str(), r.J, row.status.c_str());
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string validation_csv(const std::vector<BenchmarkRow>& rows) {
  return benchmark_csv_header() + benchmark_csv_rows(rows);
}

std::vector<BenchmarkRow> read_validation_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": missing (the run's record.json exists without it: remove the run to recompute)");
  std::string line;
  std::getline(in, line);
  if (line + "\n" != benchmark_csv_header()) throw ConfigError(path + ": not a benchmark validation table; remove it");
  std::vector<BenchmarkRow> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    if (line.back() == ',') f.emplace_back();
    if (f.size() != 10) throw ConfigError(path + ": a row without 10 fields; remove the run to recompute");
    BenchmarkRow r;
    r.law = f[0];
    r.run = static_cast<std::size_t>(parse_cell(f[1], path));
    r.seed = std::stoull(f[2]);
    r.scenario = f[3];
    r.J = parse_cell(f[4], path);
    r.mae_ss_mean = parse_cell(f[5], path);
    r.mae_ss_max = parse_cell(f[6], path);
    r.chatter_pp_mean = parse_cell(f[7], path);
    r.max_tau_ratio = parse_cell(f[8], path);
    r.status = f[9];
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace armtune::cli
