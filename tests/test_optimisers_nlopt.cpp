// NLopt adapters (method.md §7.5): every algorithm runs on [0,1]^D within the budget, tracks its best
// point itself, is reproducible per seed, and an exception in the objective stops the run at
// once, keeps the best point so far and propagates unchanged.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "armtune/optimisers/nlopt_optimizer.hpp"
#include "optimisers_test_functions.hpp"

namespace armtune {
namespace {

using testing::MappedFunction;
using testing::TestFunction;

const std::vector<std::string> kAlgorithms = {"GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "GN_ESCH",
                                              "GN_MLSL_LDS"};

// Remembers every value it returned, to check the adapter's own best tracking.
class RecordingObjective : public Objective {
 public:
  explicit RecordingObjective(const Objective& inner, std::size_t throw_at = 0)
      : inner_(inner), throw_at_(throw_at) {}
  std::size_t dimension() const override { return inner_.dimension(); }
  Evaluation evaluate(const double* x, double bound, std::size_t worker) const override {
    EXPECT_EQ(bound, std::numeric_limits<double>::infinity()) << "NLopt runs are exact";
    EXPECT_EQ(worker, 0u);
    if (throw_at_ > 0 && values_.size() + 1 == throw_at_) {
      ++thrown_;
      throw std::domain_error("simulated divergence");
    }
    EXPECT_EQ(thrown_, 0u) << "called again after throwing";
    const Evaluation e = inner_.evaluate(x, bound, worker);
    values_.push_back(e.value);
    return e;
  }
  const std::vector<double>& values() const { return values_; }

