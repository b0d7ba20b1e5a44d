// armtune simulate: one closed-loop run of the configured scenario (issues 2–3).
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>

#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/lanes/lane_batch.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "armtune/toolkit/timeseries_stream.hpp"
#include "commands.hpp"
#include "load.hpp"
#include "output_folder.hpp"
#include "plots.hpp"
#include "progress.hpp"
#include "study_common.hpp"

namespace armtune::cli {

namespace {

struct SimulateOptions {
  ExperimentArgs x;
  std::string out = "out/simulate";
  long lanes = -1;
  bool plots = false;
  bool force = false;
  long member = -1;  // --member K: member K of [tuning.ensemble] (-1: the config itself)
};

// The experiment `simulate` runs: the config, or member K of its ensemble (method.md §6.6; without
// [tuning.ensemble] the config is the one member 0).
const Experiment& chosen_experiment(const Loaded& l, const SimulateOptions& o) {
  if (o.member < 0 && o.member != -1) throw ConfigError("--member " + std::to_string(o.member) + ": must be >= 0");
  if (o.member == -1) return l.x;
  const std::size_t k = static_cast<std::size_t>(o.member), size = l.ensemble.size();
  if (k >= size)
    throw ConfigError("--member " + std::to_string(o.member) + ": must be in [0, " + std::to_string(size - 1) + "] (" +
                      o.x.config + " has " + std::to_string(size) + " ensemble member" + (size > 1 ? "s" : "") + ")");
  return l.ensemble.member(k, l.x);
}

// The run: through the lane kernel when it simulates this plant and law (lanes != 1) — one θ in
// lane 0, recorded (LaneBatch::run_recorded), so J is the bits a tuning run computed for the same
// θ (docs/lanes.md) and the signals, metrics and J come from one run — else the scalar path.
struct SimulatePath {
  std::string target = "scalar";
  int lanes = 1;
};

RunResult run_once(const Experiment& x, long lanes, const std::function<void(double)>& progress, SimulatePath& path,
                   TimeseriesStream& csv) {
  RunOptions ro;
  ro.record = true;
  ro.decimation = x.decimation;
  ro.progress = progress;
  ro.rows = csv.sink();   // timeseries.csv is formatted on a second thread while the run goes on,
  ro.stream_only = true;  // from a window of rows: the run holds a few stretches, not all 20 000 rows
  if (lanes != 1 && lanes::lanes_unsupported(x.plant, x.selected()).empty()) {
    lanes::LaneOptions options;
    options.lanes = static_cast<int>(lanes);
    lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, x.selected(), options);
    path.target = batch.target_name();
    path.lanes = batch.lanes();
    return batch.run_recorded(x.selected(), ro);
  }
  ClosedLoop loop = x.make_loop();
  return loop.run(x.selected(), ro);
}

int run_simulate(const SimulateOptions& o) {
  const Loaded l = load_config(o.x);
  const Experiment& x = chosen_experiment(l, o);
  const long lanes = lanes_with_flag(l.tuning ? l.tuning->lanes : 0, o.lanes);
  const nlohmann::json settings = {{"config", nlohmann::json::parse(x.doc->to_json())},
                                   {"plant", plant_kind_to_string(x.plant.kind)},
                                   {"controller", law_to_string(x.controller)},
                                   {"member", o.member},
                                   {"parameters", params_json(x.selected(), x.nominal.dof())}};
  OutputFolder folder =
      OutputFolder::open(o.out, {"simulate", settings_fingerprint(settings)}, FolderAccess::exclusive, o.force);
  const std::string law = law_to_string(x.controller), plant = plant_kind_to_string(x.plant.kind);
  Progress progress("simulate " + law + " on the " + plant + " plant, " +
                    std::to_string(x.scenario.horizon).substr(0, 5) + " s");
  SimulatePath path;
  Unit& files = folder.unit();
  // timeseries.csv goes to its staged file while the run goes on (committed with record.json)
  StagedStream series = files.stage_stream("timeseries.csv");
  TimeseriesStream csv([&series](const std::string& text) { series.write(text.data(), text.size()); });
  const RunResult r = run_once(
      x, lanes, [&](double f) { progress.update(f); }, path, csv);
  csv.finish(r.trace);
  series.commit();
  const double wall = progress.elapsed();
  progress.done(run_status_to_string(r.status));

  nlohmann::json rec = record_head("simulate", x);
  rec["params_file"] = o.x.params;
  if (o.member >= 0) {
    const std::size_t k = static_cast<std::size_t>(o.member);
    rec["member"] = {{"index", k}, {"name", l.ensemble.configured() ? l.ensemble.names[k] : "config"}};
  }
  rec["parameters"] = params_json(x.selected(), x.nominal.dof());
  rec.update(result_json(r));
  rec["simd"] = {{"target", path.target}, {"lanes", path.lanes}};
  rec["wall_seconds"] = wall;
  rec["us_per_tick"] = r.ticks > 0 ? 1e6 * wall / static_cast<double>(r.ticks) : 0.0;
  files.stage("record.json", rec.dump(2) + "\n");
  files.commit();

  std::printf("%s on the %s plant: %s%s%s, J = %.6g (J_ss %.4g, J_tv %.4g, J_os %.4g, J_ts %.4g)\n", law.c_str(),
              plant.c_str(), run_status_to_string(r.status), r.reason.empty() ? "" : ": ", r.reason.c_str(), r.J,
              r.cost.J_ss, r.cost.J_tv, r.cost.J_os, r.cost.J_ts);
  std::printf("%-6s %12s %12s %12s %12s %12s %12s\n", "joint", "max|e|", "mae_ss", "max|e|_ss", "chatter_pp",
              "recovery_s", "max|tau|");
  for (std::size_t i = 0; i < r.metrics.size(); ++i) {
    const JointMetrics& m = r.metrics[i];
    std::printf("%-6zu %12.4e %12.4e %12.4e %12.4e %12.4f %12.4f\n", i + 1, m.max_abs_e, m.mae_ss, m.max_abs_e_ss,
                m.chatter_pp, m.recovery_time, m.max_abs_tau);
  }
  std::printf("wrote %s/record.json and %s/timeseries.csv (%.2f s wall, %.2f us per control tick)\n", o.out.c_str(),
              o.out.c_str(), wall, rec["us_per_tick"].get<double>());
  if (o.plots) {
    const std::vector<std::string> figs = plot_run(o.out, law, x.nominal.dof(), x.scenario.impact_times());
    files.adopt_figures(figs);
    for (const auto& f : figs) std::printf("figure %s\n", f.c_str());
  }
  return r.status == RunStatus::ok ? 0 : 1;
}

}  // namespace

void register_simulate(Registry& r) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* sub = r.app->add_subcommand("simulate", "Run the closed loop of one controller on the configured scenario");
  add_experiment_options(sub, o->x, true);
  sub->add_option("--out", o->out, "Output directory (record.json, timeseries.csv)")->capture_default_str();
  add_lanes_option(sub, o->lanes);
  sub->add_flag("--plots", o->plots, "Write figures (gnuplot): tracking, errors, torques");
  add_plot_format_option(sub);
  sub->add_option("--member", o->member,
                  "Run member K (0-based) of the config's [tuning.ensemble] instead of the config itself "
                  "(without an ensemble the config is member 0)");
  add_force_option(sub, o->force);
  r.add(sub, [o] { return run_simulate(*o); });
}

}  // namespace armtune::cli
