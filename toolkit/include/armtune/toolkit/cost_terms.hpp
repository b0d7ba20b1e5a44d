// The composite tuning cost (method.md §6.1–§6.2), post-hoc from metrics and streaming one tick at a time,
// with the same definitions as compute_metrics (metrics.hpp: sampling convention, impact
// segments, recovery intervals, settling band, overshoot).
//
//   J = w_ss·J_ss + w_tv·J_tv + w_os·J_os + w_ts·J_ts
//   J_ss = Σ_i ∫_{t_ss}^{T} |e_i| dt   — rectangle rule with the tick period: sample k held over
//          [t_k, t_k + dt) and weighted by the length of that interval inside [t_ss, T); this
//          equals Σ_i mae_ss_i · (T − t_ss) for any t_ss (0 when T <= t_ss);
//   J_tv = Σ_i Σ_{k>=1} |τ_i(k) − τ_i(k−1)|  — the first sample has no predecessor;
//   J_os = Σ_i overshoot_i;  J_ts = Σ_i settling_time_i.
#pragma once

#include <limits>
#include <vector>

#include <Eigen/Core>

#include "armtune/toolkit/metrics.hpp"

namespace armtune {

// Weights of the four terms. No defaults here: they live in config (method.md §6.1). They start as NaN
// so that a weight the loader did not set fails validate().
struct CostWeights {
  double w_ss = std::numeric_limits<double>::quiet_NaN();  // 1/(rad·s)
  double w_tv = std::numeric_limits<double>::quiet_NaN();  // 1/(N·m)
  double w_os = std::numeric_limits<double>::quiet_NaN();  // dimensionless
  double w_ts = std::numeric_limits<double>::quiet_NaN();  // 1/s

  // Throws std::invalid_argument naming the field unless it is finite and >= 0.
  void validate() const;
};

// The unweighted terms and the weighted total J.
struct CostBreakdown {
  double J = 0.0;     // weighted total
  double J_ss = 0.0;  // rad·s
  double J_tv = 0.0;  // N·m
  double J_os = 0.0;  // dimensionless (sum of fractions of |e_i(0)|)
  double J_ts = 0.0;  // s
};

// J from per-joint metrics of a run of length T (s, = samples·dt as in compute_metrics).
// Throws std::invalid_argument on bad weights or settings, or T non-finite or < 0.
CostBreakdown cost_from_metrics(const std::vector<JointMetrics>& metrics,
                                const CostWeights& weights, const MetricsSettings& settings,
                                double T);

// Streaming J fed one control tick at a time; add() does not allocate. Usage:
//   CostAccumulator acc(n, dt, settings, weights);
//   acc.reset(e0, t0);
//   for each tick k: acc.add(t0 + k·dt, e(k), tau(k));   // the tick at t0 included, e(0) = e0
//   if (acc.lower_bound().J > bound) stop;  ...  acc.finish().J
// Times in `settings` (t_ss, impact_times) are relative to t0. On signals recorded with the same
// ticks, finish() equals cost_from_metrics(compute_metrics(…), …, elapsed()) up to rounding.
class CostAccumulator {
 public:
  // n: joints (> 0); dt: tick period, s (> 0), the hold interval of every sample.
  // Throws std::invalid_argument on bad arguments, settings or weights.
  CostAccumulator(Eigen::Index n, double dt, const MetricsSettings& settings,
                  const CostWeights& weights);

  // Starts a run. e0: e(0), rad (n), which sets each joint's settling band and overshoot sign;
  // t0: s, time of the first tick, the origin of all times. Throws on a wrong size or a
  // non-finite e0 or t0.
  void reset(const Eigen::Ref<const Eigen::VectorXd>& e0, double t0 = 0.0);

  // One tick at time t (s; ticks strictly increasing, spaced by dt): e, rad (n); tau, N·m (n).
  // Values must be finite (a diverged run is stopped by the caller, method.md §6.4). Pass contiguous
  // vectors: another expression would be copied into a temporary. Throws std::logic_error
  // before reset() and std::invalid_argument on a wrong size.
  void add(double t, const Eigen::Ref<const Eigen::VectorXd>& e,
           const Eigen::Ref<const Eigen::VectorXd>& tau);

  // J_lower(t) (method.md §6.2): J_ss and J_tv so far, the overshoot so far and the settling time
  // known so far — the end of the last excursion out of the settling band that no later
  // recovery interval can swallow (excursions after the current impact's last excursion out of
  // its recovery band are held back until the next impact or the end). Non-decreasing in t and
  // <= finish() of the completed run, term by term.
  CostBreakdown lower_bound() const;

  // J of the run as if it ended after the last add() (T = elapsed()).
  CostBreakdown finish() const;

  // T so far: time of the last tick − t0 + dt, s (0 before the first add()).
  double elapsed() const;

  Eigen::Index dof() const { return n_; }

 private:
  void close_segment();
  void open_segment(Eigen::Index impact);
  // The terms and J; final_settling: include the excursions still held back (finish()).
  CostBreakdown weighted(bool final_settling) const;

  Eigen::Index n_;
  double dt_;
  double eps_;
  MetricsSettings settings_;
  CostWeights weights_;

  bool ready_ = false;
  bool has_prev_ = false;
  double t0_ = 0.0;
  double elapsed_ = 0.0;
  Eigen::Index next_impact_ = 0;  // first impact not yet reached
  Eigen::Index segment_ = -1;     // impact whose segment the last tick is in, -1 before the first

  Eigen::VectorXd abs_e0_;            // rad (n)
  Eigen::VectorXd sign_e0_;           // ±1 (n)
  Eigen::VectorXd settle_band_;       // rad (n)
  Eigen::VectorXd prev_tau_;          // N·m (n)
  Eigen::VectorXd int_ss_;            // rad·s (n), J_ss per joint
  Eigen::VectorXd tv_;                // N·m (n), J_tv per joint
  Eigen::VectorXd overshoot_;         // (n)
  Eigen::VectorXd settle_committed_;  // s (n), settling time that no later sample can undo
  Eigen::VectorXd settle_pending_;    // s (n), end of an excursion after the last recovery
                                      // excursion of the current segment, −1 if none
  Eigen::VectorXd recovery_band_;     // rad (n), band of the current segment
  Eigen::MatrixXd pre_level_;         // rad (n × impacts), max |e| before each impact
};

}  // namespace armtune
