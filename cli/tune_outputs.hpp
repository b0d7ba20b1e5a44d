// One tuning run and its outputs, shared by `tune`, `study` and `sweep-weights`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/run_control.hpp"
#include "armtune/optimisers/tuning_config.hpp"
#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/tuning_cost.hpp"
#include "ensemble.hpp"
#include "plots.hpp"

namespace armtune::cli {

struct TuneResult {
  OptimizationResult opt;
  RunResult best_run;  // the best θ re-simulated with signals and metrics (member 0 of an ensemble)
  // With [tuning.ensemble]: every member's re-simulated run at the best θ, their names and how they
  // combine (aggregate_costs of their J is opt.best_value, bit for bit). Empty without an ensemble.
  std::vector<RunResult> member_runs;
  std::vector<std::string> member_names;
  EnsembleAggregate aggregate = EnsembleAggregate::mean;
  double tick_fraction = 1.0;  // simulated / full control ticks (early-termination saving)
  long evaluations = 0, truncated = 0, diverged = 0;
  std::size_t threads = 1;
  std::string simd_target = "scalar";  // the lane kernels' SIMD target, or "scalar" (lanes = 1)
  int lanes = 1;                       // lanes per thread
};

// The cost's counters (TuningCost): evaluations, early stops, divergences, control ticks.
struct CostCounters {
  long evaluations = 0, truncated = 0, diverged = 0, ticks_simulated = 0, ticks_full = 0;
};
CostCounters cost_counters(const TuningCost& cost);
CostCounters operator+(const CostCounters& a, const CostCounters& b);

// What a tuning run takes besides the experiment and its [tuning]: the ensemble whose aggregate J
// is tuned (null or unconfigured: the experiment's scenario alone) and an observer called after
// each iteration's record (e.g. a ProgressLog writing progress.jsonl), after the progress line.
// `tune` interrupts, checkpoints and resumes through the rest (tune_checkpoint.hpp).
struct TuneHooks {
  TuneHooks(const Ensemble* e = nullptr, IterationCallback obs = {}) : ensemble(e), observer(std::move(obs)) {}
  const Ensemble* ensemble = nullptr;
  IterationCallback observer;
  const RunControl* control = nullptr;  // passed to the optimiser (run_control.hpp); null = none
  CostCounters counters_before;         // a resumed run's counters at its checkpoint, added to the result's
  // Called once the cost is built, before its first evaluation (the checkpoint reads its counters).
  std::function<void(const TuningCost&)> cost_ready;
};

// Runs t.optimizer on the experiment's cost from `seed`; progress lines on stderr when asked.
TuneResult tune(const Experiment& x, const TuningConfig& t, std::uint64_t seed, bool progress,
                const std::string& progress_label = "", const TuneHooks& hooks = {});

// best_params.toml: `law`, every parameter of the law (round-trip precision) and [meta].
std::string best_params_toml(const Experiment& x, const TuningConfig& t, const TuneResult& r, std::uint64_t seed);
// convergence.csv: iteration,evaluations,best,mean,diversity,state,w,c1,c2,mutated,wall_seconds
std::string convergence_csv(const std::vector<IterationRecord>& log);
// The record's "ensemble" block: {aggregate, J (the aggregate of the members' J), members: [{index,
// name, J, status, reason}]} of r.member_runs.
nlohmann::json ensemble_json(const TuneResult& r);
// record.json of a tuning run: config, seed, optimizer settings, best θ by name, J, metrics …
nlohmann::json tune_record(const Experiment& x, const TuningConfig& t, const TuneResult& r, std::uint64_t seed);

// Convergence curves (best J per iteration, log scale) of the runs in `dirs` (convergence.csv
// each), written to out_dir/convergence.png. Returns the file.
std::string plot_convergence(const std::string& out_dir, const std::vector<SchemeRun>& runs);

}  // namespace armtune::cli
