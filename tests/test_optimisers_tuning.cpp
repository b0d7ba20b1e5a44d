// The tuning cost and its use by the optimisers (issue 4): exact early termination (the same
// result with and without it), the same result at any thread count, the parameter-space
// mapping and the [tuning] validation.
#include <gtest/gtest.h>

#include <cmath>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/tuning_config.hpp"
#include "armtune/toolkit/tuning_cost.hpp"
#include "armtune/optimisers/readers/tuning_reader.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"

using namespace armtune;

namespace {

const std::string kPaper = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";

struct TuningSetup {
  Experiment x;
  TuningConfig t;
};

TuningSetup load(const std::vector<std::string>& extra = {}) {
  LoadOptions lo;
  // Unlimited torque: no sampled θ fails, so every run without early termination is complete.
  lo.overrides = {"plant.kind=\"analytic\"", "scenario.horizon=1.0", "metrics.t_ss=0.5",
                  "scenario.practical.saturation=false"};
  lo.overrides.push_back("tuning.aspso.swarm_size=6");
  lo.overrides.push_back("tuning.pso.swarm_size=6");
  for (const auto& e : extra) lo.overrides.push_back(e);
  lo.check_unknown = false;
  TuningSetup s{load_experiment(kPaper, lo), {}};
  s.t = read_tuning(s.x.doc->root().child("tuning"), s.x.nominal.dof());
  s.x.doc->root().mark_used("sweep_boundary");  // analysis reads it, above this module
  s.x.doc->check_unknown();
  s.t.stop.max_evaluations = 24;
  return s;
}

OptimizationResult run(const TuningSetup& s, const std::string& name, std::size_t threads, bool early) {
  OptimizerSettings st = s.t.settings;
  st.aspso.threads = threads;
  st.pso.threads = threads;
  st.aspso.early_termination = early;
  st.pso.early_termination = early;
  TuningCost cost(s.x, s.t.space, threads);
  return make_optimizer(name, st)->minimize(cost, s.t.stop, 7);
}

void expect_same(const OptimizationResult& a, const OptimizationResult& b) {
  ASSERT_EQ(a.log.size(), b.log.size());
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_EQ(a.best_value, b.best_value);
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    EXPECT_EQ(a.log[i].best, b.log[i].best) << i;
    EXPECT_EQ(a.log[i].mean, b.log[i].mean) << i;
    EXPECT_EQ(a.log[i].state, b.log[i].state) << i;
  }
}

}  // namespace

TEST(TuningCost, EarlyTerminationIsExactAndSavesTicks) {
  const TuningSetup s = load();
  for (const std::string name : {"aspso", "pso"}) {
    OptimizerSettings st = s.t.settings;
    TuningCost with(s.x, s.t.space, 1), without(s.x, s.t.space, 1);
    st.aspso.threads = st.pso.threads = 1;
    st.aspso.early_termination = st.pso.early_termination = true;
    const OptimizationResult a = make_optimizer(name, st)->minimize(with, s.t.stop, 7);
    st.aspso.early_termination = st.pso.early_termination = false;
    const OptimizationResult b = make_optimizer(name, st)->minimize(without, s.t.stop, 7);
    expect_same(a, b);
    EXPECT_EQ(without.ticks_simulated(), without.ticks_full());
    EXPECT_LE(with.ticks_simulated(), without.ticks_simulated());
    std::printf("[%s] early termination simulated %.1f %% of the ticks (%ld of %ld runs stopped early)\n",
                name.c_str(), 100.0 * with.ticks_simulated() / with.ticks_full(), with.truncated(), with.evaluations());
  }
}

TEST(TuningCost, SameResultAtOneAndTwoThreads) {
  const TuningSetup s = load();
  expect_same(run(s, "aspso", 1, true), run(s, "aspso", 2, true));
}

