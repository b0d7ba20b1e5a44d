// The sampled-data closed loop (method.md §4, §6.4): diverged runs stop early with a finite penalty and no
// NaN in the record; early termination against a bound is exact (bit-identical when the bound is
// never reached, truncated with lower bound <= J otherwise); the streaming cost equals the cost of
// the recorded metrics; seeded sensor noise; the actuation delay shifts the applied torque by
// exactly k ticks (checked by replaying the controller on the recorded states); saturation; and
// the analytic and ODE plants agree on the default scenario.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/cost_terms.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"
#include "armtune/toolkit/run_record.hpp"

namespace armtune {
namespace {

using Eigen::VectorXd;

std::string config_path(const std::string& name) { return std::string(ARMTUNE_SOURCE_DIR) + "/configs/" + name; }

// configs/<name> with --set overrides. [tuning] belongs to the optimisers module, which a
// toolkit test does not link, so the unknown-key check is left out here (test_toolkit_experiment
// checks it).
Experiment load(const std::string& path, const std::vector<std::string>& sets, const std::string& controller = "") {
  LoadOptions lo;
  lo.overrides = sets;
  lo.controller = controller;
  lo.check_unknown = false;
  return load_experiment(path, lo);
}

// The paper scenario on the analytic plant, short.
std::vector<std::string> short_paper(double horizon, double t_ss) {
  return {"plant.kind=analytic", "scenario.horizon=" + std::to_string(horizon), "metrics.t_ss=" + std::to_string(t_ss)};
}

// Every number in the JSON is finite and nothing is null (result_json writes non-finite as null).
void expect_all_finite(const nlohmann::json& j, const std::string& where) {
  if (j.is_null()) {
    ADD_FAILURE() << where << " is null (a non-finite value)";
  } else if (j.is_number()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << where;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) expect_all_finite(it.value(), where + "." + it.key());
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_all_finite(j[i], where + "[" + std::to_string(i) + "]");
  }
}

void expect_diverged_properly(const RunResult& r, const Experiment& x, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(r.status, RunStatus::diverged);
  EXPECT_TRUE(r.diverged());
  EXPECT_FALSE(r.reason.empty());
  const double T = x.scenario.horizon;
  EXPECT_LT(r.t_stop, T);
  EXPECT_GT(r.t_stop, 0.0);
  EXPECT_NEAR(r.t_stop, r.ticks * x.scenario.control_period, 1e-12);
  ASSERT_TRUE(std::isfinite(r.J));
  EXPECT_NEAR(r.J, x.cost.penalty * (2.0 - r.t_stop / T), 1e-9 * x.cost.penalty);
  EXPECT_GT(r.J, x.cost.ceiling);
  EXPECT_GE(r.J, x.cost.penalty);
  const nlohmann::json j = result_json(r);
  expect_all_finite(j, "result");
  EXPECT_EQ(j.at("status"), "diverged");
  EXPECT_EQ(j.at("reason").get<std::string>(), r.reason);
  EXPECT_DOUBLE_EQ(j.at("cost").at("J").get<double>(), r.J);
}

// ============================================================================ divergence

TEST(ClosedLoopDivergence, HugeGainsStopEarlyWithTheDocumentedPenalty) {
  // Unlimited torque: with saturation the huge gain only chatters at the limits.
  std::vector<std::string> sets = short_paper(1.0, 0.5);
  sets.push_back("scenario.practical.saturation=false");
  const Experiment x = load(config_path("paper.toml"), sets, "itsmc");
  ClosedLoop loop = x.make_loop();
  ControllerSpec spec = x.selected();
  set_parameter(spec, "K", -1, 1e6);  // K T = 100 >> 2: the sampled loop blows up
  RunOptions ro;
  ro.record = true;
  ro.full_rate = true;
  const RunResult r = loop.run(spec, ro);
  std::printf("[diverged, K = 1e6] t_stop = %.4f s, reason: %s, J = %.6g\n", r.t_stop, r.reason.c_str(), r.J);
  expect_diverged_properly(r, x, "huge gains");
  EXPECT_LT(r.t_stop, 0.1);
  EXPECT_EQ(static_cast<long>(r.trace.e_full.rows()), r.ticks);
}

TEST(ClosedLoopDivergence, StateBoundEndsTheRunAtOnceAndEarlierFailuresScoreWorse) {
  Experiment x = load(config_path("paper.toml"), short_paper(1.0, 0.5));
  // e(0) = 0.05 rad: a bound of 1e-3 rad is left on the first tick.
  x.scenario.max_abs_error = 1e-3;
  ClosedLoop tight = x.make_loop();
  RunOptions ro;
  ro.record = true;
  ro.full_rate = true;
  const RunResult r1 = tight.run(x.selected(), ro);
  std::printf("[diverged, max_abs_error 1e-3] t_stop = %.4g s, reason: %s\n", r1.t_stop, r1.reason.c_str());
  expect_diverged_properly(r1, x, "state bound");
  EXPECT_EQ(r1.ticks, 1);
  EXPECT_NE(r1.reason.find("|e|"), std::string::npos) << r1.reason;

  // A feasibility ceiling that the cost of an ordinary run passes only after a while.
  Experiment y = load(config_path("paper.toml"), short_paper(1.0, 0.5));
  y.cost.ceiling = 1e-2;
  ClosedLoop cheap = y.make_loop();
  const RunResult r2 = cheap.run(y.selected(), ro);
  std::printf("[diverged, ceiling 1e-2] t_stop = %.4g s, reason: %s\n", r2.t_stop, r2.reason.c_str());
  expect_diverged_properly(r2, y, "ceiling");
  EXPECT_NE(r2.reason.find("ceiling"), std::string::npos) << r2.reason;
  EXPECT_GT(r2.t_stop, r1.t_stop);
  EXPECT_GT(r1.J, r2.J);  // the earlier failure ranks worse
}

// ============================================================================ early termination

TEST(ClosedLoopBound, LooseBoundIsBitIdenticalAndTightBoundTruncates) {
  const Experiment x = load(config_path("paper.toml"), short_paper(1.0, 0.5));
  ClosedLoop loop = x.make_loop();
  RunOptions ro;
  ro.record = true;
  ro.full_rate = true;
  const RunResult full = loop.run(x.selected(), ro);
  ASSERT_EQ(full.status, RunStatus::ok) << full.reason;
  ASSERT_GT(full.J, 0.0);

  RunOptions loose = ro;
  loose.bound = 1.5 * full.J + 1.0;
  const RunResult same = loop.run(x.selected(), loose);
  EXPECT_EQ(same.status, RunStatus::ok);
  EXPECT_EQ(same.ticks, full.ticks);
  EXPECT_EQ(same.J, full.J);
  EXPECT_EQ(same.cost.J_ss, full.cost.J_ss);
  EXPECT_EQ(same.cost.J_tv, full.cost.J_tv);
  EXPECT_EQ(same.cost.J_os, full.cost.J_os);
  EXPECT_EQ(same.cost.J_ts, full.cost.J_ts);
  EXPECT_TRUE(same.trace.e_full == full.trace.e_full);
  EXPECT_TRUE(same.trace.tau_full == full.trace.tau_full);
  EXPECT_EQ(result_json(same).dump(), result_json(full).dump());

  // Without recording (the tuning path) the cost is the same too.
  RunOptions bare;
  bare.bound = loose.bound;
  const RunResult unrecorded = loop.run(x.selected(), bare);
  EXPECT_EQ(unrecorded.J, full.J);

  for (const double fraction : {0.3, 0.7}) {
    RunOptions tight;
    tight.bound = fraction * full.J;
    const RunResult t = loop.run(x.selected(), tight);
    std::printf("[bound %.2f J] status %s at t = %.4f s, J_lower = %.6g (full J = %.6g)\n", fraction,
                run_status_to_string(t.status), t.t_stop, t.J, full.J);
    EXPECT_EQ(t.status, RunStatus::truncated);
    EXPECT_TRUE(t.truncated());
    EXPECT_GT(t.J, tight.bound);
    EXPECT_LE(t.J, full.J);
    EXPECT_LT(t.t_stop, x.scenario.horizon);
    EXPECT_LE(t.cost.J_ss, full.cost.J_ss);
    EXPECT_LE(t.cost.J_tv, full.cost.J_tv);
    expect_all_finite(result_json(t), "truncated result");
  }
}

// ============================================================================ streaming J

TEST(ClosedLoopCost, StreamingCostEqualsTheCostOfTheRecordedMetrics) {
  // An impact inside the horizon, so the recovery and settling logic takes part.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("armtune_ctl_closed_loop_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cfg = (dir / "impact.toml").string();
  {
    std::ofstream f(cfg);
    // `arm` is resolved against the directory of the file given, not of its base: name it in full.
    f << "base = \"" << config_path("paper.toml") << "\"\n"
      << "arm = \"" << config_path("arms/ur3.toml") << "\"\n"
      << "[[scenario.impact]]\ntime = 0.8\namplitude = [5.0, 5.0, 2.0, 0.2, 0.2, 0.05]\nduration = 0.0\n";
  }
  for (const std::string law : {"rbf-iitsmc", "itsmc", "st-itsmc", "computed-torque"}) {
    SCOPED_TRACE(law);
    const Experiment x = load(cfg, short_paper(1.6, 0.5), law);
    ASSERT_EQ(x.metrics.impact_times.size(), 1u);
    ClosedLoop loop = x.make_loop();
    RunOptions ro;
    ro.record = true;
    ro.full_rate = true;
    const RunResult r = loop.run(x.selected(), ro);
    ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
    ASSERT_EQ(r.metrics.size(), 6u);
    const CostBreakdown post = cost_from_metrics(r.metrics, x.cost.weights, x.metrics, r.t_stop);
    std::printf("[%s] streaming J = %.12g, from metrics J = %.12g (J_ss %.4g J_tv %.4g J_os %.4g J_ts %.4g)\n",
                law.c_str(), r.J, post.J, post.J_ss, post.J_tv, post.J_os, post.J_ts);
    EXPECT_NEAR(r.J, post.J, 1e-9 * std::abs(post.J));
    EXPECT_NEAR(r.cost.J_ss, post.J_ss, 1e-9 * std::abs(post.J_ss) + 1e-15);
    EXPECT_NEAR(r.cost.J_tv, post.J_tv, 1e-9 * std::abs(post.J_tv) + 1e-15);
    EXPECT_NEAR(r.cost.J_os, post.J_os, 1e-9 * std::abs(post.J_os) + 1e-15);
    EXPECT_NEAR(r.cost.J_ts, post.J_ts, 1e-9 * std::abs(post.J_ts) + 1e-15);
    // The impact shows in the metrics.
    EXPECT_GT(r.metrics[0].impact_peak, 0.0);
    EXPECT_DOUBLE_EQ(r.t_stop, 1.6);
  }
  std::filesystem::remove_all(dir);
}

// ============================================================================ sensor noise

TEST(ClosedLoopNoise, SameSeedSameRunDifferentSeedDifferentRun) {
  const std::vector<std::string> noisy = {"plant.kind=analytic", "scenario.horizon=0.5", "metrics.t_ss=0.2",
                                          "scenario.practical.noise_q_std=1e-5",
                                          "scenario.practical.noise_dq_std=1e-3"};
  auto with_seed = [&](int seed) {
    std::vector<std::string> s = noisy;
    s.push_back("seed=" + std::to_string(seed));
    return s;
  };
  const Experiment a = load(config_path("paper.toml"), with_seed(1));
  const Experiment b = load(config_path("paper.toml"), with_seed(1));
  const Experiment c = load(config_path("paper.toml"), with_seed(2));
  RunOptions ro;
  ro.record = true;
  ro.full_rate = true;
  ClosedLoop la = a.make_loop(), lb = b.make_loop(), lc = c.make_loop();
  const RunResult ra = la.run(a.selected(), ro);
  const RunResult ra2 = la.run(a.selected(), ro);  // the same loop object again
  const RunResult rb = lb.run(b.selected(), ro);
  const RunResult rc = lc.run(c.selected(), ro);
  ASSERT_EQ(ra.status, RunStatus::ok) << ra.reason;
  EXPECT_TRUE(ra.trace.tau_full == rb.trace.tau_full);
  EXPECT_TRUE(ra.trace.e_full == rb.trace.e_full);
  EXPECT_TRUE(ra.trace.tau_full == ra2.trace.tau_full);
  EXPECT_EQ(ra.J, rb.J);
  EXPECT_EQ(ra.J, ra2.J);
  EXPECT_FALSE(ra.trace.tau_full == rc.trace.tau_full);
  EXPECT_NE(ra.J, rc.J);
  // And the noise is there at all: the noise-free run differs.
  const Experiment clean =
      load(config_path("paper.toml"), {"plant.kind=analytic", "scenario.horizon=0.5", "metrics.t_ss=0.2"});
  ClosedLoop lq = clean.make_loop();
  const RunResult rq = lq.run(clean.selected(), ro);
  EXPECT_FALSE(rq.trace.tau_full == ra.trace.tau_full);
  // Noise of 1e-3 rad/s on a rate gain of the order of M0 (K + eta/Phi) makes the torque rougher.
  EXPECT_GT(ra.cost.J_tv, rq.cost.J_tv);
}

// ============================================================================ delay

// The loop with delay k must apply at tick j the torque the controller commanded at tick j − k
// (zero before). Replaying a fresh controller on the recorded measured states gives the
// commanded sequence, so the check is exact.
TEST(ClosedLoopDelay, AppliedTorqueIsTheCommandedOneKTicksLater) {
  for (const int k : {0, 1, 3}) {
    SCOPED_TRACE("delay_ticks = " + std::to_string(k));
    // a control period of 2 plant steps, as a slower controller would have
    const Experiment x =
        load(config_path("paper.toml"),
             {"plant.kind=analytic", "scenario.horizon=0.2", "metrics.t_ss=0.1", "scenario.control_period=2e-4",
              "scenario.practical.saturation=false", "scenario.practical.delay_ticks=" + std::to_string(k)});
    ASSERT_EQ(x.scenario.practical.delay_ticks, k);
    ClosedLoop loop = x.make_loop();
    RunOptions ro;
    ro.record = true;
    ro.full_rate = true;
    ro.decimation = 1;
    const RunResult r = loop.run(x.selected(), ro);
    ASSERT_EQ(r.status, RunStatus::ok) << r.reason;
    const double Tc = x.scenario.control_period;
    const Eigen::Index ticks = r.trace.rows;
    ASSERT_EQ(ticks, 1000);
    auto c = make_controller(x.selected(), x.nominal, Tc);
    c->reset();
    const int n = x.nominal.dof();
    VectorXd q(n), dq(n), qd(n), dqd(n), ddqd(n), cmd(n);
    std::vector<VectorXd> commanded;
    for (Eigen::Index j = 0; j < ticks; ++j) {
      const double t = static_cast<double>(j) * Tc;
      ASSERT_DOUBLE_EQ(r.trace.t[static_cast<std::size_t>(j)], t);
      x.scenario.reference.evaluate(t, qd, dqd, ddqd);
      q = r.trace.q.row(j).transpose();
      dq = r.trace.dq.row(j).transpose();
      c->compute(t, q, dq, qd, dqd, ddqd, cmd);
      commanded.push_back(cmd);
    }
    long mismatches = 0;
    for (Eigen::Index j = 0; j < ticks; ++j) {
      const VectorXd applied = r.trace.tau.row(j).transpose();
      const VectorXd expected = j < k ? VectorXd::Zero(n) : commanded[static_cast<std::size_t>(j - k)];
      if (!(applied == expected)) ++mismatches;
    }
    EXPECT_EQ(mismatches, 0);
    if (k > 0) {
      // and the delay changed something: the applied torque is not the undelayed command
      long same = 0;
      for (Eigen::Index j = k; j < ticks; ++j)
        if (r.trace.tau.row(j).transpose() == commanded[static_cast<std::size_t>(j)]) ++same;
      EXPECT_LT(same, ticks / 10);
    }
  }
}

// ============================================================================ saturation

TEST(ClosedLoopSaturation, ClipsAtTheEffortLimits) {
  // A stiff computed-torque loop from a 0.2 rad initial error asks for more than the limits.
  const std::vector<std::string> sets = {"plant.kind=analytic",
                                         "scenario.horizon=1.0",
                                         "metrics.t_ss=0.5",
                                         "scenario.initial_error=0.2",
                                         "controllers.computed-torque.kp=2500.0",
                                         "controllers.computed-torque.kd=100.0"};
  std::vector<std::string> on = sets, off = sets;
  on.push_back("scenario.practical.saturation=true");
  off.push_back("scenario.practical.saturation=false");
  const Experiment xs = load(config_path("paper.toml"), on, "computed-torque");
  const Experiment xf = load(config_path("paper.toml"), off, "computed-torque");
  RunOptions ro;
  ro.record = true;
  ro.full_rate = true;
  ClosedLoop ls = xs.make_loop(), lf = xf.make_loop();
  const RunResult rs = ls.run(xs.selected(), ro);
  const RunResult rf = lf.run(xf.selected(), ro);
  const VectorXd& limit = xs.true_model.effort_limit;
  const int n = xs.nominal.dof();
  // Without saturation the demand passes the limit (or the test below could not fail).
  bool over = false;
  for (int i = 0; i < n; ++i) over = over || rf.metrics[static_cast<std::size_t>(i)].max_abs_tau > limit[i];
  ASSERT_TRUE(over);
  ASSERT_FALSE(rs.metrics.empty());
  double sat_time = 0.0;
  long at_limit = 0;
  for (Eigen::Index k = 0; k < rs.trace.tau_full.rows(); ++k)
    for (int i = 0; i < n; ++i) {
      const double a = std::abs(rs.trace.tau_full(k, i));
      EXPECT_LE(a, limit[i]);
      if (a == limit[i]) ++at_limit;
    }
  for (int i = 0; i < n; ++i) {
    EXPECT_LE(rs.metrics[static_cast<std::size_t>(i)].max_abs_tau, limit[i]);
    sat_time = std::max(sat_time, rs.metrics[static_cast<std::size_t>(i)].saturated_time);
  }
  std::printf("[saturation] status %s, max saturated_time = %.4f s, %ld samples at the limit\n",
              run_status_to_string(rs.status), sat_time, at_limit);
  EXPECT_GT(sat_time, 0.0);
  EXPECT_GT(at_limit, 0);
  EXPECT_EQ(rs.status, RunStatus::ok) << rs.reason;
}

// Every shipped scenario saturates at the effort limits (method.md §4.2): no law's applied torque
// ever passes them, and the record's max_tau_ratio is max |τ| / limit, at most 1 here and above 1
// for the same run without limits (paper-unlimited.toml), so the check can fail.
TEST(ClosedLoopSaturation, EveryLawOnTheShippedScenarioStaysWithinTheLimits) {
  RunOptions ro;
  ro.record = true;
  ro.full_rate = true;
  for (const std::string& law : law_names()) {
    SCOPED_TRACE(law);
    const Experiment x = load(config_path("paper.toml"), short_paper(0.3, 0.1), law);
    ASSERT_TRUE(x.scenario.practical.saturation);
    ClosedLoop loop = x.make_loop();
    const RunResult r = loop.run(x.selected(), ro);
    const VectorXd& limit = x.true_model.effort_limit;
    for (Eigen::Index k = 0; k < r.trace.tau_full.rows(); ++k)
      for (Eigen::Index i = 0; i < limit.size(); ++i) ASSERT_LE(std::abs(r.trace.tau_full(k, i)), limit[i]);
    for (std::size_t i = 0; i < r.metrics.size(); ++i) {
      EXPECT_LE(r.metrics[i].max_tau_ratio, 1.0);
      EXPECT_DOUBLE_EQ(r.metrics[i].max_tau_ratio, r.metrics[i].max_abs_tau / limit[static_cast<Eigen::Index>(i)]);
    }
  }
  const Experiment u = load(config_path("paper-unlimited.toml"), short_paper(0.3, 0.1), "rbf-iitsmc");
  ASSERT_FALSE(u.scenario.practical.saturation);
  ClosedLoop loop = u.make_loop();
  const RunResult r = loop.run(u.selected(), ro);
  double worst = 0.0;
  for (const JointMetrics& m : r.metrics) worst = std::max(worst, m.max_tau_ratio);
  std::printf("[unlimited] hand-set rbf-iitsmc commands up to %.2f x the effort limit\n", worst);
  EXPECT_GT(worst, 1.0);
}

// ============================================================================ two plants

TEST(ClosedLoopPlants, AnalyticAndOdeAgreeOnTheDefaultScenario) {
  const std::vector<std::string> sets = {"scenario.horizon=1.0", "metrics.t_ss=0.5"};
  LoadOptions la, lo;
  la.overrides = lo.overrides = sets;
  la.check_unknown = lo.check_unknown = false;
  la.plant = "analytic";
  lo.plant = "ode";
  const Experiment xa = load_experiment(config_path("default.toml"), la);
  const Experiment xo = load_experiment(config_path("default.toml"), lo);
  ASSERT_EQ(xa.plant.kind, PlantKind::analytic);
  ASSERT_EQ(xo.plant.kind, PlantKind::ode);
  RunOptions ro;
  ro.record = true;
  ro.full_rate = true;
  ClosedLoop a = xa.make_loop(), o = xo.make_loop();
  const RunResult ra = a.run(xa.selected(), ro);
  const RunResult rode = o.run(xo.selected(), ro);
  ASSERT_EQ(ra.status, RunStatus::ok) << ra.reason;
  ASSERT_EQ(rode.status, RunStatus::ok) << rode.reason;
  ASSERT_EQ(ra.trace.e_full.rows(), rode.trace.e_full.rows());
  const double diff = (ra.trace.e_full - rode.trace.e_full).cwiseAbs().maxCoeff();
  const double emax = ra.trace.e_full.cwiseAbs().maxCoeff();
  std::printf("[plants] max |e_analytic - e_ode| = %.3e rad over 1 s (max |e| = %.3e)\n", diff, emax);
  // ODE's stepper is first order (NOTES: 2.7e-4 rad over 2 s in open-loop-like tracking); the
  // closed loop pulls both towards the reference.
  EXPECT_LT(diff, 1e-3);  // measured 9e-5
  EXPECT_LT(diff, 0.1 * emax);
}

}  // namespace
}  // namespace armtune
