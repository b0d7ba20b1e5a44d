// The lane-batched closed loop (toolkit/lanes, method.md §4) against the scalar ClosedLoop: every
// law with its hand-set parameters, random θ in the paper's tuning bounds, every scenario feature
// (friction with Stribeck, disturbance, impacts, perturbation, sum-of-sines references, initial
// errors, saturation, delay, sensor noise, a control period longer than the plant step, RK4,
// both Oustaloup filters and holds), every way a run stops (divergence, state bounds, the
// ceiling, early termination) and arms of 1–7 links: the same status, reason, ticks and t_stop,
// and J and every cost term within 1e-9 relative.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "arm_fixtures.hpp"
#include "armtune/config/document.hpp"
#include "armtune/toolkit/parameter_space.hpp"
#include "armtune/toolkit/readers/parameter_space_reader.hpp"
#include "lanes_support.hpp"

namespace armtune {
namespace {

using test::expect_agrees;
using test::lane_runs;
using test::load_short;
using test::scalar_run;
using test::scalar_spread;

// Two impacts inside a 0.3 s horizon (a lasting step and a pulse), their pre-impact window fitted.
const std::vector<std::string> kImpacts = {
    "scenario.impact=[{time=0.1, amplitude=[5.0,5.0,2.0,0.2,0.2,0.05], duration=0.0},"
    "{time=0.2, amplitude=[-3.0,2.0,1.0,-0.1,0.1,0.02], duration=0.05}]",
    "metrics.pre_impact_window=0.05"};

// The law's hand-set spec in three lanes against the scalar path.
void expect_law_agrees(const Experiment& x, Law law) {
  SCOPED_TRACE(law_to_string(law));
  const ControllerSpec& spec = x.controllers.at(law);
  const RunResult scalar = scalar_run(x, spec);
  for (const RunResult& r : lane_runs(x, {spec, spec, spec}))
    test::expect_agrees_within_conditioning(x, spec, r, scalar);
}

TEST(LanesAgreement, EveryLawOnThePaperScenarioWithImpacts) {
  const Experiment x = load_short("paper.toml", 0.3, kImpacts);
  for (Law law : all_laws()) expect_law_agrees(x, law);
}

TEST(LanesAgreement, ScenarioFeatures) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"multisine.toml", {}},
      // T_c = 2 plant steps, saturation, a 2-tick delay, sensor noise on q and dq
      {"paper.toml",
       {"scenario.control_period=2e-4", "scenario.practical.saturation=true", "scenario.practical.delay_ticks=2",
        "scenario.practical.noise_q_std=1e-5", "scenario.practical.noise_dq_std=1e-3"}},
      {"paper.toml", {"scenario.practical.delay_ticks=3"}},
      {"paper.toml",
       {"scenario.perturbation.com_offset=[0.01,0,0, 0,0.02,0, 0,0,-0.01, 0.005,0,0, 0,0,0, 0,0,0.002]",
        "scenario.initial_rate_error=[0.1,-0.2,0.05,0,0.3,-0.1]",
        "scenario.initial_error=[0.05,-0.02,0.0,0.01,0.03,-0.04]"}},
      {"paper.toml", {"plant.integrator=\"rk4\""}},
      {"paper.toml",
       {"controllers.rbf-iitsmc.fractional.method=\"oustaloup\"",
        "controllers.rbf-iitsmc.fractional.hold=\"zero_order\""}},
  };
  for (const auto& [file, sets] : cases) {
    std::vector<std::string> all = kImpacts;
    all.insert(all.end(), sets.begin(), sets.end());
    const Experiment x = load_short(file, 0.3, all);
    SCOPED_TRACE(file + (sets.empty() ? "" : " " + sets.front()));
    for (Law law : all_laws()) expect_law_agrees(x, law);
  }
}

