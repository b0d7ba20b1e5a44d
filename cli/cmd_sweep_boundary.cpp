// armtune sweep-boundary: boundary-layer sensitivity (method.md §8.2–8.3, issue 6; the paper's Figs. 9–10).
// Simulates the selected law (parameters from the config, or --params) for log-spaced values of
// δ (the surface's layer) or Φ (the reaching law's layer, a common multiplier on the configured
// per-joint vector), records steady-state MAE and chattering amplitude per joint, and fits each
// curve with Ceres (analysis/boundary_sweep.hpp, curve_fit.hpp).
//
// Outputs in --out: sweep.csv (one row per point and joint), fit.json (per joint and metric:
// model, parameters, standard errors, covariance, R², residuals, convergence), fit.md (the
// tables printed on stdout), record.json (record head + settings + per-point summary), and with
// --plots sweep_<param>.png (joint 1) and sweep_<param>_joints.png (all joints) with their .gp
// scripts. Exit code: 0 every run ok; 1 a run diverged or was cut short (its point is left out of
// the fits, the files are still written); 2 bad input (nothing written). A fit that fails is
// reported in the tables and fit.json (ok = false, with the reason), not an error.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "armtune/analysis/boundary_sweep.hpp"
#include "armtune/config/format.hpp"
#include "armtune/toolkit/parallel.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "commands.hpp"
#include "curve_solver_module.hpp"
#include "flag_values.hpp"
#include "limits.hpp"
#include "load.hpp"
#include "plots.hpp"
#include "progress.hpp"
#include "study_common.hpp"
#include "sweep_boundary_jobs.hpp"
#include "sweep_plots.hpp"

