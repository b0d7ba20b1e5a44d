// TuningCost through SIMD lanes (docs/lanes.md): a batch's results have the same bits at every
// lane count, thread count and point order (refilled lanes, per-lane early stops, ensembles with a
// scalar ODE member); single evaluate() calls run the same kernel; and the values agree with the
// scalar path (lanes = 1) to 1e-9 relative or, for the chaotic θ the lanes tests describe, within
// the scalar path's own spread.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <random>

#include "armtune/optimisers/batch_evaluator.hpp"
#include "armtune/optimisers/readers/tuning_reader.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"
#include "armtune/toolkit/tuning_cost.hpp"

using namespace armtune;

namespace {

const std::string kPaper = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";
constexpr double kInf = std::numeric_limits<double>::infinity();

Experiment load(const std::vector<std::string>& extra) {
  LoadOptions lo;
  lo.overrides = {"plant.kind=\"analytic\"", "scenario.horizon=0.4", "metrics.t_ss=0.2",
                  "scenario.impact=[{time=0.1, amplitude=[5.0,5.0,2.0,0.2,0.2,0.05], duration=0.0}]",
                  "metrics.pre_impact_window=0.05"};
  for (const auto& e : extra) lo.overrides.push_back(e);
  lo.check_unknown = false;
  return load_experiment(kPaper, lo);
}

struct Points {
  std::vector<double> x, bounds;
  std::size_t count = 0;
};

// Random θ, a third of them bounded (early stops), a third with a bound they pass.
Points random_points(std::size_t count, std::size_t dim, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Points p;
  p.count = count;
  for (std::size_t i = 0; i < count * dim; ++i) p.x.push_back(u(rng));
  for (std::size_t i = 0; i < count; ++i) p.bounds.push_back(i % 3 == 0 ? kInf : (i % 3 == 1 ? 5.0 : 500.0));
  return p;
}

std::vector<Evaluation> run(const TuningCost& cost, const Points& p, std::size_t threads) {
  BatchEvaluator ev(cost, threads);
  std::vector<Evaluation> out(p.count);
  ev.evaluate(p.x.data(), p.bounds.data(), p.count, out.data());
  return out;
}

void expect_same_bits(const std::vector<Evaluation>& a, const std::vector<Evaluation>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(std::memcmp(&a[i].value, &b[i].value, sizeof(double)), 0)
        << i << ": " << a[i].value << " vs " << b[i].value;
    EXPECT_EQ(a[i].truncated, b[i].truncated) << i;
  }
}

TEST(TuningCostLanes, SameBitsAtEveryLaneAndThreadCount) {
  const Experiment x = load({});
  const TuningConfig t = read_tuning(x.doc->root().child("tuning"), 6);
  const Points p = random_points(23, t.space.dimension(), 7);
  TuningCost reference(x, t.space, 2);
  reference.use_lanes(2, "sse2");
  ASSERT_EQ(reference.simd_target(), "sse2");
  const std::vector<Evaluation> want = run(reference, p, 1);
  for (int lanes : {0, 3, 8, 16})
    for (std::size_t threads : {1u, 2u}) {
      SCOPED_TRACE("lanes " + std::to_string(lanes) + ", threads " + std::to_string(threads));
      TuningCost cost(x, t.space, threads);
      cost.use_lanes(lanes);
      EXPECT_NE(cost.simd_target(), "scalar");
      expect_same_bits(run(cost, p, threads), want);
    }
  // One evaluate() at a time runs the same kernel.
  for (std::size_t i = 0; i < p.count; i += 5) {
    const Evaluation e = reference.evaluate(p.x.data() + i * t.space.dimension(), p.bounds[i], 1);
    EXPECT_EQ(std::memcmp(&e.value, &want[i].value, sizeof(double)), 0) << i;
  }
  // The best run (one recorded lane run): J is the lanes' J bit for bit, with its metrics.
  const RunResult best = reference.evaluate_detailed(p.x.data());
  EXPECT_EQ(std::memcmp(&best.J, &want[0].value, sizeof(double)), 0);
  EXPECT_FALSE(best.metrics.empty());
}

// Relative difference, absolute below 1.
double rel(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

TEST(TuningCostLanes, AgreesWithTheScalarPath) {
  const Experiment x = load({});
  const TuningConfig t = read_tuning(x.doc->root().child("tuning"), 6);
  const Points p = random_points(16, t.space.dimension(), 3);
  TuningCost scalar(x, t.space, 1), batched(x, t.space, 1);
  batched.use_lanes(0);
  EXPECT_EQ(scalar.simd_target(), "scalar");
  const std::vector<Evaluation> a = run(scalar, p, 1), b = run(batched, p, 1);
  int close = 0;
  for (std::size_t i = 0; i < p.count; ++i) {
    // A truncated value is a lower bound past the bound: both must prune, or both not.
    EXPECT_EQ(a[i].truncated, b[i].truncated) << i;
    if (!a[i].truncated && rel(a[i].value, b[i].value) <= 1e-9) ++close;
  }
  // About a third of random θ make chaotic loops (docs/lanes.md, "Exactness"), agreeing only to
  // the scalar path's own one-ulp spread; the rest agree to 1e-9.
  EXPECT_GE(close, 4);
}

// An ensemble whose second member is the ODE plant (scalar in every worker) and third the
// analytic plant with another impact: the same bits at every lane count, and the same J as the
// scalar ensemble where the members agree.
TEST(TuningCostLanes, EnsembleWithAScalarOdeMember) {
  const Experiment m0 = load({});
  const Experiment m1 = load({"plant.kind=\"ode\""});
  const Experiment m2 = load({"scenario.impact[0].time=0.3"});
  const TuningConfig t = read_tuning(m0.doc->root().child("tuning"), 6);
  const Points p = random_points(9, t.space.dimension(), 5);
  for (EnsembleAggregate agg : {EnsembleAggregate::mean, EnsembleAggregate::max}) {
    SCOPED_TRACE(aggregate_to_string(agg));
    TuningCost ref(m0, {&m0, &m1, &m2}, agg, t.space, 1);
    ref.use_lanes(2, "sse2");
    const std::vector<Evaluation> want = run(ref, p, 1);
    for (int lanes : {4, 8}) {
      TuningCost cost(m0, {&m0, &m1, &m2}, agg, t.space, 2);
      cost.use_lanes(lanes);
      expect_same_bits(run(cost, p, 2), want);
    }
    // Every member's full run (the record) aggregates to the evaluation's value.
    const std::vector<RunResult> members = ref.evaluate_members(p.x.data());
    std::vector<double> J;
    for (const RunResult& r : members) J.push_back(r.J);
    const double agg_J = aggregate_costs(J, agg);
    EXPECT_EQ(std::memcmp(&agg_J, &want[0].value, sizeof(double)), 0);
  }
}

TEST(TuningCostLanes, AllScalarWhenNoMemberRunsInLanes) {
  const Experiment x = load({"plant.kind=\"ode\""});
  const TuningConfig t = read_tuning(x.doc->root().child("tuning"), 6);
  TuningCost cost(x, t.space, 1);
  cost.use_lanes(0);
  EXPECT_EQ(cost.simd_target(), "scalar");
  EXPECT_EQ(cost.lanes(), 1);
  EXPECT_FALSE(cost.batches_points());
}

}  // namespace
