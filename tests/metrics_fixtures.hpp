// Shared by the metric and cost tests: synthetic closed-loop records with known answers
// (method.md §5–6), and small helpers.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "armtune/toolkit/cost_terms.hpp"
#include "armtune/toolkit/metrics.hpp"


namespace armtune::metrics_test {

using namespace armtune;  // NOLINT

constexpr double kPi = 3.14159265358979323846;

struct Record {
  double dt;
  SampleMatrix e;
  SampleMatrix tau;
  double T() const { return static_cast<double>(e.rows()) * dt; }
};

// N samples of n joints; e(k, j) = fe(t_k, j), tau(k, j) = ft(t_k, j) with t_k = k·dt.
inline Record make_run(double dt, Eigen::Index N, Eigen::Index n,
             const std::function<double(double, Eigen::Index)>& fe,
             const std::function<double(double, Eigen::Index)>& ft) {
  Record r{dt, SampleMatrix(N, n), SampleMatrix(N, n)};
  for (Eigen::Index k = 0; k < N; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (Eigen::Index j = 0; j < n; ++j) {
      r.e(k, j) = fe(t, j);
      r.tau(k, j) = ft(t, j);
    }
  }
  return r;
}

inline double zero(double, Eigen::Index) { return 0.0; }

inline JointMetrics metrics1(const Record& r, const MetricsSettings& s) {
  return compute_metrics(SignalView(r.dt, r.e, r.tau), s).at(0);
}

inline std::vector<double> fields(const JointMetrics& m) {
  return {m.mae_ss,      m.mae_ss_excl,    m.max_abs_e,   m.max_abs_e_ss, m.rms_e,
          m.chatter_pp,  m.torque_tv,      m.max_abs_tau, m.saturated_time,
          m.impact_peak, m.recovery_time,  m.settling_time, m.overshoot};
}

inline void expect_all_finite(const std::vector<JointMetrics>& ms) {
  for (const JointMetrics& m : ms) {
    for (double v : fields(m)) EXPECT_TRUE(std::isfinite(v)) << v;
  }
}

inline CostWeights unit_weights() {
  CostWeights w;
  w.w_ss = 1.0;
  w.w_tv = 1.0;
  w.w_os = 1.0;
  w.w_ts = 1.0;
  return w;
}

inline std::string settings_error(const std::function<void(MetricsSettings&)>& change) {
  MetricsSettings s;
  change(s);
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}


}  // namespace armtune::metrics_test
