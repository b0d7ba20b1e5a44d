// Closed-loop metrics (method.md §5): settings, views and compute_metrics, which feeds a recording
// to MetricsAccumulator (metrics_stream.cpp); conventions and definitions in metrics.hpp.
#include "armtune/toolkit/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace armtune {

namespace {

void require(bool ok, const char* field, const char* range, double got) {
  if (ok) return;
  std::ostringstream msg;
  msg << "MetricsSettings." << field << " must be " << range << " (got " << got << ")";
  throw std::invalid_argument(msg.str());
}

}  // namespace

void MetricsSettings::validate() const {
  require(std::isfinite(t_ss) && t_ss >= 0.0, "t_ss", "finite and >= 0 s", t_ss);
  require(std::isfinite(recovery_window) && recovery_window > 0.0, "recovery_window", "finite and > 0 s",
          recovery_window);
  require(std::isfinite(chatter_window) && chatter_window > 0.0, "chatter_window", "finite and > 0 s", chatter_window);
  require(std::isfinite(settling_fraction) && settling_fraction > 0.0 && settling_fraction < 1.0, "settling_fraction",
          "in (0, 1)", settling_fraction);
  require(std::isfinite(settling_floor) && settling_floor > 0.0, "settling_floor", "finite and > 0 rad",
          settling_floor);
  require(std::isfinite(pre_impact_window) && pre_impact_window > 0.0, "pre_impact_window", "finite and > 0 s",
          pre_impact_window);
  require(std::isfinite(recovery_band_factor) && recovery_band_factor >= 1.0, "recovery_band_factor", "finite and >= 1",
          recovery_band_factor);
  for (std::size_t i = 0; i < impact_times.size(); ++i) {
    const double t = impact_times[i];
    require(std::isfinite(t) && t >= 0.0, "impact_times", "finite and >= 0 s", t);
    if (i > 0) {
      require(t > impact_times[i - 1], "impact_times", "strictly increasing", t);
    }
  }
}

SignalView::SignalView(double period, const SampleMatrix& error, const SampleMatrix& torque,
                       const Eigen::VectorXd& limits)
    : dt(period),
      e(error.data(), error.rows(), error.cols()),
      tau(torque.data(), torque.rows(), torque.cols()),
      effort_limits(limits.data(), limits.size()) {}

SignalView::SignalView(double period, const SampleMatrix& error, const SampleMatrix& torque)
    : dt(period),
      e(error.data(), error.rows(), error.cols()),
      tau(torque.data(), torque.rows(), torque.cols()),
      effort_limits(nullptr, 0) {}

SignalView::SignalView(double period, const double* error, const double* torque, Eigen::Index samples, Eigen::Index n,
                       const double* limits, Eigen::Index n_limits)
    : dt(period), e(error, samples, n), tau(torque, samples, n), effort_limits(limits, limits ? n_limits : 0) {}

std::vector<JointMetrics> compute_metrics(const SignalView& s, const MetricsSettings& settings) {
  const Eigen::Index N = s.e.rows();
  const Eigen::Index n = s.e.cols();
  const Eigen::VectorXd limits = s.effort_limits;
  MetricsAccumulator acc(settings, s.dt, n, limits, N);  // checks the settings, dt and the limits
  if (s.tau.rows() != N || s.tau.cols() != n) {
    throw std::invalid_argument("compute_metrics: e and tau must both be samples x n");
  }
  if (!s.e.allFinite() || !s.tau.allFinite()) {
    throw std::invalid_argument("compute_metrics: e and tau must be finite");
  }
  for (Eigen::Index k = 0; k < N; ++k) acc.push(s.e.data() + k * n, s.tau.data() + k * n);
  return acc.finish();
}

}  // namespace armtune
