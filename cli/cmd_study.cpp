// armtune study: K seeded runs per optimiser at one budget, summarised with rank tests against
// ASPSO (paper Table 4, Fig. 14–15; method.md §8.5; issue 5).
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

struct StudyOptions {
  ExperimentArgs x;
  std::string optimizers;
  std::size_t runs = 0;
  std::size_t budget = 0;
  long seed_base = -1;
  long threads = 0;
  long lanes = -1;
  std::string out = "out/study";
  bool plots = false;
  bool force = false;
  Distribution dist;
};

int run_study(const StudyOptions& o) {
  Distribution dist = o.dist;
  validate(dist);
  Loaded l = load_config(o.x);
  check_threads(l.x, o.threads, "--threads");
  if (!l.tuning) throw ConfigError(o.x.config + ": tuning: missing (armtune study needs a [tuning] table)");
  if (!l.study)
    throw ConfigError(o.x.config + ": study: missing (armtune study needs a [study] table: optimizers, runs)");
  StudyConfig sc = *l.study;
  if (!o.optimizers.empty()) {
    sc.optimizers = split_list(o.optimizers);
    validate_optimizer_list(sc.optimizers, "--optimizers");
  }
  if (o.runs > 0) sc.runs = o.runs;
  if (o.seed_base >= 0) sc.seed_base = static_cast<std::uint64_t>(o.seed_base);
  TuningConfig base = *l.tuning;
  override_tuning(base, "", o.budget, o.threads);
  override_lanes(base, o.lanes);

  nlohmann::json extra = {{"seed_base", sc.seed_base}};
  if (l.ensemble.configured()) extra["ensemble"] = ensemble_settings(l.ensemble);
  const nlohmann::json settings = run_settings(l.x, base, extra);
  const std::string fp = settings_fingerprint(settings);

  // Job k = (optimiser k / runs, run k % runs + 1), built on demand (TuneJobList).
  auto run_dir = [&](std::size_t k) {
    return o.out + "/runs/" + optimizer_dir_name(sc.optimizers[k / sc.runs]) + "/" + std::to_string(k % sc.runs + 1);
  };
  auto make_job = [&](std::size_t k) {
    const std::string& name = sc.optimizers[k / sc.runs];
    const std::size_t r = k % sc.runs + 1;
    TuneJob j;
    j.label = name + " run " + std::to_string(r) + "/" + std::to_string(sc.runs);
    j.dir = run_dir(k);
    j.x = &l.x;
    j.ensemble = &l.ensemble;
    j.tuning = base;
    override_tuning(j.tuning, name, 0, 0);
    j.seed = study_run_seed(sc.seed_base, r);
    j.command = "study";
    j.extra = {{"fingerprint", fp}, {"optimizer", name}, {"run", r}, {"seed_base", sc.seed_base}, {"seed", j.seed}};
    return j;
  };
  char header[512];
  std::snprintf(
      header, sizeof header, "study: %zu optimisers x %zu runs, budget %zu evaluations each, %s plant, output %s",
      sc.optimizers.size(), sc.runs, base.stop.max_evaluations, plant_kind_to_string(l.x.plant.kind), o.out.c_str());
  JobListOutcome done = run_job_list(TuneJobList(sc.optimizers.size() * sc.runs, make_job, "study"),
                                     {o.out, "study", settings, header, o.force}, dist);
  if (done.exit_code) return *done.exit_code;
  Unit& files = done.folder->unit();

  // Everything below is read back from the run directories, so a resumed study writes the same
  // bytes as an uninterrupted one.
  std::vector<StudySample> samples;
  std::vector<StudySeries> series;
  std::size_t k = 0;
  for (const std::string& name : sc.optimizers) {
    StudySample s{name, {}};
    StudySeries p;
    p.optimizer = name;
    std::vector<StepCurve> by_iter, by_eval;
    for (std::size_t r = 1; r <= sc.runs; ++r, ++k) {
      const FinishedRun f = read_run(run_dir(k));
      s.runs.push_back({f.best_cost, f.mae_ss.empty() ? kMissing : f.mae_ss[0], f.evaluations});
      p.best_costs.push_back(f.best_cost);
      if (o.plots) {
        auto [ci, ce] = read_convergence_curves(run_dir(k));
        by_iter.push_back(std::move(ci));
        by_eval.push_back(std::move(ce));
      }
    }
    if (o.plots) {
      p.by_iteration = step_curve_band(by_iter);
      p.by_evaluations = step_curve_band(by_eval);
    }
    samples.push_back(std::move(s));
    series.push_back(std::move(p));
  }
  const std::vector<StudyRow> rows = summarize_study(samples, "aspso");
  const std::string context =
      "Config `" + o.x.config + "` on the " + std::string(plant_kind_to_string(l.x.plant.kind)) + " plant; " +
      std::to_string(sc.runs) + " runs per optimiser, budget " + std::to_string(base.stop.max_evaluations) +
      " evaluations per run. Run r uses seed splitmix64(seed_base XOR splitmix64(r)) with seed_base = " +
      std::to_string(sc.seed_base) + ", the same for every optimiser (common random numbers). Settings fingerprint " +
      fp + ".";
  files.stage("summary.csv", study_summary_csv(rows));
  files.stage("summary.md", study_summary_markdown(rows, "aspso", context));
  files.commit();

  std::printf("%-20s %4s %12s %12s %12s %10s %12s %11s %9s %6s\n", "optimizer", "runs", "best", "median", "mean", "std",
              "worst", "J1 MAE", "p", "A12");
  for (const StudyRow& r : rows) {
    std::printf("%-20s %4zu %12.6g %12.6g %12.6g %10.4g %12.6g %11.4e ", r.optimizer.c_str(), r.cost.n, r.cost.best,
                r.cost.median, r.cost.mean, r.cost.std, r.cost.worst, r.mae1_mean);
    if (r.compared)
      std::printf("%9.3g %6.3f (%s)\n", r.p_value, r.a12, r.p_method.c_str());
    else
      std::printf("%9s %6s\n", "-", "-");
  }
  std::printf("wrote %s/summary.csv, %s/summary.md and runs/<optimizer>/<r>/\n", o.out.c_str(), o.out.c_str());
  if (o.plots) {
    const std::string sub = std::to_string(sc.runs) + " runs, budget " + std::to_string(base.stop.max_evaluations);
    const std::vector<std::string> figs = {plot_study_boxplot(o.out, series, sub),
                                           plot_study_convergence(o.out, series, sub)};
    files.adopt_figures(figs);
    for (const std::string& f : figs) std::printf("figure %s\n", f.c_str());
  }
  return 0;
}

}  // namespace