TEST(TuningCost, TruncatedValueExceedsBoundAndFullValueIsExact) {
  const TuningSetup s = load();
  TuningCost cost(s.x, s.t.space, 1);
  std::vector<double> x(cost.dimension(), 0.5);
  const Evaluation full = cost.evaluate(x.data(), std::numeric_limits<double>::infinity(), 0);
  EXPECT_FALSE(full.truncated);
  ASSERT_TRUE(std::isfinite(full.value));
  const Evaluation cut = cost.evaluate(x.data(), 0.1 * full.value, 0);
  EXPECT_TRUE(cut.truncated);
  EXPECT_GT(cut.value, 0.1 * full.value);
  EXPECT_LE(cut.value, full.value * (1 + 1e-12));
  const Evaluation loose = cost.evaluate(x.data(), 10 * full.value, 0);
  EXPECT_FALSE(loose.truncated);
  EXPECT_EQ(loose.value, full.value);
  // the detailed run (signals recorded) gives the same J
  EXPECT_EQ(cost.evaluate_detailed(x.data()).J, full.value);
}

TEST(ParameterSpace, MapsLogAndLinearScalesBothWays) {
  ParameterSpace sp(Law::rbf_iitsmc, 6,
                    {{"kp", -1, 2.0, 200.0, true, true, 0.0},
                     {"mu", -1, 0.1, 0.9, false, true, 0.0},
                     {"eta", 5, 10.0, 1000.0, true, true, 0.0},
                     {"delta", -1, 0, 0, false, false, 0.02}});
  ASSERT_EQ(sp.dimension(), 3u);
  const double x[3] = {0.5, 0.25, 1.0};
  const std::vector<double> p = sp.to_physical(x);
  EXPECT_NEAR(p[0], 20.0, 1e-12);  // geometric midpoint of [2, 200]
  EXPECT_NEAR(p[1], 0.3, 1e-15);
  EXPECT_DOUBLE_EQ(p[2], 1000.0);
  const std::vector<double> back = sp.to_normalised(p);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(back[k], x[k], 1e-12);
  EXPECT_EQ(sp.labels(), (std::vector<std::string>{"kp", "mu", "eta6"}));
  ControllerSpec spec = empty_spec(Law::rbf_iitsmc);
  RbfIitsmcParams& rb = std::get<RbfIitsmcParams>(spec.params);
  rb.kp = rb.eta = Eigen::VectorXd::Ones(6);
  sp.apply(x, spec);
  EXPECT_NEAR(rb.kp[3], 20.0, 1e-12);
  EXPECT_DOUBLE_EQ(rb.eta[5], 1000.0);
  EXPECT_DOUBLE_EQ(rb.eta[4], 1.0);
  EXPECT_DOUBLE_EQ(rb.delta, 0.02);
  EXPECT_NEAR(rb.mu, 0.3, 1e-15);
}

TEST(ParameterSpace, RejectsBadEntries) {
  using D = ParameterDef;
  EXPECT_THROW(ParameterSpace(Law::rbf_iitsmc, 6, {D{"mu", -1, 0.1, 1.5, false, true, 0}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace(Law::rbf_iitsmc, 6, {D{"kp", -1, 0.0, 10, true, true, 0}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace(Law::rbf_iitsmc, 6, {D{"K1", -1, 1, 10, false, true, 0}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace(Law::rbf_iitsmc, 6, {D{"mu", 2, 0.1, 0.5, false, true, 0}}), std::invalid_argument);
  EXPECT_THROW(ParameterSpace(Law::rbf_iitsmc, 6, {D{"kp", -1, 5, 5, false, true, 0}}), std::invalid_argument);
}

TEST(TuningConfig, BadValuesNameFileAndKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tuning.aspso.theta_lo=0.5", "tuning.aspso.theta_lo"},
      {"tuning.optimizer=\"simplex\"", "tuning.optimizer"},
      {"tuning.budget=0", "tuning.budget"},
      {"tuning.aspso.bound_handling=\"wrap\"", "tuning.aspso.bound_handling"},
      {"tuning.pso.w_start=1.5", "tuning.pso.w_start"},
      {"tuning.nlopt.local_xtol_rel=-1", "tuning.nlopt.local_xtol_rel"},
      {"tuning.aspso.extra=1", "unknown key"},
  };
  for (const auto& [set, expect] : cases) {
    try {
      load({set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("paper.toml"), std::string::npos) << msg;
      EXPECT_NE(msg.find(expect), std::string::npos) << set << " -> " << msg;
    }
  }
}
