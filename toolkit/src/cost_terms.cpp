// The composite cost, post-hoc and streaming (method.md §6.1–§6.2); definitions in cost_terms.hpp and
// metrics.hpp. The streaming code is written on its own (not by calling compute_metrics) so that
// the test comparing the two checks one against an independent implementation.
#include "armtune/toolkit/cost_terms.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace armtune {

namespace {

void require_weight(double w, const char* field) {
  if (std::isfinite(w) && w >= 0.0) return;
  std::ostringstream msg;
  msg << "CostWeights." << field << " must be finite and >= 0 (got " << w << ")";
  throw std::invalid_argument(msg.str());
}

CostBreakdown combine(const CostWeights& w, double J_ss, double J_tv, double J_os, double J_ts) {
  CostBreakdown c;
  c.J_ss = J_ss;
  c.J_tv = J_tv;
  c.J_os = J_os;
  c.J_ts = J_ts;
  c.J = w.w_ss * J_ss + w.w_tv * J_tv + w.w_os * J_os + w.w_ts * J_ts;
  return c;
}

}  // namespace

void CostWeights::validate() const {
  require_weight(w_ss, "w_ss");
  require_weight(w_tv, "w_tv");
  require_weight(w_os, "w_os");
  require_weight(w_ts, "w_ts");
}

CostBreakdown cost_from_metrics(const std::vector<JointMetrics>& metrics,
                                const CostWeights& weights, const MetricsSettings& settings,
                                double T) {
  weights.validate();
  settings.validate();
  if (!(std::isfinite(T) && T >= 0.0)) {
    throw std::invalid_argument("cost_from_metrics: T must be finite and >= 0 s");
  }
  const double ss_length = std::max(0.0, T - settings.t_ss);
  double J_ss = 0.0, J_tv = 0.0, J_os = 0.0, J_ts = 0.0;
  for (const JointMetrics& m : metrics) {
    J_ss += m.mae_ss * ss_length;
    J_tv += m.torque_tv;
    J_os += m.overshoot;
    J_ts += m.settling_time;
  }
  return combine(weights, J_ss, J_tv, J_os, J_ts);
}

CostAccumulator::CostAccumulator(Eigen::Index n, double dt, const MetricsSettings& settings,
                                 const CostWeights& weights)
    : n_(n), dt_(dt), eps_(kSampleTimeTolerance * dt), settings_(settings), weights_(weights) {
  if (n <= 0) throw std::invalid_argument("CostAccumulator: n must be > 0");
  if (!(std::isfinite(dt) && dt > 0.0)) {
    throw std::invalid_argument("CostAccumulator: dt must be finite and > 0 s");
  }
  settings_.validate();
  weights_.validate();
  const auto m = static_cast<Eigen::Index>(settings_.impact_times.size());
  abs_e0_.setZero(n);
  sign_e0_.setZero(n);
  settle_band_.setZero(n);
  prev_tau_.setZero(n);
  int_ss_.setZero(n);
  tv_.setZero(n);
  overshoot_.setZero(n);
  settle_committed_.setZero(n);
  settle_pending_.setConstant(n, -1.0);
  recovery_band_.setZero(n);
  pre_level_.setZero(n, m);
}

void CostAccumulator::reset(const Eigen::Ref<const Eigen::VectorXd>& e0, double t0) {
  if (e0.size() != n_) throw std::invalid_argument("CostAccumulator::reset: e0 must have n entries");
  if (!e0.allFinite() || !std::isfinite(t0)) {
    throw std::invalid_argument("CostAccumulator::reset: e0 and t0 must be finite");
  }
  for (Eigen::Index i = 0; i < n_; ++i) {
    abs_e0_(i) = std::abs(e0(i));
    sign_e0_(i) = e0(i) > 0.0 ? 1.0 : -1.0;
    settle_band_(i) = std::max(settings_.settling_fraction * abs_e0_(i), settings_.settling_floor);
  }
  prev_tau_.setZero();
  int_ss_.setZero();
  tv_.setZero();
  overshoot_.setZero();
  settle_committed_.setZero();
  settle_pending_.setConstant(-1.0);
  recovery_band_.setZero();
  pre_level_.setZero();
  t0_ = t0;
  elapsed_ = 0.0;
  next_impact_ = 0;
  segment_ = -1;
  has_prev_ = false;
  ready_ = true;
}

