// armtune simulate: one closed-loop run of the configured scenario (issues 2–3).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "commands.hpp"
#include "load.hpp"
#include "plots.hpp"
#include "progress.hpp"

namespace armtune::cli {

namespace {

struct SimulateOptions {
  ExperimentArgs x;
  std::string out = "out/simulate";
  bool plots = false;
};

int run_simulate(const SimulateOptions& o) {
  const Experiment x = load_config(o.x).x;
  ClosedLoop loop = x.make_loop();
  RunOptions ro;
  ro.record = true;
  ro.decimation = x.decimation;
  const std::string law = law_to_string(x.controller), plant = plant_kind_to_string(x.plant.kind);
  Progress progress("simulate " + law + " on the " + plant + " plant, " +
                    std::to_string(x.scenario.horizon).substr(0, 5) + " s");
  ro.progress = [&](double f) { progress.update(f); };
  const RunResult r = loop.run(x.selected(), ro);
  const double wall = progress.elapsed();
  progress.done(run_status_to_string(r.status));

  nlohmann::json rec = record_head("simulate", x);
  rec["params_file"] = o.x.params;
  rec["parameters"] = params_json(x.selected(), x.nominal.dof());
  rec.update(result_json(r));
  rec["wall_seconds"] = wall;
  rec["us_per_tick"] = r.ticks > 0 ? 1e6 * wall / static_cast<double>(r.ticks) : 0.0;
  write_file_atomic(o.out + "/timeseries.csv", timeseries_csv(r.trace));
  write_file_atomic(o.out + "/record.json", rec.dump(2) + "\n");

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
  sub->add_flag("--plots", o->plots, "Write PNG figures (gnuplot): tracking, errors, torques");
  r.add(sub, [o] { return run_simulate(*o); });
}

}  // namespace armtune::cli