// configs/practical.toml (1 kHz control, saturation, delay, noise) is chaotic for the sliding-mode
// laws with their hand-set gains: one ulp of e(0) moves the scalar path's J by up to a few
// percent, so no two implementations that round differently can agree to 1e-9 there (the
// default and the -march=native build of the scalar path do not either). The lanes must stay
// within the scalar path's own 1-ulp spread (10×); the well-conditioned laws still to 1e-9.
TEST(LanesAgreement, ChaoticScenarioWithinTheScalarPathsOwnSpread) {
  const Experiment x = load_short("practical.toml", 0.3);
  double worst = 0.0;
  for (Law law : all_laws()) {
    SCOPED_TRACE(law_to_string(law));
    const ControllerSpec& spec = x.controllers.at(law);
    const double spread = scalar_spread(x, spec);
    worst = std::max(worst, spread);
    const RunResult scalar = scalar_run(x, spec);
    for (const RunResult& r : lane_runs(x, {spec, spec})) {
      EXPECT_EQ(r.status, scalar.status);
      EXPECT_LE(test::rel_diff(r.J, scalar.J), std::max(1e-9, 10.0 * spread)) << "spread " << spread;
    }
  }
  EXPECT_GT(worst, 1e-6) << "the scenario is no longer chaotic: compare at 1e-9 in ScenarioFeatures instead";
}

TEST(LanesAgreement, StribeckFriction) {
  Experiment x = load_short("paper.toml", 0.3, kImpacts);
  x.true_model.friction.stribeck = true;
  for (Law law : {Law::rbf_iitsmc, Law::computed_torque}) expect_law_agrees(x, law);
}

// 24 random θ of the paper's 15-D space (configs/paper.toml [tuning]), three full batches of 8
// lanes, half of them with an early-termination bound below their cost. About a third of such θ
// chatter chaotically (one ulp of e(0) moves the scalar path's J by 1e-5..1e-2): those are held
// to the scalar path's own spread, every other θ to 1e-9.
TEST(LanesAgreement, RandomThetaInThePaperTuningBounds) {
  const Experiment x = load_short("paper.toml", 0.4, kImpacts);
  const ParameterSpace space =
      read_parameter_spaces(x.doc->root().child("tuning"), x.nominal.dof()).at(Law::rbf_iitsmc);
  std::mt19937 gen(2024);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ControllerSpec> specs;
  std::vector<double> bounds;
  std::vector<RunResult> scalar;
  for (int k = 0; k < 24; ++k) {
    std::vector<double> theta(space.dimension());
    for (double& v : theta) v = u(gen);
    ControllerSpec spec = x.controllers.at(Law::rbf_iitsmc);
    space.apply(theta.data(), spec);
    const RunResult full = scalar_run(x, spec);
    const double bound = k % 2 == 0 ? std::numeric_limits<double>::infinity() : 0.6 * full.J;
    specs.push_back(spec);
    bounds.push_back(bound);
    scalar.push_back(k % 2 == 0 ? full : scalar_run(x, spec, bound));
  }
  lanes::LaneOptions options;
  options.lanes = 8;
  const std::vector<RunResult> batched = lane_runs(x, specs, bounds, options);
  int truncated = 0, conditioned = 0;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    SCOPED_TRACE("theta " + std::to_string(k));
    const RunResult& r = batched[k];
    conditioned += test::expect_agrees_within_conditioning(x, specs[k], r, scalar[k], bounds[k]) ? 1 : 0;
    if (r.truncated()) {
      EXPECT_GT(r.J, bounds[k]);
    }
    truncated += batched[k].truncated() ? 1 : 0;
  }
  EXPECT_GE(truncated, 3) << "the bounds should truncate bounded runs";
  EXPECT_GE(conditioned, 12) << "most random θ give well-conditioned loops";
}