void CostAccumulator::close_segment() {
  if (segment_ < 0) return;
  // Excursions after the segment's last recovery excursion are outside its recovery interval.
  for (Eigen::Index i = 0; i < n_; ++i) {
    settle_committed_(i) = std::max(settle_committed_(i), settle_pending_(i));
    settle_pending_(i) = -1.0;
  }
}

void CostAccumulator::open_segment(Eigen::Index impact) {
  segment_ = impact;
  for (Eigen::Index i = 0; i < n_; ++i) {
    recovery_band_(i) = settings_.recovery_band_factor *
                        std::max(pre_level_(i, impact), settings_.settling_floor);
    settle_pending_(i) = -1.0;
  }
}

void CostAccumulator::add(double t, const Eigen::Ref<const Eigen::VectorXd>& e,
                          const Eigen::Ref<const Eigen::VectorXd>& tau) {
  if (!ready_) throw std::logic_error("CostAccumulator::add before reset");
  if (e.size() != n_ || tau.size() != n_) {
    throw std::invalid_argument("CostAccumulator::add: e and tau must have n entries");
  }
  const double tr = t - t0_;
  const double tq = tr + eps_;  // pointwise membership time (metrics.hpp)
  const double hold_end = tr + dt_;
  const auto m = static_cast<Eigen::Index>(settings_.impact_times.size());
  const std::vector<double>& impacts = settings_.impact_times;

  // Enter the segment of every impact this tick has reached (several if they share a tick).
  while (next_impact_ < m && tq >= impacts[static_cast<std::size_t>(next_impact_)]) {
    close_segment();
    open_segment(next_impact_);
    ++next_impact_;
  }
  // Pre-impact levels of the impacts ahead whose window [t_j − pre, t_j) holds this tick; the
  // window starts grow with j, so stop at the first that does not.
  for (Eigen::Index j = next_impact_; j < m; ++j) {
    if (!(tq >= impacts[static_cast<std::size_t>(j)] - settings_.pre_impact_window)) break;
    for (Eigen::Index i = 0; i < n_; ++i) {
      pre_level_(i, j) = std::max(pre_level_(i, j), std::abs(e(i)));
    }
  }

  const double w_ss = std::max(0.0, hold_end - std::max(tr, settings_.t_ss));
  for (Eigen::Index i = 0; i < n_; ++i) {
    const double a = std::abs(e(i));
    int_ss_(i) += a * w_ss;
    if (has_prev_) tv_(i) += std::abs(tau(i) - prev_tau_(i));
    prev_tau_(i) = tau(i);
    if (segment_ < 0) {
      if (abs_e0_(i) > settings_.settling_floor) {
        overshoot_(i) = std::max(overshoot_(i), std::max(0.0, -sign_e0_(i) * e(i)) / abs_e0_(i));
      }
      if (a > settle_band_(i)) settle_committed_(i) = hold_end;
    } else if (a > recovery_band_(i)) {
      // Still recovering: everything since the impact belongs to the recovery interval.
      settle_pending_(i) = -1.0;
    } else if (a > settle_band_(i)) {
      settle_pending_(i) = hold_end;
    }
  }
  has_prev_ = true;
  elapsed_ = hold_end;
}

// Sums over joints in one fixed order, so that lower_bound() <= finish() holds in floating
// point too (a sum of term-wise larger non-negative values is never smaller).
CostBreakdown CostAccumulator::weighted(bool final_settling) const {
  double J_ss = 0.0, J_tv = 0.0, J_os = 0.0, J_ts = 0.0;
  for (Eigen::Index i = 0; i < n_; ++i) {
    J_ss += int_ss_(i);
    J_tv += tv_(i);
    J_os += overshoot_(i);
    J_ts += final_settling ? std::max(settle_committed_(i), settle_pending_(i))
                           : settle_committed_(i);
  }
  return combine(weights_, J_ss, J_tv, J_os, J_ts);
}

CostBreakdown CostAccumulator::lower_bound() const { return weighted(false); }

CostBreakdown CostAccumulator::finish() const { return weighted(true); }

double CostAccumulator::elapsed() const { return elapsed_; }

}  // namespace armtune