 private:
  const Objective& inner_;
  std::size_t throw_at_;
  mutable std::vector<double> values_;
  mutable std::size_t thrown_ = 0;
};

double min_of(const std::vector<double>& v) {
  double m = std::numeric_limits<double>::infinity();
  for (double x : v) m = std::min(m, x);
  return m;
}

TEST(NloptAdapter, EveryAlgorithmRunsWithinBudget) {
  for (const std::string& algo : kAlgorithms) {
    for (std::size_t budget : {600u, 1000u}) {
      MappedFunction sphere(TestFunction::sphere, 15, 1, 1.5);
      RecordingObjective f(sphere);
      NloptSettings s;
      NloptOptimizer opt(algo, s);
      EXPECT_EQ(opt.name(), "nlopt:" + algo);
      StopCriteria stop;
      stop.max_evaluations = budget;
      const OptimizationResult r = opt.minimize(f, stop, 4);
      EXPECT_LE(f.values().size(), budget) << algo;
      EXPECT_EQ(r.evaluations, f.values().size()) << algo;
      EXPECT_FALSE(sphere.out_of_box()) << algo;
      // Best tracked by the adapter: the lowest value returned, at a point that gives it.
      EXPECT_EQ(r.best_value, min_of(f.values())) << algo;
      ASSERT_EQ(r.best_x.size(), 15u);
      EXPECT_EQ(sphere.evaluate(r.best_x.data(), std::numeric_limits<double>::infinity(), 0).value,
                r.best_value);
      // Pseudo-iterations of record_every evaluations, the last one possibly shorter.
      ASSERT_FALSE(r.log.empty());
      EXPECT_EQ(r.log.size(), (r.evaluations + s.record_every - 1) / s.record_every) << algo;
      EXPECT_EQ(r.iterations, r.log.size() - 1);
      for (std::size_t i = 0; i < r.log.size(); ++i) {
        EXPECT_EQ(r.log[i].iteration, i);
        EXPECT_EQ(r.log[i].evaluations, std::min(r.evaluations, (i + 1) * s.record_every));
        EXPECT_GE(r.log[i].mean, r.log[i].best);
        EXPECT_EQ(r.log[i].state, "-");
        EXPECT_EQ(r.log[i].diversity, kNotApplicable);
        if (i > 0) {
          EXPECT_LE(r.log[i].best, r.log[i - 1].best);
        }
      }
      EXPECT_EQ(r.log.back().best, r.best_value);
      EXPECT_FALSE(r.stop_reason.empty());
      // Budget-bound algorithms use all of it.
      if (algo != "GN_MLSL_LDS") {
        EXPECT_EQ(r.evaluations, budget) << algo;
        EXPECT_EQ(r.stop_reason, "max_evaluations") << algo;
      }
      // Well below the value at a random point (~ 15 · 3.4² ≈ 170 shifted sphere).
      EXPECT_LT(r.best_value, 50.0) << algo;
    }
  }
}

TEST(NloptAdapter, SameSeedSameResult) {
  for (const std::string& algo : kAlgorithms) {
    NloptOptimizer opt(algo, NloptSettings{});
    StopCriteria stop;
    stop.max_evaluations = 500;
    MappedFunction f(TestFunction::rastrigin, 10, 1, 1.0);
    const OptimizationResult a = opt.minimize(f, stop, 17);
    const OptimizationResult b = opt.minimize(f, stop, 17);
    EXPECT_EQ(a.best_x, b.best_x) << algo;
    EXPECT_EQ(a.best_value, b.best_value) << algo;
    ASSERT_EQ(a.log.size(), b.log.size());
    for (std::size_t i = 0; i < a.log.size(); ++i) EXPECT_EQ(a.log[i].mean, b.log[i].mean);
    if (algo == "GN_CRS2_LM" || algo == "GN_ISRES" || algo == "GN_ESCH") {
      const OptimizationResult c = opt.minimize(f, stop, 18);
      EXPECT_NE(a.best_x, c.best_x) << algo << ": the seed should matter";
    }
  }
}

TEST(NloptAdapter, ConcurrentRunsKeepTheirOwnRandomStream) {
  // Two threads running a seeded stochastic algorithm at once give what each gives alone.
  NloptOptimizer solo("GN_ISRES", NloptSettings{});
  StopCriteria stop;
  stop.max_evaluations = 400;
  MappedFunction f(TestFunction::sphere, 8, 1, 1.0);
  const double alone_a = solo.minimize(f, stop, 1).best_value;
  const double alone_b = solo.minimize(f, stop, 2).best_value;
  double together_a = 0.0, together_b = 0.0;
  std::thread ta(
      [&] { together_a = NloptOptimizer("GN_ISRES", {}).minimize(f, stop, 1).best_value; });
  std::thread tb(
      [&] { together_b = NloptOptimizer("GN_ISRES", {}).minimize(f, stop, 2).best_value; });
  ta.join();
  tb.join();
  EXPECT_EQ(alone_a, together_a);
  EXPECT_EQ(alone_b, together_b);
}

TEST(NloptAdapter, ObjectiveExceptionStopsAtOnceKeepsBestAndPropagates) {
  for (const std::string& algo : kAlgorithms) {
    MappedFunction sphere(TestFunction::sphere, 6, 1, 1.0);
    const std::size_t throw_at = 150;
    RecordingObjective f(sphere, throw_at);
    NloptOptimizer opt(algo, NloptSettings{});
    StopCriteria stop;
    stop.max_evaluations = 1000;
    EXPECT_THROW(opt.minimize(f, stop, 3), std::domain_error) << algo;
    // force_stop took effect immediately: the objective was not called after the throw
    // (RecordingObjective fails the test if it is), and the partial result survives.
    ASSERT_EQ(f.values().size(), throw_at - 1) << algo;
    const OptimizationResult& partial = opt.last_result();
    EXPECT_EQ(partial.stop_reason, "exception");
    EXPECT_EQ(partial.evaluations, throw_at - 1);
    EXPECT_EQ(partial.best_value, min_of(f.values())) << algo;
    EXPECT_EQ(
        sphere.evaluate(partial.best_x.data(), std::numeric_limits<double>::infinity(), 0).value,
        partial.best_value);
    EXPECT_EQ(partial.log.size(), (throw_at - 1) / NloptSettings{}.record_every);
  }
}

TEST(NloptAdapter, CallbackExceptionPropagatesToo) {
  MappedFunction f(TestFunction::sphere, 4);
  NloptOptimizer opt("GN_CRS2_LM", NloptSettings{});
  StopCriteria stop;
  stop.max_evaluations = 1000;
  EXPECT_THROW(opt.minimize(f, stop, 1,
                            [](const IterationRecord& r) {
                              if (r.iteration == 2) throw std::runtime_error("cancelled");
                            }),
               std::runtime_error);
  EXPECT_EQ(f.calls(), 180u);
}

TEST(NloptAdapter, OwnStopCriteria) {
  {
    MappedFunction f(TestFunction::sphere, 4, 1, 1.0);
    StopCriteria stop;
    stop.max_evaluations = 100000;
    stop.target_value = 1.0;
    const OptimizationResult r = NloptOptimizer("GN_CRS2_LM", {}).minimize(f, stop, 1);
    EXPECT_EQ(r.stop_reason, "target");
    EXPECT_LE(r.best_value, 1.0);
    EXPECT_EQ(f.calls(), r.evaluations);
    EXPECT_LT(r.evaluations, 100000u);
  }
  {
    MappedFunction f(TestFunction::rastrigin, 4, 1, 1.0);
    StopCriteria stop;
    stop.max_evaluations = 100000;
    stop.max_iterations = 5;
    const OptimizationResult r = NloptOptimizer("GN_ISRES", {}).minimize(f, stop, 1);
    EXPECT_EQ(r.stop_reason, "max_iterations");
    EXPECT_EQ(r.evaluations, 6u * 60u);
    EXPECT_EQ(r.iterations, 5u);
  }
  {
    testing::LambdaObjective flat(3, [](const double*) { return 2.0; });
    StopCriteria stop;
    stop.max_evaluations = 100000;
    stop.stall_iterations = 3;
    const OptimizationResult r = NloptOptimizer("GN_ESCH", {}).minimize(flat, stop, 1);
    EXPECT_EQ(r.stop_reason, "stall");
    EXPECT_EQ(r.evaluations, 4u * 60u);
  }
}

TEST(NloptAdapter, BadNamesAndSettingsThrow) {
  EXPECT_THROW(NloptOptimizer("GN_NOPE", {}), std::invalid_argument);
  NloptSettings s;
  s.record_every = 0;
  try {
    NloptOptimizer("GN_ESCH", s);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("nlopt.record_every"), std::string::npos);
  }
}

}  // namespace
}  // namespace armtune