namespace armtune::cli {

namespace {

// Flags that replace a [sweep_boundary] value when given (CLI::Option::count() > 0).
struct SweepOptions {
  ExperimentArgs x;
  std::string param;
  double span = 0.0, loss_scale = 0.0;
  int points = 0, threads = 0;
  std::string fit_model, loss;
  CLI::Option *span_opt = nullptr, *points_opt = nullptr, *threads_opt = nullptr, *fit_opt = nullptr,
              *loss_opt = nullptr, *loss_scale_opt = nullptr;
  std::string out;
  bool plots = false;
  bool force = false;
  Distribution dist;
};

std::string e3(double v) { return format_e(v, 3); }
std::string g4(double v) { return format_g(v, 4); }

// NaN/inf as null (JSON has no NaN).
nlohmann::json jnum(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
nlohmann::json jvec(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double d : v) a.push_back(jnum(d));
  return a;
}

nlohmann::json curve_json(const SweepCurveFit& c) {
  nlohmann::json j;
  j["joint"] = c.joint + 1;
  j["metric"] = c.metric;
  j["x"] = jvec(c.x);
  j["y"] = jvec(c.y);
  j["ok"] = c.ok;
  if (!c.ok) {
    j["error"] = c.error;
    return j;
  }
  const FitResult& f = c.fit;
  j["model"] = curve_model_name(f.model);
  j["names"] = f.names;
  j["params"] = jvec(f.parameters);
  j["std_errors"] = jvec(f.standard_errors);
  nlohmann::json cov = nlohmann::json::array();
  for (Eigen::Index r = 0; r < f.covariance.rows(); ++r) {
    std::vector<double> row(f.covariance.cols());
    for (Eigen::Index k = 0; k < f.covariance.cols(); ++k) row[static_cast<std::size_t>(k)] = f.covariance(r, k);
    cov.push_back(jvec(row));
  }
  j["covariance"] = cov;
  j["r_squared"] = jnum(f.r_squared);
  j["residuals"] = jvec(f.residuals);
  j["ssr"] = jnum(f.ssr);
  j["residual_variance"] = jnum(f.residual_variance);
  j["n"] = f.n;
  j["dof"] = f.dof;
  j["converged"] = f.converged;
  j["covariance_ok"] = f.covariance_ok;
  j["exponent_at_bound"] = f.exponent_at_bound;
  j["report"] = f.report;
  return j;
}

// "a = 1.2e-04 ± 3.0e-06, b = …" for a fitted curve, or why it failed.
std::string params_text(const SweepCurveFit& c) {
  if (!c.ok) return "fit failed: " + c.error;
  std::string s;
  for (std::size_t i = 0; i < c.fit.names.size(); ++i) {
    if (i) s += ", ";
    s += c.fit.names[i] + " = " + e3(c.fit.parameters[i]);
    if (c.fit.is_free[i]) s += " ± " + (c.fit.covariance_ok ? e3(c.fit.standard_errors[i]) : std::string("n/a"));
  }
  return s;
}

std::string points_table(const BoundarySweep& sw) {
  std::ostringstream os;
  const std::string name = sw.param == "delta" ? "δ" : "Φ_1";
  os << "| k | multiplier | " << name << " | MAE_ss J1 [rad] | chatter J1 [N·m] | recovery J1 [s] | status |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& p : sw.points) {
    os << "| " << p.index << " | " << g4(p.multiplier) << " | " << g4(p.value[0]) << " | ";
    if (!p.metrics.empty())
      os << e3(p.metrics[0].mae_ss) << " | " << e3(p.metrics[0].chatter_pp) << " | " << g4(p.metrics[0].recovery_time);
    else
      os << "– | – | –";
    os << " | " << run_status_to_string(p.status) << (p.reason.empty() ? "" : ": " + p.reason) << " |\n";
  }
  return os.str();
}

std::string fits_table(const std::vector<SweepCurveFit>& fits, const std::string& model) {
  std::ostringstream os;
  os << "| joint | metric | " << model
     << " fit: parameter ± standard error | R² | converged |\n|---|---|---|---|---|\n";
  for (const auto& c : fits) {
    os << "| " << c.joint + 1 << " | " << c.metric << " | " << params_text(c) << " | "
       << (c.ok ? (std::isfinite(c.fit.r_squared) ? g4(c.fit.r_squared) : std::string("n/a (flat)")) : "–") << " | "
       << (c.ok ? (c.fit.converged ? "yes" : "no") + std::string(c.fit.exponent_at_bound ? ", c at bound" : "") : "–")
       << " |\n";
  }
  return os.str();
}

std::string sweep_csv(const BoundarySweep& sw) {
  std::string s =
      "index,multiplier,joint,value,status,mae_ss,chatter_pp,recovery_time,max_abs_e_ss,torque_tv,J,"
      "wall_seconds\n";
  char buf[320];
  for (const auto& p : sw.points)
    for (std::size_t j = 0; j < p.value.size(); ++j) {
      const JointMetrics m = j < p.metrics.size() ? p.metrics[j] : JointMetrics{};
      std::snprintf(buf, sizeof buf, "%zu,%.12g,%zu,%.12g,%s,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.4f\n", p.index,
                    p.multiplier, j + 1, p.value[j], run_status_to_string(p.status), m.mae_ss, m.chatter_pp,
                    m.recovery_time, m.max_abs_e_ss, m.torque_tv, p.J, p.wall_seconds);
      s += buf;
    }
  return s;
}

// ---- the command --------------------------------------------------------------------------------

// The sweep's points into `sw`: simulated here, in parallel, by a plain run into a folder without
// points/ (as before issue 15, no per-point files); else as a job list (--mpi, --shard, or a
// folder that already has points/ from such a run), read back from points/<k>/point.json.
// Either way the folder is opened (output_folder.hpp) before any work, with the points' settings
// as its claim, into `out`. Returns the exit code when this process does not write the summary
// (job_list.hpp).
std::optional<int> compute_sweep(const SweepOptions& o, const Experiment& x, const BoundarySweepSettings& sweep,
                                 const Distribution& dist, std::optional<OutputFolder>& out, BoundarySweep& sw,
                                 double& wall) {
  const std::string what = "sweep-boundary " + sweep.param + ": " + std::to_string(sweep.points) + " runs of " +
                           g4(x.scenario.horizon) + " s, " + law_to_string(x.controller) + " on the " +
                           std::string(plant_kind_to_string(x.plant.kind)) + " plant";
  const nlohmann::json settings = sweep_point_settings(x, sweep, o.x.params);
  const JobFolder folder{o.out, "sweep-boundary", settings, what, o.force};
  if (!dist.distributed() && !std::filesystem::exists(o.out + "/points")) {
    out.emplace(open_job_folder(folder, FolderAccess::exclusive));
    Progress progress(what);
    sw = run_boundary_sweep(x, sweep, [&](std::size_t done, std::size_t total) {
      progress.update(static_cast<double>(done) / static_cast<double>(total));
    });
    wall = progress.elapsed();
    progress.done(std::to_string(sw.threads_used) + " threads");
    return std::nullopt;
  }
  const auto t0 = std::chrono::steady_clock::now();
  const SweepPointJobs jobs(x, plan_boundary_sweep(x, sweep), o.out, settings_fingerprint(settings));
  JobListOutcome done = run_job_list(jobs, folder, dist);
  if (done.exit_code) return done.exit_code;
  out.emplace(std::move(*done.folder));
  // The thread count a one-process sweep reports, so that record.json does not depend on the mode.
  sw = jobs.read_back(static_cast<int>(
      resolve_threads(static_cast<std::size_t>(sweep.threads), static_cast<std::size_t>(sweep.points))));
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::nullopt;
}

int run_sweep_boundary(SweepOptions o) {
  Distribution dist = o.dist;
  validate(dist);
  const Loaded l = load_config(o.x);
  const Experiment& x = l.x;
  if (!l.sweep_boundary)
    throw ConfigError(o.x.config + ": sweep_boundary: missing (armtune sweep-boundary reads span, points, threads " +
                      "and [sweep_boundary.fit] from it)");
  BoundarySweepSettings sweep = l.sweep_boundary->sweep;
  SweepFitSettings fit = l.sweep_boundary->fit;
  sweep.param = o.param;
  if (o.span_opt->count() > 0) sweep.span = o.span;
  if (o.points_opt->count() > 0) sweep.points = o.points;
  if (o.threads_opt->count() > 0) sweep.threads = o.threads;
  if (o.fit_opt->count() > 0) fit.fit.model = o.fit_model;
  if (o.loss_opt->count() > 0) fit.fit.loss = o.loss;
  if (o.loss_scale_opt->count() > 0) fit.relative_loss_scale = o.loss_scale;
  validate(sweep);  // the flags' values, before anything runs
  validate(fit);
  check_threads(x, sweep.threads, o.threads_opt->count() > 0 ? "--threads" : "sweep_boundary.threads");
  check_recorded_runs(x,
                      resolve_threads(static_cast<std::size_t>(sweep.threads), static_cast<std::size_t>(sweep.points)));
  if (o.out.empty()) o.out = "out/sweep-" + sweep.param;
  require_curve_fit("sweep-boundary");  // the fits' module loads (a broken installation stops here)

  BoundarySweep sw;
  double wall = 0.0;
  std::optional<OutputFolder> folder;
  if (const std::optional<int> code = compute_sweep(o, x, sweep, dist, folder, sw, wall)) return *code;
  Unit& files = folder->unit();
  const std::vector<SweepCurveFit> fits = fit_boundary_sweep(sw, fit);

  nlohmann::json fj;
  fj["param"] = sw.param;
  fj["law"] = law_to_string(sw.law);
  fj["model"] = fit.fit.model;
  fj["loss"] = fit.fit.loss;
  fj["relative_loss_scale"] = fit.relative_loss_scale;
  fj["chosen"] = sw.chosen;
  fj["x_definition"] = sw.param == "delta" ? "x = multiplier * delta (same on every joint)"
                                           : "x_j = multiplier * Phi_j (common multiplier on the configured vector)";
  fj["curves"] = nlohmann::json::array();
  for (const auto& c : fits) fj["curves"].push_back(curve_json(c));

  nlohmann::json rec = record_head("sweep-boundary", x);
  rec["params_file"] = o.x.params;
  rec["settings"] = {{"param", sweep.param},
                     {"span", sweep.span},
                     {"points", sweep.points},
                     {"threads", sw.threads_used},
                     {"fit_model", fit.fit.model},
                     {"loss", fit.fit.loss},
                     {"relative_loss_scale", fit.relative_loss_scale}};
  rec["chosen"] = sw.chosen;
  rec["points"] = nlohmann::json::array();
  for (const auto& p : sw.points)
    rec["points"].push_back({{"index", p.index},
                             {"multiplier", p.multiplier},
                             {"value", p.value},
                             {"status", run_status_to_string(p.status)},
                             {"reason", p.reason},
                             {"J", jnum(p.J)},
                             {"wall_seconds", p.wall_seconds}});
  rec["wall_seconds"] = wall;

  const std::string title = sw.param == "delta" ? "surface boundary layer δ" : "reaching-law boundary layer Φ";
  const std::string md = "## Sweep of the " + title + " (" + std::string(law_to_string(sw.law)) + ", " +
                         std::string(plant_kind_to_string(x.plant.kind)) + " plant, " + g4(x.scenario.horizon) +
                         " s)\n\n" + points_table(sw) + "\n## Fits of " + fit.fit.model +
                         " models (x = " + (sw.param == "delta" ? "δ" : "multiplier·Φ_j") + ")\n\n" +
                         fits_table(fits, fit.fit.model);
  files.stage("sweep.csv", sweep_csv(sw));
  files.stage("fit.json", fj.dump(2) + "\n");
  files.stage("fit.md", md);
  files.stage("record.json", rec.dump(2) + "\n");
  files.commit();
  std::printf("%s\nwrote %s/sweep.csv, fit.json, fit.md, record.json (%.1f s wall)\n", md.c_str(), o.out.c_str(), wall);
  if (o.plots) {
    const std::vector<std::string> figs = plot_sweep(o.out, sw, fits, fit.fit.model);
    files.adopt_figures(figs);
    for (const auto& f : figs) std::printf("figure %s\n", f.c_str());
  }
  for (const auto& p : sw.points)
    if (p.status != RunStatus::ok) return 1;
  return 0;
}

}  // namespace

