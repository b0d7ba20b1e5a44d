// Ensemble costs (method.md §6.6): J(θ) is the mean or the max of the members' J, computed from
// independent single-member costs here (so the test does not trust the ensemble's own sums);
// early termination with either aggregate never prunes a θ whose aggregate is within the bound;
// the member runs of evaluate_members reproduce the evaluation bit for bit; a swarm gives the
// same result with and without early termination.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/readers/tuning_reader.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"
#include "armtune/toolkit/tuning_cost.hpp"

using namespace armtune;

namespace {

const std::string kPaper = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";
constexpr double kInf = std::numeric_limits<double>::infinity();

Experiment member(const std::vector<std::string>& extra) {
  LoadOptions lo;
  lo.overrides = {"plant.kind=\"analytic\"", "scenario.horizon=0.6", "metrics.t_ss=0.3"};
  for (const auto& e : extra) lo.overrides.push_back(e);
  lo.check_unknown = false;
  return load_experiment(kPaper, lo);
}

struct Ensemble {
  std::vector<Experiment> members;
  TuningConfig t;
  std::vector<const Experiment*> pointers() const {
    std::vector<const Experiment*> p;
    for (const Experiment& m : members) p.push_back(&m);
    return p;
  }
};

// Three members: the training scenario, a heavier arm with its disturbance phase shifted, and a
// faster impact. The [tuning] table is the paper's (the 15-D θ).
Ensemble setup() {
  Ensemble s;
  s.members.push_back(member({}));
  s.members.push_back(member({"scenario.perturbation.mass_factor=1.4", "scenario.perturbation.inertia_factor=1.4",
                              "scenario.disturbance.phase=1.0"}));
  s.members.push_back(member({"scenario.impact[0].time=0.4"}));
  s.t = read_tuning(s.members.front().doc->root().child("tuning"), 6);
  return s;
}

std::vector<std::vector<double>> random_points(std::size_t count, std::size_t dim, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::vector<double>> pts(count, std::vector<double>(dim));
  for (auto& p : pts)
    for (double& v : p) v = u(rng);
  return pts;
}

}  // namespace

TEST(EnsembleCost, AggregatesAreTheMeanAndMaxOfIndependentMemberCosts) {
  const Ensemble s = setup();
  for (EnsembleAggregate agg : {EnsembleAggregate::mean, EnsembleAggregate::max}) {
    SCOPED_TRACE(aggregate_to_string(agg));
    TuningCost ensemble(s.members.front(), s.pointers(), agg, s.t.space, 1);
    EXPECT_EQ(ensemble.members(), 3u);
    for (const auto& x : random_points(3, ensemble.dimension(), 5)) {
      std::vector<double> costs;
      for (const Experiment& m : s.members) {
        TuningCost single(m, s.t.space, 1);
        costs.push_back(single.evaluate(x.data(), kInf, 0).value);
      }
      const double expected = agg == EnsembleAggregate::mean ? (costs[0] + costs[1] + costs[2]) / 3.0
                                                             : std::max({costs[0], costs[1], costs[2]});
      const Evaluation e = ensemble.evaluate(x.data(), kInf, 0);
      EXPECT_FALSE(e.truncated);
      EXPECT_EQ(e.value, expected);
      EXPECT_NE(costs[0], costs[1]);  // the members are different problems
      // The recorded member runs reproduce it to the last bit.
      std::vector<double> again;
      for (const RunResult& r : ensemble.evaluate_members(x.data())) again.push_back(r.J);
      EXPECT_EQ(again, costs);
      EXPECT_EQ(aggregate_costs(again, agg), e.value);
    }
  }
}

TEST(EnsembleCost, EarlyTerminationNeverPrunesAWinner) {
  const Ensemble s = setup();
  for (EnsembleAggregate agg : {EnsembleAggregate::mean, EnsembleAggregate::max}) {
    SCOPED_TRACE(aggregate_to_string(agg));
    TuningCost cost(s.members.front(), s.pointers(), agg, s.t.space, 1);
    long pruned = 0, kept = 0;
    for (const auto& x : random_points(6, cost.dimension(), 9)) {
      const double full = cost.evaluate(x.data(), kInf, 0).value;
      // Bounds on both sides of the full value, and the full value itself.
      for (double f : {0.3, 0.9, 0.999, 1.0, 1.001, 2.0}) {
        const double bound = f * full;
        const Evaluation e = cost.evaluate(x.data(), bound, 0);
        if (e.truncated) {
          ++pruned;
          EXPECT_GT(full, bound) << "pruned a point whose aggregate is within the bound";
          EXPECT_GT(e.value, bound);
          EXPECT_LE(e.value, full);  // a lower bound of the true aggregate
        } else {
          ++kept;
          EXPECT_EQ(e.value, full);
        }
      }
    }
    std::printf("[%s] %ld of %ld evaluations stopped early\n", aggregate_to_string(agg), pruned, pruned + kept);
    EXPECT_GT(pruned, 0);  // the bound does work
    EXPECT_GT(kept, 0);
  }
}

TEST(EnsembleCost, SwarmResultIsTheSameWithAndWithoutEarlyTermination) {
  Ensemble s = setup();
  s.t.stop.max_evaluations = 18;
  for (const char* name : {"aspso", "pso"}) {
    SCOPED_TRACE(name);
    OptimizerSettings st = s.t.settings;
    st.aspso.swarm_size = st.pso.swarm_size = 6;
    st.aspso.threads = st.pso.threads = 1;
    TuningCost with(s.members.front(), s.pointers(), EnsembleAggregate::mean, s.t.space, 1);
    TuningCost without(s.members.front(), s.pointers(), EnsembleAggregate::mean, s.t.space, 1);
    st.aspso.early_termination = st.pso.early_termination = true;
    const OptimizationResult a = make_optimizer(name, st)->minimize(with, s.t.stop, 3);
    st.aspso.early_termination = st.pso.early_termination = false;
    const OptimizationResult b = make_optimizer(name, st)->minimize(without, s.t.stop, 3);
    EXPECT_EQ(a.best_x, b.best_x);
    EXPECT_EQ(a.best_value, b.best_value);
    ASSERT_EQ(a.log.size(), b.log.size());
    for (std::size_t i = 0; i < a.log.size(); ++i) EXPECT_EQ(a.log[i].mean, b.log[i].mean) << i;
    EXPECT_LE(with.ticks_simulated(), without.ticks_simulated());
  }
}

TEST(EnsembleCost, AggregateNamesAndBadMembers) {
  EnsembleAggregate a = EnsembleAggregate::mean;
  EXPECT_TRUE(string_to_aggregate("max", &a));
  EXPECT_EQ(a, EnsembleAggregate::max);
  EXPECT_FALSE(string_to_aggregate("median", &a));
  EXPECT_EQ(aggregate_names(), (std::vector<std::string>{"mean", "max"}));
  EXPECT_THROW(aggregate_costs({}, EnsembleAggregate::mean), std::invalid_argument);
  const Ensemble s = setup();
  EXPECT_THROW(TuningCost(s.members.front(), {}, EnsembleAggregate::mean, s.t.space, 1), std::invalid_argument);
}
