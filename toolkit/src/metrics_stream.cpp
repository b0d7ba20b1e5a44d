// MetricsAccumulator (metrics.hpp): the metrics of method.md §5 one sample at a time. Every
// quantity is the one compute_metrics defined on the whole recording, kept as a running value:
//   sums (e², |e|·w_ss, |e|·w_excl, |Δτ|, saturated samples) and maxima run in sample order;
//   the chattering residual r(k) = τ(k) − MA(k) needs the samples up to k + h: a ring buffer of
//   the last 2h + 2 torques slides the compensated window sum exactly as the whole-signal loop did;
//   impact i's band needs the maximum |e| over [t_i − pre_impact_window, t_i), complete when its
//   segment starts; its recovery ends at the segment's last sample outside the band and the
//   settling time at the last sample outside the settling band that is not in a recovery, so each
//   region (before the first impact, each segment) keeps its last sample outside each band.
// Whether an impact has samples (its first sample < N) decides its windows; N is only known at
// the end, so the two terms near an impact that depend on it are committed one sample late: the
// held-signal weight of sample k once sample k + 1 exists (an impact without samples lies after
// t_{k+1} + ε and cannot cut [t_k, t_k + dt)), the residual r(k) once sample k + h + 1 exists
// (such an impact's chattering window starts after t_k + ε, since h >= T_ch/(2 dt) − 1/2).
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "armtune/toolkit/metrics.hpp"
#include "metrics_detail.hpp"

namespace armtune {

using metrics_detail::CompensatedSum;
using metrics_detail::Grid;
using metrics_detail::Interval;
using metrics_detail::overlap;

namespace {

struct Joint {
  JointMetrics r;
  double sum_sq = 0.0, int_ss = 0.0, int_excl = 0.0, saturated = 0.0, prev_tau = 0.0;
  double pending_abs_e = 0.0;  // |e| of the last sample, its w_excl term not yet added
  CompensatedSum window;       // Σ τ over the chattering window
  double r_min = 0.0, r_max = 0.0, pending_r = 0.0;
  bool any_r = false;
  double abs_e0 = 0.0, sign0 = 1.0, settle_band = 0.0, band = 0.0;
  // Last sample of the current region outside the settling band / the recovery band; the latest
  // settling candidate of the closed regions (−1: none).
  Eigen::Index last_s = -1, last_b = -1, best = -1;
};

}  // namespace

struct MetricsAccumulator::State {
  MetricsSettings settings;
  Grid grid{};
  Eigen::Index n = 0, half = 0, width = 0, slots = 1, max_samples = 0;
  std::vector<double> limit, threshold;  // n each, or empty without limits
  std::vector<double> impacts;           // t_i
  std::vector<Eigen::Index> start, pre;  // first sample at or after t_i, t_i − pre_impact_window
  std::vector<Interval> chatter;         // [t_i − T_ch/2, t_i + T_rec) per impact
  std::vector<Interval> recov;           // ∪ [t_i, t_i + T_rec) over the confirmed impacts, a >= t_ss
  std::size_t confirmed = 0;             // impacts whose first sample has been pushed
  Eigen::Index k = 0;                    // samples pushed
  Eigen::Index at = 0;                   // k % slots, kept by push without a division
  bool pending_r = false;                // r(k − 1 − h) computed, not yet committed
  std::vector<Joint> joints;
  std::vector<double> ring;       // n × slots: the last width + 1 torques
  std::vector<double> pre_level;  // n × impacts: max |e| over the pre-impact window