void register_sweep_boundary(Registry& r) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = r.app->add_subcommand(
      "sweep-boundary",
      "Sweep the boundary layer delta or Phi (log-spaced), record steady MAE and chattering, fit each curve");
  add_experiment_options(sub, o->x, true);
  sub->add_option("--param", o->param, "Which layer: delta (surface, rbf-iitsmc) | Phi (reaching law)")
      ->required()
      ->check(CLI::IsMember({"delta", "Phi"}));
  o->span_opt = add_number_flag(sub, "--span", o->span, Range{1.0, 1e308, true, false},
                                "Values from chosen/span to chosen*span (default: sweep_boundary.span)");
  o->points_opt = add_integer_flag(sub, "--points", o->points, 3, 10000,
                                   "Log-spaced values, odd: the chosen value is one (default: sweep_boundary.points)");
  o->threads_opt = add_integer_flag(sub, "--threads", o->threads, 0, static_cast<long>(kMaxThreads),
                                    "Points simulated in parallel, 0: every core (default: sweep_boundary.threads)");
  o->fit_opt =
      sub->add_option("--fit", o->fit_model,
                      "Curve model: power (y = a + b x^c) | loglinear | powerlaw (default: sweep_boundary.fit.model)");
  o->loss_opt =
      sub->add_option("--loss", o->loss, "Robust loss: none | huber | cauchy (default: sweep_boundary.fit.loss)");
  o->loss_scale_opt = add_number_flag(sub, "--loss-scale", o->loss_scale, Range::non_negative(),
                                      "Robust loss scale as a fraction of the curve's median |y| "
                                      "(default: sweep_boundary.fit.relative_loss_scale)");
  sub->add_option("--out", o->out, "Output directory (default out/sweep-<param>)");
  sub->add_flag("--plots", o->plots, "Write sweep_<param>.png (joint 1) and sweep_<param>_joints.png (gnuplot)");
  add_force_option(sub, o->force);
  add_distribution_options(sub, o->dist);
  add_plot_format_option(sub);
  r.add(sub, [o] { return run_sweep_boundary(*o); });
}

}  // namespace armtune::cli
