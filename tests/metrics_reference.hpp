// The whole-recording metrics algorithm armtune used before MetricsAccumulator (method.md §5),
// kept verbatim as an independent reference: the tests check that the streaming accumulator and
// compute_metrics give its bits on random signals, impacts and early stops.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "armtune/toolkit/metrics.hpp"

namespace armtune::reference {

namespace detail {

inline void require(bool ok, const char* field, const char* range, double got) {
  if (ok) return;
  std::ostringstream msg;
  msg << "MetricsSettings." << field << " must be " << range << " (got " << got << ")";
  throw std::invalid_argument(msg.str());
}

// Half-open interval [a, b), s.
struct Interval {
  double a;
  double b;
};

inline double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Union of [t_i − before, t_i + after) over sorted impact times, as disjoint sorted intervals.
inline std::vector<Interval> window_union(const std::vector<double>& times, double before, double after) {
  std::vector<Interval> out;
  for (double t : times) {
    const Interval w{t - before, t + after};
    if (!out.empty() && w.a <= out.back().b) {
      out.back().b = std::max(out.back().b, w.b);
    } else {
      out.push_back(w);
    }
  }
  return out;
}

// The sample grid t_k = k·dt with the pointwise membership rule of metrics.hpp.
struct Grid {
  double dt;
  double eps;
  Eigen::Index n_samples;

  double t(Eigen::Index k) const { return static_cast<double>(k) * dt; }
  // a <= t_k + ε
  bool at_or_after(Eigen::Index k, double a) const { return t(k) + eps >= a; }
  bool in(Eigen::Index k, double a, double b) const {
    const double tq = t(k) + eps;
    return tq >= a && tq < b;
  }
  // First k in [0, N] with a <= t_k + ε (N if none).
  Eigen::Index first_at_or_after(double a) const {
    double guess = std::ceil((a - eps) / dt);
    guess = std::min(std::max(guess, 0.0), static_cast<double>(n_samples));
    auto k = static_cast<Eigen::Index>(guess);
    while (k > 0 && at_or_after(k - 1, a)) --k;
    while (k < n_samples && !at_or_after(k, a)) ++k;
    return k;
  }
};

// Compensated (Neumaier) running sum: the sliding window of the moving average adds and removes
// ~10^5 samples, so a plain running sum would drift by more than the chattering it measures.
class CompensatedSum {
 public:
  void add(double x) {
    const double s = sum_ + x;
    if (std::abs(sum_) >= std::abs(x)) {
      comp_ += (sum_ - s) + x;
    } else {
      comp_ += (x - s) + sum_;
    }
    sum_ = s;
  }
  double value() const { return sum_ + comp_; }

