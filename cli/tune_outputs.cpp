#include "tune_outputs.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <sstream>

#include "armtune/toolkit/parallel.hpp"
#include "armtune/toolkit/readers/params_file.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "armtune/toolkit/tuning_cost.hpp"
#include "field_json.hpp"
#include "progress.hpp"

namespace armtune::cli {

namespace {
nlohmann::json settings_json(const TuningConfig& t) {
  nlohmann::json j;
  j["optimizer"] = t.optimizer;
  j["stop"] = fields_json(stop_fields(), t.stop);
  j["aspso"] = fields_json(aspso_fields(), t.settings.aspso);
  j["pso"] = fields_json(pso_fields(), t.settings.pso);
  j["nlopt"] = fields_json(nlopt_fields(), t.settings.nlopt);
  nlohmann::json space = nlohmann::json::array();
  for (const ParameterDef& d : t.space.definitions())
    space.push_back({{"name", d.label()},
                     {"tuned", d.tuned},
                     {"lower", d.lower},
                     {"upper", d.upper},
                     {"scale", d.log_scale ? "log" : "linear"},
                     {"value", d.value}});
  j["parameter_space"] = space;
  return j;
}
}  // namespace

nlohmann::json ensemble_json(const TuneResult& r) {
  nlohmann::json members = nlohmann::json::array();
  std::vector<double> J;
  for (std::size_t k = 0; k < r.member_runs.size(); ++k) {
    const RunResult& m = r.member_runs[k];
    members.push_back({{"index", k},
                       {"name", r.member_names.at(k)},
                       {"J", m.J},
                       {"status", run_status_to_string(m.status)},
                       {"reason", m.reason}});
    J.push_back(m.J);
  }
  return {
      {"aggregate", aggregate_to_string(r.aggregate)}, {"J", aggregate_costs(J, r.aggregate)}, {"members", members}};
}

CostCounters cost_counters(const TuningCost& cost) {
  return {cost.evaluations(), cost.truncated(), cost.diverged(), cost.ticks_simulated(), cost.ticks_full()};
}

CostCounters operator+(const CostCounters& a, const CostCounters& b) {
  return {a.evaluations + b.evaluations, a.truncated + b.truncated, a.diverged + b.diverged,
          a.ticks_simulated + b.ticks_simulated, a.ticks_full + b.ticks_full};
}

TuneResult tune(const Experiment& x, const TuningConfig& t, std::uint64_t seed, bool progress,
                const std::string& progress_label, const TuneHooks& hooks) {
  TuneResult res;
  res.threads = resolve_threads(t.threads);
  const bool ensemble = hooks.ensemble && hooks.ensemble->configured();
  // without an ensemble this is the single-scenario cost, identical to TuningCost(x, space, threads)
  TuningCost cost(x, ensemble ? hooks.ensemble->experiments(x) : std::vector<const Experiment*>{&x},
                  ensemble ? hooks.ensemble->aggregate : EnsembleAggregate::mean, t.space, res.threads);
  cost.use_lanes(t.lanes);
  res.simd_target = cost.simd_target();
  res.lanes = cost.lanes();
  if (hooks.cost_ready) hooks.cost_ready(cost);
  OptimizerSettings settings = t.settings;
  settings.aspso.threads = res.threads;
  settings.pso.threads = res.threads;
  std::unique_ptr<Optimizer> opt = make_optimizer(t.optimizer, settings);
  const std::string label = progress_label.empty() ? "tune " + t.optimizer : progress_label;
  Progress p(label + " (" + std::to_string(t.space.dimension()) + "-D, budget " +
             std::to_string(t.stop.max_evaluations) + ", " + std::to_string(res.threads) + " threads, " +
             res.simd_target + " × " + std::to_string(res.lanes) + " lanes)");
  IterationCallback line;
  if (progress) {
    line = [&](const IterationRecord& r) {
      const double f = static_cast<double>(r.evaluations) / static_cast<double>(t.stop.max_evaluations);
      const double el = p.elapsed();
      std::fprintf(
          stderr, "%s: iter %zu, %zu/%zu evaluations, best J %.6g, mean %.4g, state %s, %.0f s elapsed, ~%.0f s left\n",
          label.c_str(), r.iteration, r.evaluations, t.stop.max_evaluations, r.best, r.mean, r.state.c_str(), el,
          f > 0 ? el * (1 - f) / f : 0.0);
    };
  }
  const IterationCallback cb = [&](const IterationRecord& r) {
    if (line) line(r);
    if (hooks.observer) hooks.observer(r);
  };
  res.opt = opt->minimize(cost, t.stop, seed, cb, hooks.control);
  const CostCounters c = hooks.counters_before + cost_counters(cost);
  res.evaluations = c.evaluations;
  res.truncated = c.truncated;
  res.diverged = c.diverged;
  res.tick_fraction =
      c.ticks_full > 0 ? static_cast<double>(c.ticks_simulated) / static_cast<double>(c.ticks_full) : 1.0;
  if (ensemble) {
    res.member_runs = cost.evaluate_members(res.opt.best_x.data());
    res.member_names = hooks.ensemble->names;
    res.aggregate = hooks.ensemble->aggregate;
    res.best_run = res.member_runs.front();
  } else {
    res.best_run = cost.evaluate_detailed(res.opt.best_x.data());
  }
  // A tuning run writes no time series: keep the metrics, drop the recorded signals at once
  // (a study holds a TuneResult per job while it builds the job's files).
  res.best_run.trace = Trace{};
  for (RunResult& m : res.member_runs) m.trace = Trace{};
  if (progress) p.done("best J " + std::to_string(res.opt.best_value));
  return res;
}

std::string best_params_toml(const Experiment& x, const TuningConfig& t, const TuneResult& r, std::uint64_t seed) {
  std::ostringstream os;
  ControllerSpec spec = x.controllers.at(t.law);
  t.space.apply(r.opt.best_x.data(), spec);
  os << "# Parameters found by `armtune tune` (" << t.optimizer << ", seed " << seed << ").\n"
     << "# Load with: armtune simulate --config " << x.config_path << " --plant " << plant_kind_to_string(x.plant.kind)
     << " --params <this file>\n";
  os << params_toml(spec, x.nominal.dof());
  // TOML integers are signed 64-bit: a study's run seed (a SplitMix64 output) may not fit, and an
  // unreadable file could not be passed back with --params; such a seed is written as text.
  const std::string seed_toml = seed <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())
                                    ? std::to_string(seed)
                                    : "\"" + std::to_string(seed) + "\"";
  os << "\n[meta]\noptimizer = \"" << t.optimizer << "\"\nseed = " << seed_toml
     << "\nbest_J = " << toml_float(r.opt.best_value) << "\nevaluations = " << r.opt.evaluations << "\nconfig = \""
     << x.config_path << "\"\nplant = \"" << plant_kind_to_string(x.plant.kind) << "\"\n";
  const std::vector<std::string> on_bound = t.space.on_bound(r.opt.best_x.data());
  if (!on_bound.empty()) {
    os << "on_bound = [";
    for (std::size_t k = 0; k < on_bound.size(); ++k) os << (k ? ", " : "") << "\"" << on_bound[k] << "\"";
    os << "]  # the optimum sits on these bounds of the space: widen them to know whether it is one\n";
  }
  if (!r.member_runs.empty()) {
    // the tuned J is the ensemble's: `simulate --member k` re-runs member k (method.md §6.6)
    os << "aggregate = \"" << aggregate_to_string(r.aggregate) << "\"\nmembers = [";
    for (std::size_t k = 0; k < r.member_names.size(); ++k) os << (k ? ", " : "") << "\"" << r.member_names[k] << "\"";
    os << "]\nmember_J = [";
    for (std::size_t k = 0; k < r.member_runs.size(); ++k) os << (k ? ", " : "") << toml_float(r.member_runs[k].J);
    os << "]\n";
  }
  return os.str();
}

