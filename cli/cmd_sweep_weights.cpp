// armtune sweep-weights: re-tune with each cost weight raised and lowered (paper Table 5; method.md
// §8.4; issue 5).
#include <cstdio>
#include <memory>
#include <optional>

#include "armtune/analysis/study_config.hpp"
#include "armtune/analysis/study_summary.hpp"
#include "armtune/optimisers/optimizer.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "commands.hpp"
#include "flag_values.hpp"
#include "limits.hpp"
#include "load.hpp"
#include "study_common.hpp"
#include "study_plots.hpp"

namespace armtune::cli {

namespace {

struct SweepWeightsOptions {
  ExperimentArgs x;
  std::string weights;
  double perturb = 0.0;
  std::string optimizer;
  std::size_t runs = 0;
  std::size_t budget = 0;
  long seed_base = -1;
  long threads = 0;
  std::string out = "out/sweep-weights";
  bool plots = false;
  bool force = false;
  Distribution dist;
};

// Position of a canonical weight name in WeightVector.
std::size_t weight_index(const std::string& name) {
  std::size_t i = 0;
  while (i + 1 < kWeightNames.size() && kWeightNames[i] != name) ++i;
  return i;
}

WeightVector weights_of(const Experiment& x) {
  const CostWeights& w = x.cost.weights;
  return {w.w_ss, w.w_tv, w.w_os, w.w_ts};
}

int run_sweep_weights(const SweepWeightsOptions& o) {
  Distribution dist = o.dist;
  validate(dist);
  Loaded l = load_config(o.x);
  check_threads(l.x, o.threads, "--threads");
  if (!l.tuning) throw ConfigError(o.x.config + ": tuning: missing (armtune sweep-weights needs a [tuning] table)");
  if (!l.sweep_weights)
    throw ConfigError(o.x.config +
                      ": sweep_weights: missing (armtune sweep-weights needs a [sweep_weights] table: weights, "
                      "perturb, optimizer, runs)");
  SweepWeightsConfig sw = *l.sweep_weights;
  if (!o.weights.empty()) sw.weights = canonical_weight_list(split_list(o.weights), "--weights");
  if (o.perturb != 0.0) {
    if (!(o.perturb > 0.0 && o.perturb < 1.0)) throw std::invalid_argument("--perturb must be in (0, 1)");
    sw.perturb = o.perturb;
  }
  if (!o.optimizer.empty()) {
    validate_optimizer_list({o.optimizer}, "--optimizer");
    sw.optimizer = o.optimizer;
  }
  if (o.runs > 0) sw.runs = o.runs;
  if (o.seed_base >= 0) sw.seed_base = static_cast<std::uint64_t>(o.seed_base);
  TuningConfig base_t = *l.tuning;
  override_tuning(base_t, sw.optimizer, o.budget, o.threads);

  nlohmann::json extra = {{"seed_base", sw.seed_base}, {"optimizer", sw.optimizer}, {"perturb", sw.perturb}};
  if (l.ensemble.configured()) extra["ensemble"] = ensemble_settings(l.ensemble);
  const nlohmann::json settings = run_settings(l.x, base_t, extra);
  const std::string fp = settings_fingerprint(settings);

  // The cases: the baseline, then each weight raised and lowered. Each is the config loaded again
  // with that weight set, so its record's config holds the weights it was tuned with.
  const WeightVector w0 = weights_of(l.x);
  std::vector<WeightCase> cases;
  cases.push_back({"baseline", "", 1.0, w0, {}});
  for (const std::string& name : sw.weights) {
    const std::size_t i = weight_index(name);
    for (int sign : {+1, -1}) {
      WeightCase c{name + (sign > 0 ? "_up" : "_down"), name, 1.0 + sign * sw.perturb, w0, {}};
      c.weights[i] = w0[i] * c.factor;
      cases.push_back(c);
    }
  }
  std::vector<std::unique_ptr<Loaded>> loads;
  for (const WeightCase& c : cases) {
    ExperimentArgs a = o.x;
    if (!c.weight.empty())
      a.sets.push_back("cost." + c.weight + "=" + format_toml_float(c.weights[weight_index(c.weight)]));
    loads.push_back(std::make_unique<Loaded>(load_config(a)));
  }
  // Job k = (case k / runs, run k % runs + 1), built on demand (TuneJobList).
  auto run_dir = [&](std::size_t k) {
    return o.out + "/runs/" + cases[k / sw.runs].name + "/" + std::to_string(k % sw.runs + 1);
  };
  auto make_job = [&](std::size_t k) {
    const WeightCase& c = cases[k / sw.runs];
    const Loaded& lc = *loads[k / sw.runs];
    const std::size_t r = k % sw.runs + 1;
    TuneJob j;
    j.label = c.name + " run " + std::to_string(r) + "/" + std::to_string(sw.runs);
    j.dir = run_dir(k);
    j.x = &lc.x;
    j.ensemble = &lc.ensemble;
    j.tuning = *lc.tuning;
    override_tuning(j.tuning, sw.optimizer, o.budget, o.threads);
    j.seed = study_run_seed(sw.seed_base, r);
    j.command = "sweep-weights";
    nlohmann::json wj;
    for (std::size_t i = 0; i < 4; ++i) wj[kWeightNames[i]] = c.weights[i];
    j.extra = {{"fingerprint", fp},  {"case", c.name},
               {"weight", c.weight}, {"factor", c.factor},
               {"weights", wj},      {"optimizer", sw.optimizer},
               {"run", r},           {"seed_base", sw.seed_base},
               {"seed", j.seed}};
    return j;
  };
  char header[512];
  std::snprintf(header, sizeof header,
                "sweep-weights: %zu cases x %zu runs with %s, budget %zu evaluations each, output %s", cases.size(),
                sw.runs, sw.optimizer.c_str(), base_t.stop.max_evaluations, o.out.c_str());
  JobListOutcome done = run_job_list(TuneJobList(cases.size() * sw.runs, make_job, "sweep-weights"),
                                     {o.out, "sweep-weights", settings, header, o.force}, dist);
  if (done.exit_code) return *done.exit_code;
  Unit& files = done.folder->unit();

  std::size_t k = 0;
  for (WeightCase& c : cases) {
    for (std::size_t r = 1; r <= sw.runs; ++r, ++k) {
      const FinishedRun f = read_run(run_dir(k));
      if (f.mae_ss.empty()) throw ConfigError(run_dir(k) + "/record.json: no per-joint metrics of the best run");
      c.runs.push_back({f.best_cost, f.mae_ss, f.chatter_pp});
    }
  }
  const std::vector<WeightRow> rows = summarize_weight_sweep(cases);
  char pct[32];
  std::snprintf(pct, sizeof(pct), "%g %%", 100.0 * sw.perturb);
  const std::string context =
      "Config `" + o.x.config + "` on the " + std::string(plant_kind_to_string(l.x.plant.kind)) +
      " plant; each case re-tuned by " + sw.optimizer + " (" + std::to_string(sw.runs) + " run(s), budget " +
      std::to_string(base_t.stop.max_evaluations) + ", seed_base " + std::to_string(sw.seed_base) +
      "); weights changed by ±" + pct + ". Settings fingerprint " + fp + ".";
  files.stage("weights.csv", weight_sweep_csv(rows));
  files.stage("weights.md", weight_sweep_markdown(rows, context));
  files.commit();

  std::printf("%-12s %10s %10s %12s %12s %14s\n", "case", "w_ss", "w_tv", "best J", "J1 MAE", "max chatter");
  for (const WeightRow& r : rows)
    std::printf("%-12s %10.4g %10.4g %12.6g %12.4e %14.5g\n", r.name.c_str(), r.weights[0], r.weights[1],
                r.best_cost_mean, r.mae1_mean, r.chatter_max_mean);
  std::printf("wrote %s/weights.csv, %s/weights.md and runs/<case>/<r>/\n", o.out.c_str(), o.out.c_str());
  if (o.plots) {
    const std::string fig = plot_weight_tradeoff(
        o.out, rows, sw.optimizer + ", ±" + pct + ", " + std::to_string(sw.runs) + " run(s) per case");
    files.adopt_figures({fig});
    std::printf("figure %s\n", fig.c_str());
  }
  return 0;
}

}  // namespace

void register_sweep_weights(Registry& r) {
  auto o = std::make_shared<SweepWeightsOptions>();
  CLI::App* sub = r.app->add_subcommand(
      "sweep-weights", "Re-tune with each cost weight raised and lowered; MAE / chattering per case (resumable)");
  sub->add_option("--config", o->x.config,
                  "Experiment config with [tuning] and [sweep_weights], e.g. configs/study-quick.toml")
      ->required();
  add_list_flag(sub, "--weights", o->weights, {},
                "Comma-separated weights to perturb: w_ss (w1), w_tv (w2), w_os (w3), w_ts (w4) "
                "(default: sweep_weights.weights)");
  add_number_flag(sub, "--perturb", o->perturb, Range::open(0.0, 1.0),
                  "Relative change, in (0, 1) (default: sweep_weights.perturb)");
  add_choice_flag(sub, "--optimizer", o->optimizer, optimizer_names(),
                  "Optimiser that re-tunes each case (default: sweep_weights.optimizer)");
  add_run_set_flags(sub, o->runs, o->budget, o->seed_base, o->threads,
                    "Seeded runs per case (default: sweep_weights.runs)", "sweep_weights");
  add_plant_option(sub, o->x.plant);
  sub->add_option("--out", o->out, "Output directory (re-running resumes it)")->capture_default_str();
  sub->add_flag("--plots", o->plots, "Write tradeoff.png (MAE against chattering per case)");
  add_force_option(sub, o->force);
  add_plot_format_option(sub);
  add_set_option(sub, o->x.sets);
  add_distribution_options(sub, o->dist);
  r.add(sub, [o] { return run_sweep_weights(*o); });
}

}  // namespace armtune::cli