 private:
  double sum_ = 0.0;
  double comp_ = 0.0;
};

// Peak-to-peak of τ − MA(τ) over the samples where mask is set and the whole centred window
// k ± half lies inside the run (method.md §5.3, chattering amplitude). Why not a truncated window at the
// ends: a one-sided mean lags a sloped torque by about slope·window/4, and a shrunk symmetric one
// averages too few samples to remove a fast oscillation (3 samples of an alternating ±a leave
// ±4a/3); either would report an artefact of the last few milliseconds as chattering.
template <typename Column>
inline double chatter_peak_to_peak(const Column& tau, Eigen::Index half, const std::vector<char>& mask) {
  const Eigen::Index n = tau.size();
  const Eigen::Index width = 2 * half + 1;
  if (n < width) return 0.0;
  CompensatedSum window;
  for (Eigen::Index j = 0; j < width; ++j) window.add(tau(j));
  double r_min = 0.0;
  double r_max = 0.0;
  bool any = false;
  for (Eigen::Index k = half; k + half < n; ++k) {
    if (k > half) {  // slide from [k − 1 − half, k − 1 + half] to [k − half, k + half]
      window.add(tau(k + half));
      window.add(-tau(k - 1 - half));
    }
    if (!mask[static_cast<std::size_t>(k)]) continue;
    const double r = tau(k) - window.value() / static_cast<double>(width);
    if (!any) {
      r_min = r_max = r;
      any = true;
    } else {
      r_min = std::min(r_min, r);
      r_max = std::max(r_max, r);
    }
  }
  return any ? r_max - r_min : 0.0;
}

}  // namespace detail
using namespace detail;

inline std::vector<JointMetrics> reference_metrics(const SignalView& s, const MetricsSettings& settings) {
  settings.validate();
  if (!(std::isfinite(s.dt) && s.dt > 0.0)) {
    throw std::invalid_argument("compute_metrics: dt must be finite and > 0 s");
  }
  const Eigen::Index N = s.e.rows();
  const Eigen::Index n = s.e.cols();
  if (s.tau.rows() != N || s.tau.cols() != n) {
    throw std::invalid_argument("compute_metrics: e and tau must both be samples x n");
  }
  const bool with_limits = s.effort_limits.size() > 0;
  if (with_limits) {
    if (s.effort_limits.size() != n) {
      throw std::invalid_argument("compute_metrics: effort_limits must have n entries or none");
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      if (!(s.effort_limits(i) > 0.0)) {
        throw std::invalid_argument("compute_metrics: effort_limits must be > 0 (+inf allowed)");
      }
    }
  }
  if (!s.e.allFinite() || !s.tau.allFinite()) {
    throw std::invalid_argument("compute_metrics: e and tau must be finite");
  }

  const Grid grid{s.dt, kSampleTimeTolerance * s.dt, N};
  const double dt = s.dt;
  const double T = static_cast<double>(N) * dt;
  const double t_ss = settings.t_ss;

  // Impacts that have samples: segment i = samples [start[i], start[i + 1]).
  std::vector<double> impacts;
  std::vector<Eigen::Index> start;
  for (double ti : settings.impact_times) {
    const Eigen::Index k = grid.first_at_or_after(ti);
    if (k >= N) break;
    impacts.push_back(ti);
    start.push_back(k);
  }
  const std::size_t m = impacts.size();
  auto segment_end = [&](std::size_t i) { return i + 1 < m ? start[i + 1] : N; };
  const Eigen::Index before_first_impact = m > 0 ? start[0] : N;

  // Steady-state samples and the chattering mask.
  std::vector<char> ss_mask(static_cast<std::size_t>(N), 0);
  std::vector<char> chatter_mask(static_cast<std::size_t>(N), 0);
  {
    const std::vector<Interval> chatter_excl =
        window_union(impacts, 0.5 * settings.chatter_window, settings.recovery_window);
    for (Eigen::Index k = 0; k < N; ++k) {
      const bool ss = grid.at_or_after(k, t_ss);
      bool excluded = false;
      for (const Interval& w : chatter_excl) excluded = excluded || grid.in(k, w.a, w.b);
      ss_mask[static_cast<std::size_t>(k)] = ss ? 1 : 0;
      chatter_mask[static_cast<std::size_t>(k)] = (ss && !excluded) ? 1 : 0;
    }
  }

  // Held-signal weights of the steady-state integrals (see metrics.hpp): the weight of sample k
  // is |[t_k, t_k + dt) ∩ [t_ss, ∞)|; every hold interval ends by T.
  std::vector<double> w_ss(static_cast<std::size_t>(N));
  std::vector<double> w_excl(static_cast<std::size_t>(N));
  double excl_length = std::max(0.0, T - t_ss);
  {
    std::vector<Interval> recov = window_union(impacts, 0.0, settings.recovery_window);
    for (Interval& w : recov) w.a = std::max(w.a, t_ss);
    for (const Interval& w : recov) excl_length -= overlap(w.a, w.b, t_ss, T);
    for (Eigen::Index k = 0; k < N; ++k) {
      const double tk = grid.t(k);
      const double w = std::max(0.0, (tk + dt) - std::max(tk, t_ss));
      double cut = 0.0;
      for (const Interval& r : recov) cut += overlap(tk, tk + dt, r.a, r.b);
      w_ss[static_cast<std::size_t>(k)] = w;
      w_excl[static_cast<std::size_t>(k)] = std::max(0.0, w - cut);
    }
  }
  const bool has_excl_window = excl_length > grid.eps;

  const Eigen::Index half = static_cast<Eigen::Index>(std::llround(settings.chatter_window / (2.0 * dt)));

  std::vector<JointMetrics> out(static_cast<std::size_t>(n));
  std::vector<char> recovering(static_cast<std::size_t>(N));
  for (Eigen::Index j = 0; j < n; ++j) {
    JointMetrics& r = out[static_cast<std::size_t>(j)];
    const auto e = s.e.col(j);
    const auto tau = s.tau.col(j);
    if (N == 0) continue;

    double sum_sq = 0.0;
    double int_ss = 0.0;
    double int_excl = 0.0;
    for (Eigen::Index k = 0; k < N; ++k) {
      const double a = std::abs(e(k));
      const auto ku = static_cast<std::size_t>(k);
      r.max_abs_e = std::max(r.max_abs_e, a);
      if (ss_mask[ku]) r.max_abs_e_ss = std::max(r.max_abs_e_ss, a);
      sum_sq += e(k) * e(k);
      int_ss += a * w_ss[ku];
      int_excl += a * w_excl[ku];
    }
    r.rms_e = std::sqrt(sum_sq / static_cast<double>(N));
    r.mae_ss = T > t_ss ? int_ss / (T - t_ss) : 0.0;
    r.mae_ss_excl = has_excl_window ? int_excl / excl_length : 0.0;

    // Torque terms.
    double saturated = 0.0;
    const double limit = with_limits ? s.effort_limits(j) * (1.0 - 1e-9) : 0.0;
    for (Eigen::Index k = 0; k < N; ++k) {
      const double a = std::abs(tau(k));
      r.max_abs_tau = std::max(r.max_abs_tau, a);
      if (k > 0) r.torque_tv += std::abs(tau(k) - tau(k - 1));
      if (with_limits && a >= limit) saturated += 1.0;
    }
    r.saturated_time = saturated * dt;
    if (with_limits) r.max_tau_ratio = r.max_abs_tau / s.effort_limits(j);
    r.chatter_pp = chatter_peak_to_peak(tau, half, chatter_mask);

    // Impacts: peak, recovery band, last excursion out of the band, recovery interval.
    std::fill(recovering.begin(), recovering.end(), 0);
    for (std::size_t i = 0; i < m; ++i) {
      const double ti = impacts[i];
      const Eigen::Index k0 = start[i];
      const Eigen::Index k1 = segment_end(i);
      double pre_level = 0.0;
      for (Eigen::Index k = grid.first_at_or_after(ti - settings.pre_impact_window); k < k0; ++k) {
        pre_level = std::max(pre_level, std::abs(e(k)));
      }
      const double band = settings.recovery_band_factor * std::max(pre_level, settings.settling_floor);
      for (Eigen::Index k = k0; k < k1 && grid.in(k, ti, ti + settings.recovery_window); ++k) {
        r.impact_peak = std::max(r.impact_peak, std::abs(e(k)));
      }
      Eigen::Index last_out = k1;  // k1 = "never left"
      for (Eigen::Index k = k1 - 1; k >= k0; --k) {
        if (std::abs(e(k)) > band) {
          last_out = k;
          break;
        }
      }
      if (last_out < k1) {
        r.recovery_time = std::max(r.recovery_time, (grid.t(last_out) + dt) - ti);
        for (Eigen::Index k = k0; k <= last_out; ++k) recovering[static_cast<std::size_t>(k)] = 1;
      }
    }

    // Settling time: the end of the last hold interval outside the band, recovery left out.
    const double abs_e0 = std::abs(e(0));
    const double settle_band = std::max(settings.settling_fraction * abs_e0, settings.settling_floor);
    for (Eigen::Index k = N - 1; k >= 0; --k) {
      if (!recovering[static_cast<std::size_t>(k)] && std::abs(e(k)) > settle_band) {
        r.settling_time = grid.t(k) + dt;
        break;
      }
    }

    // Overshoot against the initial sign, before the first impact.
    if (abs_e0 > settings.settling_floor) {
      const double sign0 = e(0) > 0.0 ? 1.0 : -1.0;
      for (Eigen::Index k = 0; k < before_first_impact; ++k) {
        r.overshoot = std::max(r.overshoot, std::max(0.0, -sign0 * e(k)) / abs_e0);
      }
    }
  }
  return out;
}

}  // namespace armtune::reference
