// Boundary-layer sensitivity (method.md §8.2): simulate the selected law with every other parameter
// fixed for log-spaced values of one boundary-layer width, record steady-state MAE and
// chattering amplitude per joint, and fit each curve with Ceres (curve_fit.hpp).
//
// The two widths (method.md §2.1, §3.5):
//   "delta": δ of φ_δ in the IITSMC surface (rbf-iitsmc only), a scalar; the swept value is
//            x_k = m_k·δ₀ on every joint.
//   "Phi":   Φ of sat(s/Φ) in the exponential reaching law (itsmc, rbf-iitsmc), per joint; the
//            sweep scales the configured vector by a common multiplier, x_kj = m_k·Φ₀_j, so
//            "the chosen value" is m = 1 and joint j's curve is plotted/fitted against x_kj.
// Multipliers m_k = span^(−1 + 2k/(points−1)), k = 0 … points−1: log-spaced from 1/span to
// span, symmetric about 1 (1 itself is a point when `points` is odd).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "armtune/analysis/curve_fit.hpp"
#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/experiment.hpp"

namespace armtune {

// What `armtune sweep-boundary` reads from [sweep_boundary] (span, points, threads; every key
// required, so the initialisers are what a direct caller gets — they equal configs/paper.toml)
// and takes from --param.
struct BoundarySweepSettings {
  std::string param = "delta";  // "delta" | "Phi"
  double span = 10.0;           // > 1: factor either side of the chosen value (paper: 10)
  int points = 9;               // in [3, 10000]: number of log-spaced values
  int threads = 0;              // in [0, kMaxThreads]: worker threads, 0 = every core (resolve_threads)
};

// span, points and threads, described once (include armtune/config/fields.hpp to use it).
const FieldTable<BoundarySweepSettings>& boundary_sweep_fields();

// Throws std::invalid_argument naming the field, its value and its allowed range.
void validate(const BoundarySweepSettings& settings);

// The multipliers m_k above (points values, increasing). Throws like validate.
std::vector<double> sweep_multipliers(double span, int points);

// One simulated point of the sweep.
struct BoundarySweepPoint {
  std::size_t index = 0;              // k
  double multiplier = 1.0;            // m_k
  std::vector<double> value;          // x_kj per joint (n), unit of e (delta) or of s (Phi)
  RunStatus status = RunStatus::ok;   // how the run ended
  std::string reason;                 // why a run stopped early
  double J = 0.0;                     // method.md §6 cost of the run
  std::vector<JointMetrics> metrics;  // per joint (n); empty if the run did not record them
  double wall_seconds = 0.0;          // s, this point's run
};

struct BoundarySweep {
  std::string param;                       // "delta" | "Phi"
  Law law = Law::rbf_iitsmc;               // the swept law
  std::vector<double> chosen;              // x at m = 1, per joint (n)
  std::vector<BoundarySweepPoint> points;  // by index k (independent of the thread count)
  int threads_used = 1;
};

// Runs the sweep on `experiment` (its selected law and scenario, plant built per thread with
// Experiment::make_loop()). Every point is a full recorded run (metrics need the trace); the
// points run in parallel, each thread owning one ClosedLoop, results stored by index, so the
// output is identical at any thread count. `progress(done, total)` (may be empty) is called
// after each finished point, serialised by a mutex (from worker threads). Throws
// std::invalid_argument for bad settings, a param the law does not have, or a swept value the
// law rejects (checked before any run starts).
BoundarySweep run_boundary_sweep(const Experiment& experiment, const BoundarySweepSettings& settings,
                                 const std::function<void(std::size_t, std::size_t)>& progress = {});

// The sweep before any run (for running its points one by one, e.g. as separate jobs): `sweep`
// with param, law, chosen and every point's index, multiplier and value filled (no results,
// threads_used = 1), and the controller spec of each point. Throws like run_boundary_sweep,
// before any run.
struct BoundarySweepPlan {
  BoundarySweep sweep;
  std::vector<ControllerSpec> specs;  // by index k
};
BoundarySweepPlan plan_boundary_sweep(const Experiment& experiment, const BoundarySweepSettings& settings);

// Runs one point on `loop` (built by experiment.make_loop()) with `spec`, filling p's status,
// reason, J, metrics and wall_seconds — what run_boundary_sweep does for every point.
void simulate_sweep_point(const Experiment& experiment, ClosedLoop& loop, const ControllerSpec& spec,
                          BoundarySweepPoint& p);

// Fit settings for the sweep's curves. `fit` is passed to fit_curve per curve, except that
// with a robust loss and relative_loss_scale > 0 its loss_scale is replaced per curve by
// relative_loss_scale·median|y| (MAE ~1e-4 rad and chattering ~1 N·m need different scales).
// [sweep_boundary.fit] holds both (every key required, like [sweep_boundary]).
struct SweepFitSettings {
  FitSettings fit;
  double relative_loss_scale = 0.1;  // >= 0; 0 keeps fit.loss_scale as given
};

// relative_loss_scale and fit_fields() (curve_fit.hpp), described once.
const FieldTable<SweepFitSettings>& sweep_fit_fields();

// Throws std::invalid_argument for an unknown model or loss name, bad exponent bounds or a
// negative relative_loss_scale (so a caller can check before running the sweep).
void validate(const SweepFitSettings& settings);

// One fitted curve: metric ("mae_ss" | "chatter_pp") of joint (0-based) against x_kj.
struct SweepCurveFit {
  int joint = 0;
  std::string metric;
  std::vector<double> x, y;  // the points used (runs with status "ok" only)
  bool ok = false;           // fit_curve returned (false: `error` says why)
  std::string error;         // fit_curve's message, or "too few points"
  FitResult fit;             // valid when ok
};

// Fits mae_ss and chatter_pp of every joint (order: joint-major, mae_ss first). A curve whose
// fit throws (too few successful points, flat data the model cannot take, …) is returned with
// ok = false and the message; it never throws for the data. Throws like validate(settings).
std::vector<SweepCurveFit> fit_boundary_sweep(const BoundarySweep& sweep, const SweepFitSettings& settings);

}  // namespace armtune
