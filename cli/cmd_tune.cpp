// armtune tune: tune the law's parameters with ASPSO, PSO or an NLopt global method (issue 4).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <filesystem>
#include <optional>
#include <sstream>
#include <thread>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/toolkit/parallel.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "armtune/toolkit/tuning_cost.hpp"
#include "commands.hpp"
#include "flag_values.hpp"
#include "output_folder.hpp"
#include "study_common.hpp"
#include "limits.hpp"
#include "load.hpp"
#include "plots.hpp"
#include "progress.hpp"
#include "progress_log.hpp"
#include "tune_outputs.hpp"
#include "tune_session.hpp"

namespace armtune::cli {

namespace {

struct TuneOptions {
  ExperimentArgs x;
  std::string optimizer;
  long seed = -1;
  std::size_t budget = 0;
  long threads = 0;
  long lanes = -1;
  std::string out = "out/tune";
  bool plots = false;
  std::string resume;              // --resume D
  std::vector<std::string> given;  // the options given on the command line
  bool force = false;
};

// The re-run hint keeps every --set of the tuning run (quoted for a POSIX shell).
std::string sets_text(const std::vector<std::string>& sets) {
  std::string s;
  for (const std::string& a : sets) s += " --set '" + a + "'";
  return s;
}

// --resume D: the run's own options from D's checkpoint; only --threads and --lanes may change.
TuneInvocation resolve_invocation(TuneOptions& o, std::optional<TuneCheckpoint>& cp) {
  if (o.resume.empty()) {
    if (o.x.config.empty()) throw ConfigError("--config: required (or --resume D to continue an interrupted tune)");
    return {std::filesystem::current_path().string(), o.x, o.optimizer, o.seed, o.budget, o.threads, o.lanes, o.plots};
  }
  for (const std::string& f : o.given)
    if (f != "--resume" && f != "--threads" && f != "--lanes")
      throw ConfigError(f + ": not with --resume (the run's options are read from " + o.resume +
                        "/checkpoint; only --threads and --lanes may change)");
  cp = read_tune_checkpoint(o.resume);
  TuneInvocation inv = cp->invocation;
  auto given = [&](const char* f) { return std::find(o.given.begin(), o.given.end(), f) != o.given.end(); };
  if (given("--threads")) inv.threads = o.threads;
  if (given("--lanes")) inv.lanes = o.lanes;
  o.x = inv.x;
  o.optimizer = inv.optimizer;
  o.seed = inv.seed;
  o.budget = inv.budget;
  o.threads = inv.threads;
  o.lanes = inv.lanes;
  o.plots = inv.plots;
  o.out = o.resume;
  return inv;
}

int run_tune(TuneOptions o) {
  std::optional<TuneCheckpoint> cp;
  const TuneInvocation inv = resolve_invocation(o, cp);
  Loaded l = load_config(o.x);
  check_threads(l.x, o.threads, "--threads");
  if (!l.tuning) throw ConfigError(o.x.config + ": tuning: missing (armtune tune needs a [tuning] table)");
  TuningConfig& t = *l.tuning;
  override_tuning(t, o.optimizer, o.budget, o.threads);
  override_lanes(t, o.lanes);
  const std::uint64_t seed = o.seed >= 0 ? static_cast<std::uint64_t>(o.seed) : l.x.seed;
  const std::string fp = tune_fingerprint(l, t, seed);
  TuneSession session(o.out, inv, fp, t, cp ? &*cp : nullptr);  // refuses a changed config, writes nothing
  OutputFolder folder = OutputFolder::open(o.out, {"tune", fp}, FolderAccess::exclusive, o.force);
  const TuneResult res = tune(l.x, t, seed, /*progress=*/true, "", session.hooks(&l.ensemble));

  const std::string params = best_params_toml(l.x, t, res, seed);
  Unit& files = folder.unit();
  files.stage("best_params.toml", params);
  files.stage("convergence.csv", convergence_csv(res.opt.log));
  nlohmann::json rec = tune_record(l.x, t, res, seed);
  rec["command"] = "tune";
  session.annotate(rec, res);
  files.stage("record.json", rec.dump(2) + "\n");
  files.commit();
  if (TuneSession::interrupted(res)) return session.finish(res);
  session.finish(res);

  std::printf("%s on the %s plant, seed %llu: best J = %.10g after %zu evaluations (%s), %.1f s wall\n",
              t.optimizer.c_str(), plant_kind_to_string(l.x.plant.kind), static_cast<unsigned long long>(seed),
              res.opt.best_value, res.opt.evaluations, res.opt.stop_reason.c_str(), res.opt.wall_seconds);
  const std::vector<std::string> labels = t.space.labels();
  const std::vector<double> phys = t.space.to_physical(res.opt.best_x.data());
  for (std::size_t k = 0; k < labels.size(); ++k) std::printf("  %-8s = %.6g\n", labels[k].c_str(), phys[k]);
  for (const std::string& b : t.space.on_bound(res.opt.best_x.data()))
    std::printf("note: on bound: %s — the optimum may lie beyond it; widen the bound to find out\n", b.c_str());
  std::printf("re-simulated: J = %.10g (%s), joint-1 steady-state MAE %.4e rad\n", res.best_run.J,
              run_status_to_string(res.best_run.status),
              res.best_run.metrics.empty() ? 0.0 : res.best_run.metrics[0].mae_ss);
  for (std::size_t k = 0; k < res.member_runs.size(); ++k)
    std::printf("  member %zu %-12s J = %.10g (%s)\n", k, res.member_names[k].c_str(), res.member_runs[k].J,
                run_status_to_string(res.member_runs[k].status));
  if (!res.member_runs.empty())
    std::printf("ensemble of %zu members, %s of their J = %.10g\n", res.member_runs.size(),
                aggregate_to_string(res.aggregate), res.opt.best_value);
  std::printf("early termination: %.1f %% of control ticks simulated (%ld of %ld evaluations stopped early)\n",
              100.0 * res.tick_fraction, res.truncated, res.evaluations);
  std::printf("wrote %s/best_params.toml, %s/convergence.csv, %s/record.json\n", o.out.c_str(), o.out.c_str(),
              o.out.c_str());
  // --law changed the law: the re-run must name it, the file's `controller` may be another one.
  const std::string law_opt =
      o.x.law.empty() && t.law == l.x.controller ? "" : std::string(" --controller ") + law_to_string(t.law);
  if (res.member_runs.empty())
    std::printf("re-run: armtune simulate --config %s --plant %s%s%s --params %s/best_params.toml\n", o.x.config.c_str(),
                plant_kind_to_string(l.x.plant.kind), law_opt.c_str(), sets_text(o.x.sets).c_str(), o.out.c_str());
  else
    std::printf("re-run member k: armtune simulate --config %s%s%s --params %s/best_params.toml --member k\n",
                o.x.config.c_str(), law_opt.c_str(), sets_text(o.x.sets).c_str(), o.out.c_str());
  if (o.plots) {
    const std::string fig = plot_convergence(o.out, {{t.optimizer, o.out}});
    files.adopt_figures({fig});
    std::printf("figure %s\n", fig.c_str());
  }
  return 0;
}

}  // namespace

void register_tune(Registry& r) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* sub = r.app->add_subcommand("tune", "Tune the controller's parameters ([tuning] of the config)");
  sub->add_option("--config", o->x.config, "Experiment config with a [tuning] table (required unless --resume)");
  sub->add_option("--resume", o->resume,
                  "Continue the interrupted tune whose --out is D, from its checkpoint (docs/cli.md); "
                  "only --threads and --lanes may be given with it")
      ->type_name("D");
  add_choice_flag(sub, "--optimizer", o->optimizer, optimizer_names(),
                  "aspso | pso | nlopt:GN_DIRECT_L | nlopt:GN_CRS2_LM | nlopt:GN_ISRES | nlopt:GN_ESCH | "
                  "nlopt:GN_MLSL_LDS (default: tuning.optimizer)");
  add_integer_flag(sub, "--seed", o->seed, 0, std::numeric_limits<long>::max(),
                   "Optimiser seed (default: the config's seed)");
  add_integer_flag(sub, "--budget", o->budget, 1, kMaxEvaluations,
                   "Evaluation budget (default: tuning.budget; given here it replaces the iteration cap)");
  add_integer_flag(sub, "--threads", o->threads, 0, static_cast<long>(kMaxThreads),
                   "Evaluation threads (default: tuning.threads; 0 = every core)");
  add_lanes_option(sub, o->lanes);
  add_plant_option(sub, o->x.plant);
  add_law_option(sub, o->x.law);
  sub->add_option("--out", o->out, "Output directory")->capture_default_str();
  sub->add_flag("--plots", o->plots, "Write the convergence figure (paper Fig. 14)");
  add_force_option(sub, o->force);
  add_plot_format_option(sub);
  add_set_option(sub, o->x.sets);
  r.add(sub, [o, sub] {
    o->given.clear();
    for (const CLI::Option* opt : sub->get_options())
      if (opt->count() > 0 && !opt->get_lnames().empty()) o->given.push_back("--" + opt->get_lnames().front());
    return run_tune(*o);
  });
}

}  // namespace armtune::cli