void register_study(Registry& r) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* sub = r.app->add_subcommand(
      "study", "K seeded tuning runs per optimiser at one budget, with rank tests against ASPSO (resumable)");
  sub->add_option("--config", o->x.config, "Experiment config with [tuning] and [study], e.g. configs/study-quick.toml")
      ->required();
  add_list_flag(sub, "--optimizers", o->optimizers, optimizer_names(),
                "Comma-separated optimisers, e.g. aspso,pso,nlopt:GN_CRS2_LM (default: study.optimizers)");
  add_run_set_flags(sub, o->runs, o->budget, o->seed_base, o->threads, "Runs per optimiser K (default: study.runs)",
                    "study");
  add_lanes_option(sub, o->lanes);
  add_plant_option(sub, o->x.plant);
  add_law_option(sub, o->x.law);
  sub->add_option("--out", o->out, "Output directory (re-running resumes it)")->capture_default_str();
  sub->add_flag("--plots", o->plots, "Write boxplot.png (Fig. 15) and convergence.png (Fig. 14)");
  add_force_option(sub, o->force);
  add_plot_format_option(sub);
  add_set_option(sub, o->x.sets);
  add_distribution_options(sub, o->dist);
  r.add(sub, [o] { return run_study(*o); });
}

}  // namespace armtune::cli