  double w_excl(Eigen::Index kk) const {  // held-signal weight outside the recoveries (metrics.hpp)
    const double tk = grid.t(kk), dt = grid.dt;
    const double w = std::max(0.0, (tk + dt) - std::max(tk, settings.t_ss));
    double cut = 0.0;
    for (const Interval& iv : recov) cut += overlap(tk, tk + dt, iv.a, iv.b);
    return std::max(0.0, w - cut);
  }
  bool chatter_sample(Eigen::Index kk) const {
    if (!grid.at_or_after(kk, settings.t_ss)) return false;
    for (std::size_t i = 0; i < confirmed; ++i)
      if (grid.in(kk, chatter[i].a, chatter[i].b)) return false;
    return true;
  }
  // The deferred terms' factors, the same for every joint: the previous sample's w_excl and
  // whether r(k − 1 − h) is a chattering sample.
  struct Deferred {
    double w_excl = 0.0;
    bool chatter = false;
  };
  Deferred deferred() const { return {k > 0 ? w_excl(k - 1) : 0.0, pending_r && chatter_sample(k - 1 - half)}; }
  // Adds the deferred terms of the previous sample and of r(k − 1 − h) to `j`.
  void commit(Joint& j, const Deferred& d) const {
    if (k > 0) j.int_excl += j.pending_abs_e * d.w_excl;
    if (d.chatter) {
      j.r_min = j.any_r ? std::min(j.r_min, j.pending_r) : j.pending_r;
      j.r_max = j.any_r ? std::max(j.r_max, j.pending_r) : j.pending_r;
      j.any_r = true;
    }
  }
  // Ends the current region (before the first impact, or the segment of impact confirmed − 1).
  void close_region(Joint& j) const {
    Eigen::Index candidate = j.last_s;
    if (confirmed > 0 && j.last_b >= 0) {
      j.r.recovery_time = std::max(j.r.recovery_time, (grid.t(j.last_b) + grid.dt) - impacts[confirmed - 1]);
      candidate = j.last_s > j.last_b ? j.last_s : -1;
    }
    j.best = std::max(j.best, candidate);
  }
};

MetricsAccumulator::MetricsAccumulator(const MetricsSettings& settings, double dt, Eigen::Index n,
                                       const Eigen::VectorXd& effort_limits, Eigen::Index max_samples)
    : s_(std::make_unique<State>()) {
  settings.validate();
  if (!(std::isfinite(dt) && dt > 0.0)) throw std::invalid_argument("compute_metrics: dt must be finite and > 0 s");
  if (n < 0) throw std::invalid_argument("compute_metrics: n must be >= 0");
  if (effort_limits.size() > 0) {
    if (effort_limits.size() != n)
      throw std::invalid_argument("compute_metrics: effort_limits must have n entries or none");
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(effort_limits(i) > 0.0))
        throw std::invalid_argument("compute_metrics: effort_limits must be > 0 (+inf allowed)");
  }
  State& S = *s_;
  S.settings = settings;
  S.grid = Grid{dt, kSampleTimeTolerance * dt};
  S.n = n;
  if (max_samples < 0) throw std::invalid_argument("compute_metrics: max_samples must be >= 0");
  S.max_samples = max_samples;
  const double h = settings.chatter_window / (2.0 * dt);  // below 2^52: llround is exact
  S.half = h < 4.5e15 ? static_cast<Eigen::Index>(std::llround(h)) : static_cast<Eigen::Index>(4.5e15);
  S.width = 2 * S.half + 1;
  // A window longer than the run never gives a residual: the ring then only needs the run.
  S.slots = std::min(S.width, max_samples) + 1;
  for (Eigen::Index i = 0; i < effort_limits.size(); ++i) {
    S.limit.push_back(effort_limits(i));
    S.threshold.push_back(effort_limits(i) * (1.0 - 1e-9));
  }
  for (double t : settings.impact_times) {
    S.impacts.push_back(t);
    S.start.push_back(S.grid.first_at_or_after(t));
    S.pre.push_back(S.grid.first_at_or_after(t - settings.pre_impact_window));
    S.chatter.push_back({t - 0.5 * settings.chatter_window, t + settings.recovery_window});
  }
  S.recov.reserve(S.impacts.size());
  S.joints.resize(static_cast<std::size_t>(n));
  S.ring.assign(static_cast<std::size_t>(n * S.slots), 0.0);
  S.pre_level.assign(static_cast<std::size_t>(n) * S.impacts.size(), 0.0);
}

MetricsAccumulator::MetricsAccumulator(MetricsAccumulator&&) noexcept = default;
MetricsAccumulator& MetricsAccumulator::operator=(MetricsAccumulator&&) noexcept = default;
MetricsAccumulator::~MetricsAccumulator() = default;

void MetricsAccumulator::reset() {
  State& S = *s_;
  S.confirmed = 0;
  S.k = 0;
  S.at = 0;
  S.pending_r = false;
  S.recov.clear();
  std::fill(S.joints.begin(), S.joints.end(), Joint{});
  std::fill(S.pre_level.begin(), S.pre_level.end(), 0.0);
}

Eigen::Index MetricsAccumulator::samples() const { return s_->k; }

