// The streaming cost (method.md §6): weights validation, streaming J against the post-hoc J
// from the metrics, the partial-run lower bound, degenerate runs, no allocation in add().
#include <gtest/gtest.h>

#include "metrics_fixtures.hpp"

using namespace armtune;
using namespace armtune::metrics_test;  // NOLINT: the shared test fixtures

TEST(Cost, WeightsMustBeSetAndNonNegative) {
  CostWeights w;  // unset: NaN
  EXPECT_THROW(w.validate(), std::invalid_argument);
  w = unit_weights();
  EXPECT_NO_THROW(w.validate());
  w.w_tv = -1.0;
  try {
    w.validate();
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CostWeights.w_tv"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CostAccumulator(6, 1e-3, MetricsSettings{}, CostWeights{}), std::invalid_argument);
  EXPECT_THROW(CostAccumulator(0, 1e-3, MetricsSettings{}, unit_weights()), std::invalid_argument);
  EXPECT_THROW(CostAccumulator(6, 0.0, MetricsSettings{}, unit_weights()), std::invalid_argument);
  CostAccumulator acc(2, 1e-3, MetricsSettings{}, unit_weights());
  EXPECT_THROW(acc.add(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()), std::logic_error);
  acc.reset(Eigen::Vector2d::Zero());
  EXPECT_THROW(acc.add(0.0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
}

namespace {

// A random closed-loop-like run: decaying oscillation, impact bumps, noise around the bands;
// torque a random walk with jumps at the impacts.
Record random_run(std::mt19937& rng, double dt, Eigen::Index N, Eigen::Index n,
               const std::vector<double>& impacts) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> G(0.0, 1.0);
  Record r{dt, SampleMatrix(N, n), SampleMatrix(N, n)};
  for (Eigen::Index j = 0; j < n; ++j) {
    const double c = (U(rng) < 0.2 ? 1e-5 : 0.5) * (U(rng) < 0.5 ? -1 : 1);
    const double decay = 0.1 + 0.5 * U(rng);
    const double w = 2 + 20 * U(rng);
    const double floor_noise = std::pow(10.0, -5 + 2 * U(rng));
    std::vector<double> bumps(impacts.size());
    std::vector<double> bump_decay(impacts.size());
    for (double& p : bumps) p = std::pow(10.0, -3 + 2 * U(rng)) * (U(rng) < 0.5 ? -1 : 1);
    for (double& d : bump_decay) d = 0.02 + 0.1 * U(rng);
    double tau = 10 * G(rng);
    for (Eigen::Index k = 0; k < N; ++k) {
      const double t = static_cast<double>(k) * dt;
      double e = c * std::exp(-t / decay) * std::cos(w * t) + floor_noise * G(rng);
      for (std::size_t i = 0; i < impacts.size(); ++i) {
        if (t >= impacts[i]) e += bumps[i] * std::exp(-(t - impacts[i]) / bump_decay[i]);
      }
      r.e(k, j) = k == 0 ? c : e;
      tau += 0.05 * G(rng);
      r.tau(k, j) = tau + 0.01 * G(rng);
    }
  }
  return r;
}

void expect_close(double streamed, double post_hoc, const char* what) {
  EXPECT_NEAR(streamed, post_hoc, 1e-9 * std::max(1.0, std::abs(post_hoc))) << what;
}

struct StreamResult {
  CostBreakdown final_cost;
  CostBreakdown last_lower;
};

// Feeds r through acc (times t0 + k·dt) checking the lower bound is non-decreasing; returns the
// final cost and the last lower bound, and checks every lower bound against the final cost.
StreamResult stream(const Record& r, CostAccumulator& acc, double t0) {
  const Eigen::Index n = r.e.cols();
  acc.reset(r.e.row(0).transpose(), t0);
  std::vector<CostBreakdown> lows;
  lows.reserve(static_cast<std::size_t>(r.e.rows()));
  for (Eigen::Index k = 0; k < r.e.rows(); ++k) {
    const Eigen::Map<const Eigen::VectorXd> e(r.e.data() + k * n, n);
    const Eigen::Map<const Eigen::VectorXd> tau(r.tau.data() + k * n, n);
    acc.add(t0 + static_cast<double>(k) * r.dt, e, tau);
    lows.push_back(acc.lower_bound());
    if (k > 0) {
      const CostBreakdown& a = lows[lows.size() - 2];
      const CostBreakdown& b = lows.back();
      EXPECT_LE(a.J, b.J);
      EXPECT_LE(a.J_ss, b.J_ss);
      EXPECT_LE(a.J_tv, b.J_tv);
      EXPECT_LE(a.J_os, b.J_os);
      EXPECT_LE(a.J_ts, b.J_ts);
      if (a.J > b.J) break;  // one report is enough
    }
  }
  const CostBreakdown fin = acc.finish();
  for (const CostBreakdown& low : lows) {
    EXPECT_LE(low.J, fin.J);
    EXPECT_LE(low.J_ts, fin.J_ts);
    if (low.J > fin.J) break;
  }
  return {fin, lows.back()};
}

}  // namespace

TEST(Cost, StreamingEqualsPostHocAndLowerBoundIsMonotone) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double dt = 1e-3;
  const Eigen::Index N = 6000, n = 6;
  bool lower_bound_held_back = false;
  for (int trial = 0; trial < 12; ++trial) {
    MetricsSettings s;
    s.t_ss = trial == 0 ? 2.0 : 0.5 + 2.5 * U(rng);  // on and off the grid
    s.settling_fraction = 0.01 + 0.05 * U(rng);
    s.recovery_band_factor = 1.0 + U(rng);
    const int n_impacts = trial % 4;
    double t = 0.0;
    for (int i = 0; i < n_impacts; ++i) {
      t += (i == 0 ? 1.0 : 0.05) + 2.0 * U(rng);
      if (trial == 3 && i == 1) t = s.impact_times.back() + 0.3 * dt;  // two in one tick
      s.impact_times.push_back(trial == 2 ? std::round(t / dt) * dt : t);
    }
    CostWeights w;
    w.w_ss = 100 * U(rng);
    w.w_tv = 0.1 * U(rng);
    w.w_os = U(rng);
    w.w_ts = U(rng);
    const Record r = random_run(rng, dt, N, n, s.impact_times);
    const CostBreakdown post =
        cost_from_metrics(compute_metrics(SignalView(dt, r.e, r.tau), s), w, s, r.T());
    for (double t0 : {0.0, 10.0}) {
      CostAccumulator acc(n, dt, s, w);
      const StreamResult got = stream(r, acc, t0);
      SCOPED_TRACE("trial " + std::to_string(trial) + " t0 " + std::to_string(t0));
      EXPECT_NEAR(acc.elapsed(), r.T(), 1e-9);
      expect_close(got.final_cost.J, post.J, "J");
      expect_close(got.final_cost.J_ss, post.J_ss, "J_ss");
      expect_close(got.final_cost.J_tv, post.J_tv, "J_tv");
      expect_close(got.final_cost.J_os, post.J_os, "J_os");
      expect_close(got.final_cost.J_ts, post.J_ts, "J_ts");
      if (n_impacts == 0) {
        // Without impacts nothing is held back: the final lower bound is the cost.
        EXPECT_EQ(got.last_lower.J_ts, got.final_cost.J_ts);
      }
      if (got.last_lower.J_ts < got.final_cost.J_ts) lower_bound_held_back = true;
    }
  }
  // The held-back branch of the settling bound was exercised by at least one run.
  EXPECT_TRUE(lower_bound_held_back);
}

TEST(Cost, StreamingEqualsPostHocAtFullSize) {
  // 20 s at 1e-4 s, six joints, the paper's impact at 5 s (method.md §4.5).
  std::mt19937 rng(99);
  const double dt = 1e-4;
  const Eigen::Index N = 200000, n = 6;
  MetricsSettings s;
  s.impact_times = {5.0};
  const CostWeights w = unit_weights();
  const Record r = random_run(rng, dt, N, n, s.impact_times);
  const CostBreakdown post =
      cost_from_metrics(compute_metrics(SignalView(dt, r.e, r.tau), s), w, s, r.T());
  CostAccumulator acc(n, dt, s, w);
  acc.reset(r.e.row(0).transpose(), 0.0);
  for (Eigen::Index k = 0; k < N; ++k) {
    acc.add(static_cast<double>(k) * dt, Eigen::Map<const Eigen::VectorXd>(r.e.data() + k * n, n),
            Eigen::Map<const Eigen::VectorXd>(r.tau.data() + k * n, n));
  }
  const CostBreakdown fin = acc.finish();
  expect_close(fin.J, post.J, "J");
  expect_close(fin.J_ss, post.J_ss, "J_ss");
  expect_close(fin.J_ts, post.J_ts, "J_ts");
}

TEST(Cost, UnfinishedRecoveryHidesEarlierExcursions) {
  // e settles onto 0.05 (outside the 0.02 band) before the impact at 1 s, so the settling time
  // is 1 s and the recovery band 0.05. After it: 0.03 (inside the recovery band, outside the
  // settling band), then 0.2 until the next impact at 2 s: the first recovery lasts the whole
  // segment and swallows the 0.03 stretch. Settling time stays 1 s, recovery time 1 s.
  const double dt = 1e-3;
  const Record r = make_run(
      dt, 4000, 1,
      [](double t, Eigen::Index) {
        if (t < 1.0 - 1e-9) return std::max(std::exp(-t / 0.1), 0.05);
        if (t < 1.5 - 1e-9) return 0.03;
        if (t < 2.0 - 1e-9) return 0.2;
        return 0.0;
      },
      zero);
  MetricsSettings s;
  s.impact_times = {1.0, 2.0};
  const auto m = compute_metrics(SignalView(dt, r.e, r.tau), s);
  EXPECT_NEAR(m[0].settling_time, 1.0, 1e-12);
  EXPECT_NEAR(m[0].recovery_time, 1.0, 1e-12);
  const CostWeights w = unit_weights();
  CostAccumulator acc(1, dt, s, w);
  const StreamResult got = stream(r, acc, 0.0);
  EXPECT_NEAR(got.final_cost.J_ts, 1.0, 1e-12);
  expect_close(got.final_cost.J, cost_from_metrics(m, w, s, r.T()).J, "J");
}

TEST(Cost, DegenerateRunsStayFinite) {
  MetricsSettings s;
  s.impact_times = {0.0};
  const CostWeights w = unit_weights();
  for (const Record& r : {make_run(1e-3, 500, 2, zero, zero),  // all zero, shorter than t_ss
                       make_run(1e-3, 3000, 2, [](double t, Eigen::Index) { return std::sin(t); },
                                zero)}) {  // e(0) = 0
    const CostBreakdown post =
        cost_from_metrics(compute_metrics(SignalView(r.dt, r.e, r.tau), s), w, s, r.T());
    CostAccumulator acc(2, r.dt, s, w);
    const StreamResult got = stream(r, acc, 0.0);
    for (double v : {post.J, post.J_ss, post.J_tv, post.J_os, post.J_ts, got.final_cost.J,
                     got.last_lower.J}) {
      EXPECT_TRUE(std::isfinite(v));
    }
    expect_close(got.final_cost.J, post.J, "J");
    EXPECT_EQ(got.final_cost.J_os, 0.0);
  }
  // Before any tick: everything 0.
  CostAccumulator acc(2, 1e-3, s, w);
  acc.reset(Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(acc.finish().J, 0.0);
  EXPECT_EQ(acc.lower_bound().J, 0.0);
  EXPECT_EQ(acc.elapsed(), 0.0);
}

TEST(Cost, ResetStartsAFreshRun) {
  std::mt19937 rng(5);
  MetricsSettings s;
  s.impact_times = {2.5};
  const Record r = random_run(rng, 1e-3, 4000, 3, s.impact_times);
  CostAccumulator acc(3, 1e-3, s, unit_weights());
  const CostBreakdown first = stream(r, acc, 0.0).final_cost;
  const CostBreakdown second = stream(r, acc, 0.0).final_cost;
  EXPECT_EQ(first.J, second.J);
  EXPECT_EQ(first.J_ts, second.J_ts);
}

TEST(Cost, AddDoesNotAllocate) {
  std::mt19937 rng(11);
  MetricsSettings s;
  s.t_ss = 0.5;
  s.impact_times = {1.0, 1.5, 1.52};
  const Eigen::Index n = 6;
  const Record r = random_run(rng, 1e-3, 3000, n, s.impact_times);
  CostAccumulator acc(n, 1e-3, s, unit_weights());
  acc.reset(r.e.row(0).transpose(), 0.0);

  // The counter itself sees an Eigen heap allocation (so this test can fail).
  armtune::test::AllocationCount probe_allocations;
  {
    Eigen::VectorXd probe(1000);
    probe.setZero();
    EXPECT_EQ(probe.sum(), 0.0);
  }
  EXPECT_GT(probe_allocations.stop(), 0);

  armtune::test::AllocationCount allocations;
  double sink = 0.0;
  for (Eigen::Index k = 0; k < r.e.rows(); ++k) {
    acc.add(static_cast<double>(k) * 1e-3, Eigen::Map<const Eigen::VectorXd>(r.e.data() + k * n, n),
            Eigen::Map<const Eigen::VectorXd>(r.tau.data() + k * n, n));
    sink += acc.lower_bound().J;
  }
  sink += acc.finish().J;
  EXPECT_EQ(allocations.stop(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}

