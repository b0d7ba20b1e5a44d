// MetricsAccumulator (streamed metrics, method.md §5.1) against the whole-recording algorithm it
// replaced (tests/metrics_reference.hpp, kept verbatim): the same bits for every metric on random
// signals with random impacts — impacts on the grid, between samples, in the last hold interval,
// after the end, closer together than a sample, overlapping windows — random lengths (runs shorter
// than the chattering window, early stops), and with limits; finish() in mid-run equals the
// metrics of the prefix; reset() starts over; push and reset do not allocate.
#include <gtest/gtest.h>

#include <random>

#include "alloc_counter.hpp"
#include "armtune/toolkit/metrics.hpp"
#include "metrics_compare.hpp"
#include "metrics_reference.hpp"

namespace armtune {
namespace {

using test::expect_same_metrics;

struct Case {
  MetricsSettings settings;
  double dt;
  SampleMatrix e, tau;
  Eigen::VectorXd limits;
};

// A decaying, oscillating error with impact kicks and a torque with chattering and saturation.
Case random_case(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Case c;
  c.dt = 1e-3 * (0.5 + u(rng));
  const Eigen::Index N = 1 + static_cast<Eigen::Index>(u(rng) * 3000), n = 1 + static_cast<Eigen::Index>(u(rng) * 3);
  const double T = static_cast<double>(N) * c.dt;
  MetricsSettings& s = c.settings;
  s.t_ss = u(rng) < 0.2 ? 0.0 : u(rng) * 1.2 * T;
  s.recovery_window = c.dt * (0.3 + 200.0 * u(rng));
  s.chatter_window = c.dt * (0.5 + 60.0 * u(rng));
  s.settling_fraction = 0.005 + 0.2 * u(rng);
  s.settling_floor = 1e-4 * (0.1 + u(rng));
  s.pre_impact_window = c.dt * (0.5 + 300.0 * u(rng));
  s.recovery_band_factor = 1.0 + 2.0 * u(rng);
  const int impacts = static_cast<int>(u(rng) * 5);
  double t = 0.0;
  for (int i = 0; i < impacts; ++i) {
    const double kind = u(rng);
    if (kind < 0.2 && i > 0) {
      t += 0.3 * c.dt * u(rng);  // closer than a sample to the previous one
    } else if (kind < 0.4) {
      t = std::round((t + u(rng) * T / 2) / c.dt) * c.dt;  // on the grid
    } else if (kind < 0.5) {
      t = T - c.dt * u(rng);  // in the last hold interval
    } else {
      t += u(rng) * 0.7 * T;  // anywhere, possibly after the end
    }
    if (!s.impact_times.empty() && t <= s.impact_times.back()) t = s.impact_times.back() + 1e-3 * c.dt;
    s.impact_times.push_back(t);
  }
  c.e.resize(N, n);
  c.tau.resize(N, n);
  c.limits = u(rng) < 0.5 ? Eigen::VectorXd() : Eigen::VectorXd::Constant(n, 2.0 + u(rng));
  std::normal_distribution<double> g(0.0, 1.0);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double e0 = (u(rng) < 0.1 ? 1e-5 : 0.1) * g(rng), rate = 1.0 + 10.0 * u(rng), w = 5.0 + 50.0 * u(rng);
    for (Eigen::Index k = 0; k < N; ++k) {
      const double tk = static_cast<double>(k) * c.dt;
      double e = e0 * std::exp(-rate * tk) * std::cos(w * tk) + 1e-4 * g(rng);
      for (double ti : s.impact_times)
        if (tk >= ti) e += 0.02 * std::exp(-30.0 * (tk - ti)) * (u(rng) < 0.5 ? 1.0 : 0.5);
      c.e(k, j) = e;
      c.tau(k, j) = 3.0 * std::sin(2.0 * tk) + 0.3 * (k % 2 == 0 ? 1.0 : -1.0) * u(rng) + 0.1 * g(rng);
    }
  }
  return c;
}

TEST(MetricsStream, RandomRecordingsGiveTheWholeSignalAlgorithmsBits) {
  std::mt19937_64 rng(20261216);
  for (int trial = 0; trial < 300; ++trial) {
    const Case c = random_case(rng);
    const std::string what = "trial " + std::to_string(trial);
    const SignalView view(c.dt, c.e, c.tau, c.limits);
    const std::vector<JointMetrics> want = reference::reference_metrics(view, c.settings);
    expect_same_metrics(compute_metrics(view, c.settings), want, what + " (compute_metrics)");
    // Streamed, with a larger max_samples (a run stopped early) and a mid-run finish.
    MetricsAccumulator acc(c.settings, c.dt, c.e.cols(), c.limits, 2 * c.e.rows() + 5);
    const Eigen::Index mid = c.e.rows() / 2;
    for (Eigen::Index k = 0; k < c.e.rows(); ++k) {
      if (k == mid) {
        const SampleMatrix eh = c.e.topRows(mid), th = c.tau.topRows(mid);
        expect_same_metrics(acc.finish(), reference::reference_metrics(SignalView(c.dt, eh, th, c.limits), c.settings),
                    what + " (prefix)");
      }
      acc.push(c.e.row(k).data(), c.tau.row(k).data());
    }
    expect_same_metrics(acc.finish(), want, what + " (streamed)");
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(MetricsStream, ResetStartsOverWithoutAllocating) {
  std::mt19937_64 rng(7);
  const Case c = random_case(rng);
  MetricsAccumulator acc(c.settings, c.dt, c.e.cols(), c.limits, c.e.rows());
  for (Eigen::Index k = 0; k < c.e.rows(); ++k) acc.push(c.e.row(k).data(), c.tau.row(k).data());
  const std::vector<JointMetrics> first = acc.finish();
  const long before = test::heap_allocations();
  acc.reset();
  for (Eigen::Index k = 0; k < c.e.rows(); ++k) acc.push(c.e.row(k).data(), c.tau.row(k).data());
  EXPECT_EQ(test::heap_allocations(), before) << "reset and push must not allocate";
  expect_same_metrics(acc.finish(), first, "after reset");
  EXPECT_EQ(acc.samples(), c.e.rows());
  EXPECT_THROW(acc.push(c.e.row(0).data(), c.tau.row(0).data()), std::logic_error) << "beyond max_samples";
}

TEST(MetricsStream, RefusesNonFiniteSamplesAndBadSetup) {
  MetricsSettings s;
  MetricsAccumulator acc(s, 1e-3, 2, Eigen::VectorXd(), 10);
  const double ok[2] = {0.1, 0.2}, bad[2] = {0.1, std::nan("")};
  EXPECT_THROW(acc.push(bad, ok), std::invalid_argument);
  EXPECT_THROW(acc.push(ok, bad), std::invalid_argument);
  EXPECT_EQ(acc.samples(), 0) << "a refused sample is not taken";
  EXPECT_THROW(MetricsAccumulator(s, 0.0, 2, Eigen::VectorXd(), 10), std::invalid_argument);
  EXPECT_THROW(MetricsAccumulator(s, 1e-3, 2, Eigen::VectorXd::Zero(2), 10), std::invalid_argument);
  EXPECT_THROW(MetricsAccumulator(s, 1e-3, 2, Eigen::VectorXd::Ones(3), 10), std::invalid_argument);
  s.chatter_window = 1e300;  // a window beyond any run: no residual, no huge buffer
  MetricsAccumulator wide(s, 1e-3, 2, Eigen::VectorXd(), 10);
  for (int k = 0; k < 10; ++k) wide.push(ok, ok);
  EXPECT_EQ(wide.finish()[0].chatter_pp, 0.0);
}

}  // namespace
}  // namespace armtune
