// The sampled-data closed loop of method.md §4.1: at each control tick t_k = k T_c read q, dq (with the
// optional sensor noise), compute tau (the controller integrates its own states over T_c),
// apply the optional delay and saturation, hold tau while the plant advances T_c.
// Each tick k is a sample held over [t_k, t_k + T_c) — the convention of metrics.hpp — and
// e = q − q_d is the TRUE error (not the measured one).
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/cost_terms.hpp"
#include "armtune/toolkit/metrics.hpp"
#include "armtune/toolkit/scenario.hpp"

namespace armtune {

// method.md §6.1, §6.4: weights, and the infeasibility rule. A run whose cost passes `ceiling`, that
// diverges, produces non-finite values or leaves its state bounds stops and scores
//   penalty · (2 − t_stop / T)   (> penalty >= ceiling > any feasible cost),
// so an earlier failure ranks worse and every failure ranks below every feasible run.
struct CostSettings {
  CostWeights weights;
  double ceiling = 0.0;
  double penalty = 0.0;
};

struct Trace;

struct RunOptions {
  bool record = false;  // keep the signals (metrics, timeseries); off for tuning
  int decimation = 1;   // keep every k-th tick in the decimated trace
  // With record: also keep e and τ of every tick (Trace::e_full, tau_full; ticks × n × 16 bytes).
  // Off, the metrics stream (MetricsAccumulator) and a run holds only its decimated trace.
  bool full_rate = false;
  // Early termination: stop as soon as the cost's lower bound exceeds this (method.md §6.3); the
  // result is then `truncated` with J = that lower bound (> bound).
  double bound = std::numeric_limits<double>::infinity();
  int bound_check_ticks = 64;  // how often the lower bound is compared (ticks)
  // Called about every 1 % of the horizon with the fraction done (progress output).
  std::function<void(double)> progress;
  // With record: called at the same points with the trace and how many of its decimated rows are
  // final, and once more with last = true before the run returns; the trace's arrays stay where
  // they are until that call returns (TimeseriesStream formats rows while the run goes on).
  std::function<void(const Trace& trace, Eigen::Index rows, bool last)> rows;
  // With rows: the trace keeps only a window of the latest rows (Trace::window, stream_window()),
  // for a caller that needs them only in `rows` (simulate's timeseries.csv), so a long run does
  // not hold — nor touch fresh memory for — all its rows. The sink must then be done with every
  // row before its previous call's `rows` when a call returns (TimeseriesStream waits for that),
  // and the result's trace ends with no rows.
  bool stream_only = false;
};

// Signals of a recorded run: the decimated columns feed timeseries.csv; full-rate e and τ only
// with RunOptions::full_rate (the metrics are computed while the run goes).
struct Trace {
  double dt = 0.0;
  SampleMatrix e_full, tau_full;         // ticks × n with full_rate, else empty
  std::vector<double> t;                 // decimated times, s
  SampleMatrix q, dq, q_ref, e, tau, s;  // decimated, rows × n (s empty without surface)
  Eigen::Index rows = 0;
  // 0: row r of the run is row r of the arrays. > 0 (RunOptions::stream_only): the arrays hold
  // `window` rows and row r of the run is in row r % window (slot()), while `rows` counts them all.
  Eigen::Index window = 0;

  Eigen::Index slot(Eigen::Index row) const { return window > 0 ? row % window : row; }
  // The buffers of a run of `ticks` ticks of n joints recording every `decimation`-th tick (s
  // only with a `surface`, e_full and tau_full only with `full_rate`), zeroed; rows stays 0.
  // window > 0: only that many decimated rows (a ring, see above).
  static Trace sized(double dt, long ticks, int n, int decimation, bool surface, bool full_rate,
                     Eigen::Index window = 0);
  // The buffers a recorded run with `options` needs (its decimation, full_rate and, with
  // stream_only, the window of stream_window()); throws std::invalid_argument for stream_only
  // without rows. Both paths (ClosedLoop, the lane kernel's run_recorded) size theirs here.
  static Trace for_run(const RunOptions& options, double dt, long ticks, int n, bool surface);
  // Cuts the buffers to the `ticks` ticks and `rows` decimated rows a run recorded (rows = rows);
  // a windowed trace instead lets go of its rows (rows = 0, window = 0).
  void trim(long ticks, Eigen::Index rows);
};

// The window of a stream_only run of `ticks` ticks: four of the stretches it hands to
// RunOptions::rows (one every 1 % of the ticks), so the kernel writes one stretch while the
// sink formats the one before.
Eigen::Index stream_window(long ticks, int decimation);

// How a run ended (method.md §4.3, §6.3–6.4): it ran to the horizon, it failed (diverged,
// non-finite values, a state bound or the cost ceiling: scored with the penalty), or it stopped
// because its cost's lower bound passed the bound it was given.
enum class RunStatus { ok, diverged, truncated };

// "ok" | "diverged" | "truncated" (as written in records and tables).
const char* run_status_to_string(RunStatus status);

// Why a run stopped early (RunResult::reason), shared by the scalar loop and the lane kernel so
// that both paths report the same words for the same stop (method.md §6.3–§6.4).
namespace stop_reason {
inline constexpr const char* kNonFiniteTorque = "the controller produced a non-finite torque";
inline constexpr const char* kBound = "cost lower bound passed the given bound";
inline constexpr const char* kNonFiniteState = "the plant state became non-finite";
// "cost passed the feasibility ceiling <ceiling>"
std::string ceiling(double ceiling);
}  // namespace stop_reason

struct RunResult {
  RunStatus status = RunStatus::ok;
  std::string reason;   // why a run stopped early
  double t_stop = 0.0;  // s, time reached
  long ticks = 0;
  double J = 0.0;                     // the cost used for ranking (penalty when diverged)
  CostBreakdown cost;                 // the terms (of the part that ran)
  std::vector<JointMetrics> metrics;  // when recorded
  Trace trace;                        // when recorded
  bool ok() const { return status == RunStatus::ok; }
  bool truncated() const { return status == RunStatus::truncated; }
  bool diverged() const { return status == RunStatus::diverged; }
};

// One closed loop: owns the plant (built once) and reuses it for every run. Not thread-safe:
// give each thread its own ClosedLoop.
class ClosedLoop {
 public:
  ClosedLoop(const ArmModel& nominal, const ArmModel& true_model, const Scenario& scenario, const PlantSettings& plant,
             const MetricsSettings& metrics, const CostSettings& cost);
  RunResult run(const ControllerSpec& spec, const RunOptions& options);
  const Scenario& scenario() const { return scenario_; }
  const MetricsSettings& metrics_settings() const { return metrics_; }
  long ticks() const { return ticks_; }

 private:
  bool out_of_bounds(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& rate_bound,
                     RunResult& r) const;

  ArmModel nominal_, true_;
  Scenario scenario_;
  PlantSettings plant_settings_;
  MetricsSettings metrics_;
  CostSettings cost_;
  std::unique_ptr<Plant> plant_;
  long ticks_;
  CostAccumulator accumulator_;
  std::optional<MetricsAccumulator> metrics_stream_;  // built by the first recorded run
  // per-tick work vectors (n)
  Eigen::VectorXd q_d_, dq_d_, ddq_d_, q_meas_, dq_meas_, tau_cmd_, tau_, e_;
  Eigen::MatrixXd delay_line_;  // n × (delay + 1)
};

}  // namespace armtune