// Each way a run ends, provoked on the scalar path and reproduced in lanes (with ordinary lanes
// around it).
TEST(LanesAgreement, EveryWayARunStops) {
  struct Case {
    std::vector<std::string> sets;
    Law law;
    std::string reason_starts;
  };
  // Unbounded torques (saturation off) for the non-finite cases: a clipped torque stays finite.
  const std::string unclipped = "scenario.practical.saturation=false";
  const std::vector<Case> cases = {
      {{"cost.ceiling=0.001"}, Law::rbf_iitsmc, "cost passed the feasibility ceiling"},
      {{"scenario.max_abs_error=0.049"}, Law::itsmc, "|e| of joint"},
      {{"scenario.max_rate_factor=0.2"}, Law::rbf_iitsmc, "|dq| of joint"},
      {{"controllers.rbf-iitsmc.eta=1e308", unclipped}, Law::rbf_iitsmc, "the controller produced a non-finite torque"},
      {{"controllers.computed-torque.kd=1e200", unclipped}, Law::computed_torque, "the plant state became non-finite"},
      {{"cost.w_ss=1e9", "cost.ceiling=1e6"}, Law::computed_torque, "cost passed the feasibility ceiling"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.sets.front());
    const Experiment x = load_short("paper.toml", 0.3, c.sets, law_to_string(c.law));
    const Experiment ordinary = load_short("paper.toml", 0.3, {}, law_to_string(c.law));
    const ControllerSpec& bad = x.controllers.at(c.law);
    const RunResult scalar = scalar_run(x, bad);
    EXPECT_EQ(scalar.reason.rfind(c.reason_starts, 0), 0u) << scalar.reason;
    const std::vector<RunResult> batched = lane_runs(x, {ordinary.controllers.at(c.law), bad, bad});
    expect_agrees(batched[1], scalar);
    expect_agrees(batched[2], scalar);
    expect_agrees(batched[0], scalar_run(x, ordinary.controllers.at(c.law)));
  }
}

std::string exact(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// The rules at the horizon: the final cost passing the ceiling (no check tick's lower bound does),
// and the state reached at T out of bounds (diverged at t = T, with the lower bound's terms):
// with a reference whose speed grows over the run, a rate bound is found by bisection that only
// the state at T passes.
TEST(LanesAgreement, TheHorizonsRules) {
  const std::string rising =
      "scenario.reference.component=[{amplitude=0.5, omega=1.5707963267948966, "
      "phase=-1.5707963267948966}]";
  const auto load = [&](const std::string& set) {
    return load_short("paper.toml", 0.3, {rising, set}, "computed-torque");
  };
  const RunResult full = scalar_run(load("cost.w_ts=1"), load("cost.w_ts=1").selected());
  ASSERT_TRUE(full.ok());
  std::vector<Experiment> cases = {load("cost.ceiling=" + exact(full.J * (1.0 - 1e-7)))};
  double lo = 1e-3, hi = 10.0;  // max_rate_factor: lo stops early, hi never
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    const Experiment x = load("scenario.max_rate_factor=" + exact(mid));
    const RunResult r = scalar_run(x, x.selected());
    if (r.ok()) {
      hi = mid;
    } else if (r.ticks < 3000) {
      lo = mid;
    } else {
      cases.push_back(x);
      break;
    }
  }
  ASSERT_EQ(cases.size(), 2u) << "no rate bound found that only the state at T passes";
  for (const Experiment& x : cases) {
    const RunResult scalar = scalar_run(x, x.selected());
    SCOPED_TRACE(scalar.reason);
    EXPECT_TRUE(scalar.diverged());
    EXPECT_EQ(scalar.ticks, 3000) << "ended at the horizon";
    for (const RunResult& r : lane_runs(x, {x.selected(), x.selected()})) expect_agrees(r, scalar);
  }
}

// A random arm of n links with a scenario of the paper's kind and every law's hand-set gains.
Experiment random_arm_experiment(int n) {
  Experiment x =
      test::on_arm(load_short("paper.toml", 0.2), test::random_arm(n, 100 + static_cast<unsigned>(n)), 1.15, 0.9);
  Impact imp;
  imp.time = 0.1;
  imp.amplitude = Eigen::VectorXd::Constant(n, 1.0);
  x.scenario.loads.disturbance.impacts = {imp};
  x.metrics.impact_times = x.scenario.impact_times();
  x.metrics.pre_impact_window = 0.05;
  return x;
}

TEST(LanesAgreement, ArmsOfOneToSevenLinks) {
  for (int n : {1, 2, 3, 5, 7}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const Experiment x = random_arm_experiment(n);
    for (Law law : all_laws()) expect_law_agrees(x, law);
  }
}

}  // namespace
}  // namespace armtune
