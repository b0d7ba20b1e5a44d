// armtune sweep-boundary: boundary-layer sensitivity (SPEC §8, issue 6; the paper's Figs. 9–10).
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
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "armtune/analysis/boundary_sweep.hpp"
#include "armtune/config/format.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "commands.hpp"
#include "load.hpp"
#include "plots.hpp"
#include "progress.hpp"

namespace armtune::cli {

namespace {

struct SweepOptions {
  ExperimentArgs x;
  BoundarySweepSettings sweep;
  SweepFitSettings fit;
  std::string out;
  bool plots = false;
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

// ---- figures ------------------------------------------------------------------------------------

const SweepCurveFit* find_fit(const std::vector<SweepCurveFit>& fits, int joint, const std::string& metric) {
  for (const auto& c : fits)
    if (c.joint == joint && c.metric == metric) return &c;
  return nullptr;
}

// Inline data of one joint: measured points and, per metric, the fitted curve with its 95 % band
// on a dense log grid (columns x fit lower upper).
std::string joint_data(const BoundarySweep& sw, const std::vector<SweepCurveFit>& fits, int j) {
  std::ostringstream os;
  os.precision(10);
  os << "$pts" << j << " << EOD\n";
  for (const auto& p : sw.points)
    if (p.status == RunStatus::ok && static_cast<int>(p.metrics.size()) > j)
      os << p.value[j] << " " << p.metrics[j].mae_ss << " " << p.metrics[j].chatter_pp << "\n";
  os << "EOD\n";
  const double lo = sw.points.front().value[j], hi = sw.points.back().value[j];
  std::vector<double> xs;
  for (int i = 0; i <= 200; ++i) xs.push_back(lo * std::pow(hi / lo, i / 200.0));
  for (const char* metric : {"mae_ss", "chatter_pp"}) {
    os << "$" << metric << j << " << EOD\n";
    const SweepCurveFit* c = find_fit(fits, j, metric);
    if (c && c->ok) {
      const ConfidenceBand b = c->fit.confidence_band(xs, 0.95);
      for (std::size_t i = 0; i < xs.size(); ++i) {
        os << xs[i] << " " << b.fit[i];
        if (std::isfinite(b.lower[i]) && std::isfinite(b.upper[i]))
          os << " " << b.lower[i] << " " << b.upper[i] << "\n";
        else
          os << " " << b.fit[i] << " " << b.fit[i] << "\n";
      }
    } else {
      os << "NaN NaN NaN NaN\n";  // keeps the plot command valid; nothing is drawn
    }
    os << "EOD\n";
  }
  return os.str();
}

// Tick format with enough significant digits to tell the measured values apart (chattering can
// vary by 0.1 % across a sweep).
std::string tick_format(const BoundarySweep& sw, int j, bool chatter) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, big = 0.0;
  for (const auto& p : sw.points)
    if (p.status == RunStatus::ok && static_cast<int>(p.metrics.size()) > j) {
      const double v = chatter ? p.metrics[j].chatter_pp : p.metrics[j].mae_ss;
      lo = std::min(lo, v), hi = std::max(hi, v), big = std::max(big, std::fabs(v));
    }
  int sig = 2;
  if (hi > lo) sig = static_cast<int>(std::ceil(std::log10(big / (hi - lo)))) + 2;
  sig = std::max(2, std::min(6, sig));
  return "%." + std::to_string(sig - 1) + "e";
}

// One panel: MAE on the left axis, chattering on the right (y2), log x, the chosen value marked.
// `big`: the single-joint figure (key below the plot); otherwise a grid panel without a key.
std::string joint_panel(const BoundarySweep& sw, const std::vector<SweepCurveFit>& fits, int j, bool big,
                        const std::string& title) {
  std::ostringstream os;
  const std::size_t ju = static_cast<std::size_t>(j);
  const std::string sym = sw.param == "delta" ? "{/Symbol d}"
                                              : "{/Symbol F}_" + std::to_string(j + 1) + " = m {/Symbol F}_{0," +
                                                    std::to_string(j + 1) + "}";
  const SweepCurveFit* fm = find_fit(fits, j, "mae_ss");
  const SweepCurveFit* fc = find_fit(fits, j, "chatter_pp");
  auto label = [&](const SweepCurveFit* c, const char* what) {
    std::string s = std::string(what) + " fit";
    if (c && c->ok && c->fit.names.back() == "c") s += ", c = " + g4(c->fit.parameters.back());
    if (!c || !c->ok) s += " failed";
    return s;
  };
  const double xlo = sw.points.front().value[ju] / 1.3, xhi = sw.points.back().value[ju] * 1.3;
  const double chosen = sw.chosen[ju];
  os << "set logscale x\nset xrange [" << xlo << ":" << xhi << "]\nset format x '10^{%L}'\n"
     << "set grid xtics mxtics ytics lc rgb '#e4e4e4'\n"
     << "set ytics nomirror tc rgb '#1f4e9c'\nset y2tics nomirror tc rgb '#b2182b'\nset autoscale y\nset autoscale y2\n"
     << "set xlabel '" << sym << "'\nset ylabel 'steady-state MAE [rad]' tc rgb '#1f4e9c'\n"
     << "set y2label 'chattering amplitude [N m]' tc rgb '#b2182b'\n"
     << "set format y '" << tick_format(sw, j, false) << "'\nset format y2 '" << tick_format(sw, j, true) << "'\n";
  if (big)
    os << "set key below horizontal maxrows 2 samplen 3 width 2\n";
  else
    os << "unset key\n";
  os << "set title '" << title << "'\n"
     << "set arrow 1 from " << chosen << ", graph 0 to " << chosen
     << ", graph 1 nohead dt 2 lw 1.5 lc rgb '#444444' front\n"
     << "set label 1 'chosen' at " << chosen << ", graph 0.96 offset 0.6,0 font '," << (big ? 10 : 7)
     << "' tc rgb '#444444' front\n"
     << "plot $mae_ss" << j << " using 1:3:4 with filledcurves lc rgb '#1f4e9c' fs transparent solid 0.18 noborder "
     << "title 'MAE 95 % band', \\\n"
     << "     $mae_ss" << j << " using 1:2 with lines lw 2 lc rgb '#1f4e9c' title '" << label(fm, "MAE") << "', \\\n"
     << "     $pts" << j << " using 1:2 with points pt 7 ps " << (big ? 1.6 : 1.0)
     << " lc rgb '#1f4e9c' title 'MAE measured', \\\n"
     << "     $chatter_pp" << j
     << " using 1:3:4 axes x1y2 with filledcurves lc rgb '#b2182b' fs transparent solid 0.15 "
     << "noborder title 'chattering 95 % band', \\\n"
     << "     $chatter_pp" << j << " using 1:2 axes x1y2 with lines lw 2 dt 4 lc rgb '#b2182b' title '"
     << label(fc, "chattering") << "', \\\n"
     << "     $pts" << j << " using 1:3 axes x1y2 with points pt 5 ps " << (big ? 1.5 : 0.9)
     << " lc rgb '#b2182b' title 'chattering measured'\n";
  return os.str();
}

// Panel title of the grid: the joint and its fitted exponents.
std::string grid_title(const std::vector<SweepCurveFit>& fits, int j) {
  std::string t = "joint " + std::to_string(j + 1);
  for (const char* metric : {"mae_ss", "chatter_pp"}) {
    const SweepCurveFit* c = find_fit(fits, j, metric);
    t += std::string(metric[0] == 'm' ? ":  c_{MAE} = " : ",  c_{chat} = ");
    t += c && c->ok && c->fit.names.back() == "c" ? g4(c->fit.parameters.back()) : std::string("–");
  }
  return t;
}

std::vector<std::string> plot_sweep(const std::string& out, const BoundarySweep& sw,
                                    const std::vector<SweepCurveFit>& fits, const std::string& model) {
  const int n = static_cast<int>(sw.chosen.size());
  const std::string what =
      sw.param == "delta" ? "surface boundary layer {/Symbol d}" : "reaching-law boundary layer {/Symbol F}";
  std::vector<std::string> files;
  {
    std::ostringstream os;
    os << "set terminal pngcairo enhanced font 'Sans,11' size 1100,750\n"
       << joint_data(sw, fits, 0)
       << joint_panel(sw, fits, 0, true,
                      "Joint 1: steady-state MAE and chattering vs the " + what + " (" + model + " fits, 95 % bands)");
    const std::string base = out + "/sweep_" + sw.param;
    run_gnuplot(base + ".gp", os.str(), base + ".png");
    files.push_back(base + ".png");
  }
  {
    std::ostringstream os;
    os << "set terminal pngcairo enhanced font 'Sans,9' size 1500,900\n";
    for (int j = 0; j < n; ++j) os << joint_data(sw, fits, j);
    const int cols = n > 3 ? 3 : n, rows = (n + cols - 1) / cols;
    os << "set multiplot layout " << rows << "," << cols << " title 'Steady-state MAE (blue circles, left axis) and "
       << "chattering (red squares, right axis) vs the " << what << ": lines " << model
       << " fits, shaded 95 % bands, dashed the chosen value'\n";
    for (int j = 0; j < n; ++j) os << joint_panel(sw, fits, j, false, grid_title(fits, j));
    os << "unset multiplot\n";
    const std::string base = out + "/sweep_" + sw.param + "_joints";
    run_gnuplot(base + ".gp", os.str(), base + ".png");
    files.push_back(base + ".png");
  }
  return files;
}

// ---- the command --------------------------------------------------------------------------------

int run_sweep_boundary(SweepOptions o) {
  validate(o.sweep);  // bad settings before anything is loaded or run
  validate(o.fit);
  const Loaded l = load_config(o.x);
  const Experiment& x = l.x;
  if (o.out.empty()) o.out = "out/sweep-" + o.sweep.param;

  Progress progress("sweep-boundary " + o.sweep.param + ": " + std::to_string(o.sweep.points) + " runs of " +
                    g4(x.scenario.horizon) + " s, " + law_to_string(x.controller) + " on the " +
                    std::string(plant_kind_to_string(x.plant.kind)) + " plant");
  const BoundarySweep sw = run_boundary_sweep(x, o.sweep, [&](std::size_t done, std::size_t total) {
    progress.update(static_cast<double>(done) / static_cast<double>(total));
  });
  const double wall = progress.elapsed();
  progress.done(std::to_string(sw.threads_used) + " threads");
  const std::vector<SweepCurveFit> fits = fit_boundary_sweep(sw, o.fit);

  nlohmann::json fj;
  fj["param"] = sw.param;
  fj["law"] = law_to_string(sw.law);
  fj["model"] = o.fit.fit.model;
  fj["loss"] = o.fit.fit.loss;
  fj["relative_loss_scale"] = o.fit.relative_loss_scale;
  fj["chosen"] = sw.chosen;
  fj["x_definition"] = sw.param == "delta" ? "x = multiplier * delta (same on every joint)"
                                           : "x_j = multiplier * Phi_j (common multiplier on the configured vector)";
  fj["curves"] = nlohmann::json::array();
  for (const auto& c : fits) fj["curves"].push_back(curve_json(c));

  nlohmann::json rec = record_head("sweep-boundary", x);
  rec["params_file"] = o.x.params;
  rec["settings"] = {{"param", o.sweep.param},
                     {"span", o.sweep.span},
                     {"points", o.sweep.points},
                     {"threads", sw.threads_used},
                     {"fit_model", o.fit.fit.model},
                     {"loss", o.fit.fit.loss},
                     {"relative_loss_scale", o.fit.relative_loss_scale}};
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
                         " s)\n\n" + points_table(sw) + "\n## Fits of " + o.fit.fit.model +
                         " models (x = " + (sw.param == "delta" ? "δ" : "multiplier·Φ_j") + ")\n\n" +
                         fits_table(fits, o.fit.fit.model);
  write_file_atomic(o.out + "/sweep.csv", sweep_csv(sw));
  write_file_atomic(o.out + "/fit.json", fj.dump(2) + "\n");
  write_file_atomic(o.out + "/fit.md", md);
  write_file_atomic(o.out + "/record.json", rec.dump(2) + "\n");
  std::printf("%s\nwrote %s/sweep.csv, fit.json, fit.md, record.json (%.1f s wall)\n", md.c_str(), o.out.c_str(), wall);
  if (o.plots)
    for (const auto& f : plot_sweep(o.out, sw, fits, o.fit.fit.model)) std::printf("figure %s\n", f.c_str());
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
  sub->add_option("--param", o->sweep.param, "Which layer: delta (surface, rbf-iitsmc) | Phi (reaching law)")
      ->required()
      ->check(CLI::IsMember({"delta", "Phi"}));
  sub->add_option("--span", o->sweep.span, "Values from chosen/span to chosen*span")->capture_default_str();
  sub->add_option("--points", o->sweep.points, "Log-spaced values (odd: the chosen value is one)")
      ->capture_default_str();
  sub->add_option("--threads", o->sweep.threads, "Points simulated in parallel (0: all cores)")->capture_default_str();
  sub->add_option("--fit", o->fit.fit.model, "Curve model: power (y = a + b x^c) | loglinear | powerlaw")
      ->capture_default_str();
  sub->add_option("--loss", o->fit.fit.loss, "Robust loss: none | huber | cauchy")->capture_default_str();
  sub->add_option("--loss-scale", o->fit.relative_loss_scale,
                  "Robust loss scale as a fraction of the curve's median |y|")
      ->capture_default_str();
  sub->add_option("--out", o->out, "Output directory (default out/sweep-<param>)");
  sub->add_flag("--plots", o->plots, "Write sweep_<param>.png (joint 1) and sweep_<param>_joints.png (gnuplot)");
  r.add(sub, [o] { return run_sweep_boundary(*o); });
}

}  // namespace armtune::cli