std::string convergence_csv(const std::vector<IterationRecord>& log) {
  std::string s = "iteration,evaluations,best,mean,diversity,state,w,c1,c2,mutated,wall_seconds\n";
  char buf[320];
  for (const IterationRecord& r : log) {
    std::snprintf(buf, sizeof(buf), "%zu,%zu,%.12g,%.12g,%.6g,%s,%.6g,%.6g,%.6g,%zu,%.3f\n", r.iteration, r.evaluations,
                  r.best, r.mean, r.diversity, r.state.c_str(), r.w, r.c1, r.c2, r.mutated, r.wall_seconds);
    s += buf;
  }
  return s;
}

nlohmann::json tune_record(const Experiment& x, const TuningConfig& t, const TuneResult& r, std::uint64_t seed) {
  nlohmann::json rec = record_head("tune", x);
  rec["seed"] = seed;
  rec["optimizer_settings"] = settings_json(t);
  nlohmann::json best = nlohmann::json::object();
  const std::vector<std::string> labels = t.space.labels();
  const std::vector<double> phys = t.space.to_physical(r.opt.best_x.data());
  for (std::size_t k = 0; k < labels.size(); ++k) best[labels[k]] = phys[k];
  rec["best_theta"] = best;
  rec["best_x_normalised"] = r.opt.best_x;
  // An optimum on a bound is reported, not hidden: the bound may be what stopped it.
  rec["on_bound"] = t.space.on_bound(r.opt.best_x.data());
  rec["best_J"] = r.opt.best_value;
  rec["evaluations"] = r.opt.evaluations;
  rec["iterations"] = r.opt.iterations;
  rec["stop_reason"] = r.opt.stop_reason;
  rec["wall_seconds"] = r.opt.wall_seconds;
  rec["threads"] = r.threads;
  rec["simd"] = {{"target", r.simd_target}, {"lanes", r.lanes}};
  rec["early_termination"] = {{"tick_fraction_simulated", r.tick_fraction},
                              {"evaluations_stopped_early", r.truncated},
                              {"evaluations_diverged", r.diverged}};
  rec["best_run"] = result_json(r.best_run);
  if (!r.member_runs.empty()) rec["ensemble"] = ensemble_json(r);
  return rec;
}

std::string plot_convergence(const std::string& out_dir, const std::vector<SchemeRun>& runs) {
  std::ostringstream os;
  // linear y: the best-so-far curve spans well under a decade once the first iteration is done
  os << "set datafile separator ','\nset grid\nset xlabel 'iteration'\nset ylabel 'best cost J so far'\n"
     << "set title 'Convergence (best cost so far)'\nset key top right\nplot ";
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"};
  for (std::size_t k = 0; k < runs.size(); ++k)
    os << (k ? ", " : "") << "'" << runs[k].dir
       << "/convergence.csv' every ::1 using 1:3 with linespoints lw 2 pt 7 ps 0.6 lc rgb '" << colours[k % 7]
       << "' title '" << runs[k].label << "'";
  os << "\n";
  const std::string base = out_dir + "/convergence";
  return run_gnuplot(base + ".gp", os.str(), base + ".png");
}

}  // namespace armtune::cli