void MetricsAccumulator::push(const double* e, const double* tau) {
  State& S = *s_;
  const Eigen::Index n = S.n, k = S.k, m = static_cast<Eigen::Index>(S.impacts.size());
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(e[i]) || !std::isfinite(tau[i]))
      throw std::invalid_argument("compute_metrics: e and tau must be finite");
  if (k >= S.max_samples) throw std::logic_error("MetricsAccumulator: more samples than max_samples");
  // Sample k exists: open the segments of the impacts starting here, then commit what waited for
  // this sample (with those impacts' windows).
  if (S.confirmed < S.impacts.size() && S.start[S.confirmed] <= k) {
    while (S.confirmed < S.impacts.size() && S.start[S.confirmed] <= k) {
      for (Eigen::Index i = 0; i < n; ++i) {
        Joint& j = S.joints[static_cast<std::size_t>(i)];
        S.close_region(j);
        j.band = S.settings.recovery_band_factor *
                 std::max(S.pre_level[static_cast<std::size_t>(i * m) + S.confirmed], S.settings.settling_floor);
        j.last_s = j.last_b = -1;
      }
      ++S.confirmed;
    }
    metrics_detail::window_union(S.impacts, S.confirmed, 0.0, S.settings.recovery_window, S.recov);
    for (Interval& iv : S.recov) iv.a = std::max(iv.a, S.settings.t_ss);
  }
  const State::Deferred d = S.deferred();
  for (Joint& j : S.joints) S.commit(j, d);
  S.pending_r = false;
  const double tk = S.grid.t(k), dt = S.grid.dt;
  const bool ss = S.grid.at_or_after(k, S.settings.t_ss);
  const double w_ss = std::max(0.0, (tk + dt) - std::max(tk, S.settings.t_ss));
  const std::size_t seg = S.confirmed;  // segment of impact seg − 1 (0: before the first impact)
  const bool in_peak = seg > 0 && S.grid.in(k, S.impacts[seg - 1], S.impacts[seg - 1] + S.settings.recovery_window);
  const Eigen::Index slots = S.slots;
  // Ring slots of samples k, k − width and k − half (width < slots when the window fits the run,
  // else those samples never come): k % slots without an integer division a joint.
  const auto back = [&](Eigen::Index by) { return S.at >= by ? S.at - by : S.at - by + slots; };
  const Eigen::Index now = S.at, gone = k >= S.width ? back(S.width) : 0, mid = k + 1 >= S.width ? back(S.half) : 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    Joint& j = S.joints[static_cast<std::size_t>(i)];
    JointMetrics& r = j.r;
    const double a = std::abs(e[i]);
    if (k == 0) {
      j.abs_e0 = a;
      j.sign0 = e[i] > 0.0 ? 1.0 : -1.0;
      j.settle_band = std::max(S.settings.settling_fraction * a, S.settings.settling_floor);
    }
    r.max_abs_e = std::max(r.max_abs_e, a);
    if (ss) r.max_abs_e_ss = std::max(r.max_abs_e_ss, a);
    j.sum_sq += e[i] * e[i];
    j.int_ss += a * w_ss;
    j.pending_abs_e = a;
    // Torque terms and the chattering window (slide [k − 2h − 1, k − 1] to [k − 2h, k]).
    const double ta = std::abs(tau[i]);
    r.max_abs_tau = std::max(r.max_abs_tau, ta);
    if (k > 0) r.torque_tv += std::abs(tau[i] - j.prev_tau);
    j.prev_tau = tau[i];
    if (!S.threshold.empty() && ta >= S.threshold[static_cast<std::size_t>(i)]) j.saturated += 1.0;
    double* ring = S.ring.data() + i * slots;
    ring[now] = tau[i];
    j.window.add(tau[i]);
    if (k >= S.width) j.window.add(-ring[gone]);
    if (k + 1 >= S.width) j.pending_r = ring[mid] - j.window.value() / static_cast<double>(S.width);
    // Impacts: the pre-impact levels of the impacts ahead, this segment's peak and excursions.
    for (std::size_t q = S.confirmed; q < S.impacts.size() && S.pre[q] <= k; ++q) {
      double& level = S.pre_level[static_cast<std::size_t>(i * m) + q];
      level = std::max(level, a);
    }
    if (in_peak) r.impact_peak = std::max(r.impact_peak, a);
    if (seg > 0 && a > j.band) j.last_b = k;
    if (a > j.settle_band) j.last_s = k;
    if (seg == 0 && j.abs_e0 > S.settings.settling_floor)
      r.overshoot = std::max(r.overshoot, std::max(0.0, -j.sign0 * e[i]) / j.abs_e0);
  }
  S.pending_r = k + 1 >= S.width;
  S.k = k + 1;
  S.at = S.at + 1 == slots ? 0 : S.at + 1;
}

std::vector<JointMetrics> MetricsAccumulator::finish() const {
  const State& S = *s_;
  std::vector<JointMetrics> out(static_cast<std::size_t>(S.n));
  const Eigen::Index N = S.k;
  if (N == 0) return out;
  const double dt = S.grid.dt, T = static_cast<double>(N) * dt, t_ss = S.settings.t_ss;
  double excl_length = std::max(0.0, T - t_ss);
  for (const Interval& iv : S.recov) excl_length -= overlap(iv.a, iv.b, t_ss, T);
  const bool has_excl_window = excl_length > S.grid.eps;
  const State::Deferred d = S.deferred();
  for (Eigen::Index i = 0; i < S.n; ++i) {
    Joint j = S.joints[static_cast<std::size_t>(i)];
    S.commit(j, d);  // no sample follows the last one
    S.close_region(j);
    JointMetrics& r = j.r;
    r.rms_e = std::sqrt(j.sum_sq / static_cast<double>(N));
    r.mae_ss = T > t_ss ? j.int_ss / (T - t_ss) : 0.0;
    r.mae_ss_excl = has_excl_window ? j.int_excl / excl_length : 0.0;
    r.saturated_time = j.saturated * dt;
    if (!S.limit.empty()) r.max_tau_ratio = r.max_abs_tau / S.limit[static_cast<std::size_t>(i)];
    r.chatter_pp = j.any_r ? j.r_max - j.r_min : 0.0;
    r.settling_time = j.best >= 0 ? S.grid.t(j.best) + dt : 0.0;
    out[static_cast<std::size_t>(i)] = r;
  }
  return out;
}

}  // namespace armtune
