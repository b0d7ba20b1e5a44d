#include "armtune/analysis/boundary_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "armtune/config/fields.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/parallel.hpp"

namespace armtune {

namespace {

// The spec of point k: the chosen spec with the swept width scaled by m.
ControllerSpec point_spec(const ControllerSpec& base, const std::string& param, const std::vector<double>& chosen,
                          double m) {
  ControllerSpec spec = base;
  if (param == "delta") {
    set_parameter(spec, "delta", -1, m * chosen.front());
  } else {
    for (std::size_t j = 0; j < chosen.size(); ++j) set_parameter(spec, "Phi", static_cast<int>(j), m * chosen[j]);
  }
  return spec;
}

double median_abs(std::vector<double> y) {
  for (double& v : y) v = std::fabs(v);
  std::sort(y.begin(), y.end());
  const std::size_t n = y.size();
  if (n == 0) return 0.0;
  return n % 2 == 1 ? y[n / 2] : 0.5 * (y[n / 2 - 1] + y[n / 2]);
}

}  // namespace

const FieldTable<BoundarySweepSettings>& boundary_sweep_fields() {
  using B = BoundarySweepSettings;
  static const FieldTable<B> table(
      "sweep_boundary",
      {number_field("span", &B::span, Range{1.0, 1e308, true, false}, "values from chosen/span to chosen*span"),
       integer_field("points", &B::points, 3, 10000, "log-spaced values (odd: the chosen value is one)"),
       integer_field("threads", &B::threads, 0, static_cast<long>(kMaxThreads),
                     "points simulated in parallel; 0 = every core")});
  return table;
}

const FieldTable<SweepFitSettings>& sweep_fit_fields() {
  static const FieldTable<SweepFitSettings> table = [] {
    FieldTable<SweepFitSettings> t(
        "sweep_boundary.fit",
        {number_field("relative_loss_scale", &SweepFitSettings::relative_loss_scale, Range::non_negative(),
                      "robust-loss scale per curve as a fraction of its median |y|; 0 = loss_scale as given")});
    t.embed(&SweepFitSettings::fit, fit_fields());
    return t;
  }();
  return table;
}

void validate(const BoundarySweepSettings& s) {
  if (s.param != "delta" && s.param != "Phi")
    throw std::invalid_argument("sweep param must be delta or Phi, got '" + s.param + "'");
  boundary_sweep_fields().validate(s);
}

std::vector<double> sweep_multipliers(double span, int points) {
  BoundarySweepSettings s;
  s.span = span;
  s.points = points;
  validate(s);
  std::vector<double> m(static_cast<std::size_t>(points));
  const int mid2 = points - 1;  // exponent −1 + 2k/(points−1), computed as (2k − (points−1))/(points−1)
  for (int k = 0; k < points; ++k) {
    const int num2 = 2 * k - mid2;
    m[static_cast<std::size_t>(k)] = num2 == 0 ? 1.0 : std::pow(span, static_cast<double>(num2) / mid2);
  }
  return m;
}

BoundarySweepPlan plan_boundary_sweep(const Experiment& x, const BoundarySweepSettings& s) {
  validate(s);
  const ControllerSpec& base = x.selected();
  const int n = x.nominal.dof();
  // Throws for a law without this width (parameter_of names the law's parameters).
  const ParameterInfo& swept = parameter_of(base.law(), s.param);
  if (s.param == "delta" && swept.per_joint)
    throw std::invalid_argument(std::string("sweep: delta of ") + law_to_string(base.law()) +
                                " is unexpectedly per joint");

  BoundarySweepPlan plan;
  BoundarySweep& out = plan.sweep;
  out.param = s.param;
  out.law = base.law();
  for (int j = 0; j < n; ++j) out.chosen.push_back(get_parameter(base, s.param, s.param == "delta" ? -1 : j));

  const std::vector<double> m = sweep_multipliers(s.span, s.points);
  out.points.resize(m.size());
  for (std::size_t k = 0; k < m.size(); ++k) {
    plan.specs.push_back(point_spec(base, s.param, out.chosen, m[k]));
    validate(plan.specs.back(), n);  // a swept value the law rejects stops here, before any run
    BoundarySweepPoint& p = out.points[k];
    p.index = k;
    p.multiplier = m[k];
    for (int j = 0; j < n; ++j) p.value.push_back(m[k] * out.chosen[static_cast<std::size_t>(j)]);
  }
  return plan;
}

void simulate_sweep_point(const Experiment& x, ClosedLoop& loop, const ControllerSpec& spec, BoundarySweepPoint& p) {
  RunOptions ro;
  ro.record = true;
  ro.decimation = std::max(1, x.decimation);
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r = loop.run(spec, ro);
  p.status = r.status;
  p.reason = r.reason;
  p.J = r.J;
  p.metrics = r.metrics;
  p.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

BoundarySweep run_boundary_sweep(const Experiment& x, const BoundarySweepSettings& s,
                                 const std::function<void(std::size_t, std::size_t)>& progress) {
  BoundarySweepPlan plan = plan_boundary_sweep(x, s);
  BoundarySweep& out = plan.sweep;
  const std::size_t points = out.points.size();
  ParallelRunner runner(resolve_threads(static_cast<std::size_t>(s.threads), points));
  out.threads_used = static_cast<int>(runner.workers());

  // One closed loop per worker, built on the worker's first point (a plant is not shared).
  std::vector<std::optional<ClosedLoop>> loops(runner.workers());
  std::size_t done = 0;
  std::mutex mutex;
  runner.run(points, [&](std::size_t k, std::size_t worker) {
    if (!loops[worker]) loops[worker].emplace(x.make_loop());
    simulate_sweep_point(x, *loops[worker], plan.specs[k], out.points[k]);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (progress) progress(done, points);
  });
  return std::move(out);
}

void validate(const SweepFitSettings& settings) { sweep_fit_fields().validate(settings); }

std::vector<SweepCurveFit> fit_boundary_sweep(const BoundarySweep& sweep, const SweepFitSettings& settings) {
  validate(settings);
  const std::size_t n = sweep.chosen.size();
  std::vector<SweepCurveFit> fits;
  for (std::size_t j = 0; j < n; ++j) {
    for (const char* metric : {"mae_ss", "chatter_pp"}) {
      SweepCurveFit c;
      c.joint = static_cast<int>(j);
      c.metric = metric;
      for (const BoundarySweepPoint& p : sweep.points) {
        if (p.status != RunStatus::ok || p.metrics.size() <= j) continue;
        c.x.push_back(p.value[j]);
        c.y.push_back(c.metric == "mae_ss" ? p.metrics[j].mae_ss : p.metrics[j].chatter_pp);
      }
      FitSettings fs = settings.fit;
      if (fs.loss != "none" && settings.relative_loss_scale > 0.0) {
        const double scale = settings.relative_loss_scale * median_abs(c.y);
        if (scale > 0.0) fs.loss_scale = scale;
      }
      try {
        c.fit = fit_curve(c.x, c.y, fs);
        c.ok = true;
      } catch (const std::exception& e) {
        c.ok = false;
        c.error = e.what();
      }
      fits.push_back(std::move(c));
    }
  }
  return fits;
}

}  // namespace armtune
