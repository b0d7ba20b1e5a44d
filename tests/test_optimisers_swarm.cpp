// ASPSO and standard PSO (method.md §7.2–§7.4): the pieces against their formulas and independent
// implementations, the state machine and DE branch on constructed landscapes, determinism
// across seeds and thread counts, and exactness of early termination.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "armtune/optimisers/aspso.hpp"
#include "armtune/optimisers/pso.hpp"
#include "armtune/optimisers/swarm_core.hpp"
#include "optimisers_test_functions.hpp"

namespace armtune {
namespace {

using testing::LambdaObjective;
using testing::MappedFunction;
using testing::TestFunction;

StopCriteria budget(std::size_t evaluations) {
  StopCriteria s;
  s.max_evaluations = evaluations;
  return s;
}

// Everything in a record but the wall time.
void expect_same_log(const OptimizationResult& a, const OptimizationResult& b) {
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    const IterationRecord& p = a.log[i];
    const IterationRecord& q = b.log[i];
    EXPECT_EQ(p.iteration, q.iteration);
    EXPECT_EQ(p.evaluations, q.evaluations);
    EXPECT_EQ(p.best, q.best) << "iteration " << i;
    EXPECT_EQ(p.mean, q.mean) << "iteration " << i;
    EXPECT_EQ(p.diversity, q.diversity) << "iteration " << i;
    EXPECT_EQ(p.state, q.state) << "iteration " << i;
    EXPECT_EQ(p.w, q.w);
    EXPECT_EQ(p.c1, q.c1);
    EXPECT_EQ(p.c2, q.c2);
    EXPECT_EQ(p.mutated, q.mutated);
  }
  EXPECT_EQ(a.best_x, b.best_x);
  EXPECT_EQ(a.best_value, b.best_value);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
}

// ---------------------------------------------------------------- pieces against formulas

TEST(SwarmPieces, DiversityMatchesPairwiseForm) {
  // (1/N) Σ‖x_i − x̄‖² = (1/(2N²)) Σ_i Σ_j ‖x_i − x_j‖², an independent way to compute it.
  std::mt19937_64 rng(7);
  const std::size_t n = 13, d = 5;
  std::vector<double> x(n * d);
  for (double& v : x) v = uniform01(rng);
  double pairwise = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      for (std::size_t k = 0; k < d; ++k) pairwise += std::pow(x[i * d + k] - x[j * d + k], 2);
  pairwise /= 2.0 * n * n;
  EXPECT_NEAR(swarm_diversity(x.data(), n, d), pairwise, 1e-14);
  std::vector<double> same(n * d, 0.3);
  EXPECT_LT(swarm_diversity(same.data(), n, d), 1e-30);  // 0 up to the rounding of x̄
}

TEST(SwarmPieces, BoundHandling) {
  double x = 1.15, v = 0.2;
  handle_bounds(x, v, BoundHandling::clamp);
  EXPECT_EQ(x, 1.0);
  EXPECT_EQ(v, 0.0);
  x = -0.1, v = -0.2;
  handle_bounds(x, v, BoundHandling::clamp);
  EXPECT_EQ(x, 0.0);
  EXPECT_EQ(v, 0.0);
  x = 1.15, v = 0.2;
  handle_bounds(x, v, BoundHandling::reflect);
  EXPECT_NEAR(x, 0.85, 1e-15);
  EXPECT_EQ(v, -0.2);
  x = -0.3, v = -0.2;
  handle_bounds(x, v, BoundHandling::reflect);
  EXPECT_NEAR(x, 0.3, 1e-15);
  EXPECT_EQ(v, 0.2);
  x = 2.4, v = 1.0;  // two reflections: 2.4 -> -0.4 -> 0.4
  handle_bounds(x, v, BoundHandling::reflect);
  EXPECT_NEAR(x, 0.4, 1e-15);
  EXPECT_EQ(v, 1.0);
  x = 0.5, v = 0.1;  // inside: untouched
  handle_bounds(x, v, BoundHandling::reflect);
  EXPECT_EQ(x, 0.5);
  EXPECT_EQ(v, 0.1);
}

TEST(SwarmPieces, PortableDrawsAreUniformAndInRange) {
  std::mt19937_64 rng(1);
  std::vector<int> hist(7, 0);
  double sum = 0.0;
  const int draws = 70000;
  for (int i = 0; i < draws; ++i) {
    const double u = uniform01(rng);
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const std::size_t k = uniform_index(rng, 7);
    ASSERT_LT(k, 7u);
    ++hist[k];
  }
  EXPECT_NEAR(sum / draws, 0.5, 0.01);
  for (int h : hist) EXPECT_NEAR(h, draws / 7, 400);  // ~4.4 sigma
}

TEST(AspsoPieces, StateTableOfSpec) {
  const AspsoSettings s;  // θ_hi = 0.3, θ_lo = 0.05, c_max = 3
  EXPECT_EQ(aspso_state(1.0, 10, s), SwarmState::exploration);
  EXPECT_EQ(aspso_state(0.3001, 0, s), SwarmState::exploration);
  EXPECT_EQ(aspso_state(0.3, 0, s), SwarmState::exploitation);  // θ_lo < d̂ ≤ θ_hi
  EXPECT_EQ(aspso_state(0.0501, 99, s), SwarmState::exploitation);
  EXPECT_EQ(aspso_state(0.05, 2, s), SwarmState::convergence);  // d̂ ≤ θ_lo, c < c_max
  EXPECT_EQ(aspso_state(0.0, 0, s), SwarmState::convergence);
  EXPECT_EQ(aspso_state(0.05, 3, s), SwarmState::stagnation);  // c ≥ c_max
  EXPECT_EQ(aspso_state(0.01, 7, s), SwarmState::stagnation);
  EXPECT_STREQ(to_string(SwarmState::stagnation), "stagnation");
}

TEST(AspsoPieces, CoefficientsOfSpec) {
  const AspsoSettings s;
  const SwarmCoefficients hi = aspso_coefficients(1.0, s);
  EXPECT_DOUBLE_EQ(hi.w, 0.9);
  EXPECT_DOUBLE_EQ(hi.c1, 2.5);
  EXPECT_DOUBLE_EQ(hi.c2, 0.5);
  const SwarmCoefficients lo = aspso_coefficients(0.0, s);
  EXPECT_DOUBLE_EQ(lo.w, 0.4);
  EXPECT_DOUBLE_EQ(lo.c1, 0.5);
  EXPECT_DOUBLE_EQ(lo.c2, 2.5);
  const SwarmCoefficients mid = aspso_coefficients(0.25, s);
  EXPECT_DOUBLE_EQ(mid.w, 0.4 + 0.5 * 0.25);
  EXPECT_DOUBLE_EQ(mid.c1, 0.5 + 2.0 * 0.25);
  EXPECT_DOUBLE_EQ(mid.c2, 2.5 - 2.0 * 0.25);
}

TEST(PsoPieces, InertiaFallsLinearly) {
  const PsoSettings s;
  EXPECT_DOUBLE_EQ(pso_inertia(1, 30, s), 0.9);
  EXPECT_DOUBLE_EQ(pso_inertia(30, 30, s), 0.4);
  EXPECT_NEAR(pso_inertia(15, 30, s), 0.9 - 0.5 * 14.0 / 29.0, 1e-15);
  EXPECT_DOUBLE_EQ(pso_inertia(40, 30, s), 0.4);
  EXPECT_DOUBLE_EQ(pso_inertia(1, 1, s), 0.9);
}

// ---------------------------------------------------------------- whole runs

TEST(SwarmRuns, RecordsAreConsistentAndBudgetIsExact) {
  for (const BoundHandling bounds : {BoundHandling::clamp, BoundHandling::reflect}) {
    AspsoSettings s;
    s.bound_handling = bounds;
    s.threads = 1;
    MappedFunction f(TestFunction::rastrigin, 15);
    const std::size_t evals = 1000;  // not a multiple of N = 60: last iteration is partial
    const OptimizationResult r = AspsoOptimizer(s).minimize(f, budget(evals), 3);
    EXPECT_EQ(f.calls(), evals);
    EXPECT_EQ(r.evaluations, evals);
    EXPECT_EQ(r.stop_reason, "max_evaluations");
    EXPECT_FALSE(f.out_of_box()) << bound_handling_to_string(bounds);
    ASSERT_EQ(r.log.size(), r.iterations + 1);
    EXPECT_EQ(r.iterations, 16u);  // 60 + 15·60 = 960: 15 full moves, then one of 40
    EXPECT_EQ(r.log.back().evaluations, evals);
    EXPECT_EQ(r.log[0].evaluations, 60u);
    EXPECT_EQ(r.log[0].diversity, 1.0);
    for (std::size_t i = 1; i < r.log.size(); ++i) {
      const IterationRecord& rec = r.log[i];
      EXPECT_EQ(rec.iteration, i);
      EXPECT_LE(rec.best, r.log[i - 1].best);  // gbest never worsens
      EXPECT_LE(rec.mean, r.log[i - 1].mean);  // pbest costs never worsen
      EXPECT_GE(rec.mean, rec.best);
      EXPECT_GE(rec.diversity, 0.0);
      EXPECT_LE(rec.diversity, 1.0);
    }
    EXPECT_EQ(r.best_value, r.log.back().best);
    // The reported best is the exact cost of the reported point.
    ASSERT_EQ(r.best_x.size(), 15u);
    EXPECT_EQ(f.evaluate(r.best_x.data(), std::numeric_limits<double>::infinity(), 0).value,
              r.best_value);
  }
}

TEST(SwarmRuns, SameSeedSameLogDifferentSeedDifferentLog) {
  for (const std::string name : {"aspso", "pso"}) {
    OptimizerSettings s;
    auto opt = make_optimizer(name, s);
    MappedFunction f(TestFunction::ackley, 15);
    const OptimizationResult a = opt->minimize(f, budget(900), 11);
    const OptimizationResult b = opt->minimize(f, budget(900), 11);
    expect_same_log(a, b);
    const OptimizationResult c = opt->minimize(f, budget(900), 12);
    EXPECT_NE(a.best_x, c.best_x) << name;
  }
}

TEST(SwarmRuns, IdenticalAtAnyThreadCount) {
  for (const std::string name : {"aspso", "pso"}) {
    OptimizationResult reference;
    for (std::size_t threads : {1, 2, 4}) {
      OptimizerSettings s;
      s.aspso.threads = threads;
      s.pso.threads = threads;
      MappedFunction f(TestFunction::rastrigin, 15, 4);
      const OptimizationResult r = make_optimizer(name, s)->minimize(f, budget(1860), 5);
      EXPECT_FALSE(f.worker_error());
      // Work is shared dynamically, so how many workers took part depends on scheduling
      // (test_optimisers_batch.cpp forces all of them to); never more than asked for.
      EXPECT_LE(f.workers_seen().size(), threads);
      if (threads == 1) {
        reference = r;
      } else {
        expect_same_log(reference, r);
      }
    }
  }
}

TEST(SwarmRuns, EarlyTerminationIsExactAndSavesWork) {
  for (const std::string name : {"aspso", "pso"}) {
    for (TestFunction fn : {TestFunction::rastrigin, TestFunction::rosenbrock}) {
      OptimizerSettings on, off;
      off.aspso.early_termination = false;
      off.pso.early_termination = false;
      MappedFunction f_on(fn, 15), f_off(fn, 15);
      const OptimizationResult a = make_optimizer(name, on)->minimize(f_on, budget(1860), 9);
      const OptimizationResult b = make_optimizer(name, off)->minimize(f_off, budget(1860), 9);
      expect_same_log(a, b);
      EXPECT_EQ(f_on.calls(), f_off.calls());
      // Terms evaluated: the exact runs compute every term of every call.
      const std::size_t terms_per_call = fn == TestFunction::rosenbrock ? 14 : 15;
      EXPECT_EQ(f_off.terms(), f_off.calls() * terms_per_call);
      const double saved = 1.0 - static_cast<double>(f_on.terms()) / f_off.terms();
      std::printf("%s on %s: early termination saved %.1f %% of the terms (%zu of %zu)\n",
                  name.c_str(), testing::to_string(fn), 100.0 * saved, f_off.terms() - f_on.terms(),
                  f_off.terms());
      EXPECT_GT(saved, 0.03);
    }
  }
}

TEST(SwarmRuns, AllFourStatesOnRastrigin) {
  // method.md §7.3: θ = 0.3/0.05 visits all four states on the usual 15-D test functions.
  std::set<std::string> seen;
  AspsoSettings s;
  s.threads = 1;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    MappedFunction f(TestFunction::rastrigin, 15);
    const OptimizationResult r = AspsoOptimizer(s).minimize(f, budget(1860), seed);
    std::set<std::string> run;
    for (std::size_t i = 1; i < r.log.size(); ++i) run.insert(r.log[i].state);
    EXPECT_EQ(run.size(), 4u) << "seed " << seed;
    seen.insert(run.begin(), run.end());
  }
  EXPECT_EQ(seen,
            (std::set<std::string>{"exploration", "exploitation", "convergence", "stagnation"}));
}

// The DE branch is tied to the stagnation state: it mutates exactly round(0.4 N) particles in
// every stagnation iteration and none otherwise, and resets c, so the next stagnation is at
// least c_max iterations later. Coefficients follow d̂ in every iteration.
void check_de_invariants(const OptimizationResult& r, const AspsoSettings& s) {
  const std::size_t m = static_cast<std::size_t>(std::lround(s.mutate_fraction * s.swarm_size));
  std::size_t last_stagnation = 0;
  for (std::size_t i = 1; i < r.log.size(); ++i) {
    const IterationRecord& rec = r.log[i];
    const SwarmCoefficients k = aspso_coefficients(rec.diversity, s);
    EXPECT_DOUBLE_EQ(rec.w, k.w);
    EXPECT_DOUBLE_EQ(rec.c1, k.c1);
    EXPECT_DOUBLE_EQ(rec.c2, k.c2);
    if (rec.state == "stagnation") {
      EXPECT_EQ(rec.mutated, m) << "iteration " << i;
      EXPECT_LE(rec.diversity, s.theta_lo);
      if (last_stagnation > 0) {
        EXPECT_GE(i - last_stagnation, s.c_max) << "iteration " << i;
      }
      last_stagnation = i;
    } else {
      EXPECT_EQ(rec.mutated, 0u) << "iteration " << i;
    }
  }
}

TEST(AspsoDeBranch, FiresWhenTheSwarmStagnatesInAPlateau) {
  // A bowl with a flat floor: once the swarm has collapsed onto the plateau (‖x − c‖ < 0.15)
  // no particle can improve, so c reaches c_max while d̂ is small: stagnation, DE fires.
  const std::size_t d = 4;
  LambdaObjective plateau(d, [d](const double* x) {
    double r2 = 0.0;
    for (std::size_t k = 0; k < d; ++k) r2 += (x[k] - 0.6) * (x[k] - 0.6);
    return std::max(r2, 0.15 * 0.15);
  });
  AspsoSettings s;
  s.threads = 1;
  StopCriteria stop = budget(60 * 61);
  const OptimizationResult r = AspsoOptimizer(s).minimize(plateau, stop, 21);
  std::size_t fired = 0;
  for (const IterationRecord& rec : r.log) fired += rec.mutated > 0;
  EXPECT_GE(fired, 2u);
  check_de_invariants(r, s);
}

TEST(AspsoDeBranch, DoesNotFireWhileTheBestKeepsImproving) {
  // A linear slope towards a corner of a 20-D box: in 10 iterations the swarm never goes
  // c_max iterations without a better point (checked from the log: that is the construction),
  // so stagnation must not occur, although d̂ falls below θ_lo.
  const std::size_t d = 20;
  LambdaObjective slope(d, [d](const double* x) {
    double s = 0.0;
    for (std::size_t k = 0; k < d; ++k) s += x[k];
    return s;
  });
  AspsoSettings s;
  s.threads = 1;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const OptimizationResult r = AspsoOptimizer(s).minimize(slope, budget(60 * 11), seed);
    std::size_t without_improvement = 0;
    bool low_diversity = false;
    for (std::size_t i = 1; i < r.log.size(); ++i) {
      without_improvement = r.log[i].best < r.log[i - 1].best ? 0 : without_improvement + 1;
      ASSERT_LT(without_improvement, s.c_max) << "construction broken: seed " << seed;
      low_diversity = low_diversity || r.log[i].diversity <= s.theta_lo;
      EXPECT_NE(r.log[i].state, "stagnation") << "seed " << seed << " iteration " << i;
      EXPECT_EQ(r.log[i].mutated, 0u);
    }
    // d̂ does fall to θ_lo (convergence): only the improving best keeps DE from firing.
    EXPECT_TRUE(low_diversity) << "seed " << seed;
  }
}

TEST(AspsoDeBranch, InvariantsHoldOnRastrigin) {
  AspsoSettings s;
  s.threads = 1;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    MappedFunction f(TestFunction::rastrigin, 15);
    check_de_invariants(AspsoOptimizer(s).minimize(f, budget(1860), seed), s);
  }
}

TEST(SwarmRuns, StopCriteria) {
  AspsoSettings s;
  s.threads = 1;
  AspsoOptimizer opt(s);
  {
    MappedFunction f(TestFunction::sphere, 5);
    StopCriteria stop = budget(100000);
    stop.target_value = 1.0;
    const OptimizationResult r = opt.minimize(f, stop, 1);
    EXPECT_EQ(r.stop_reason, "target");
    EXPECT_LE(r.best_value, 1.0);
    EXPECT_GT(r.log[r.log.size() - 2].best, 1.0);  // stopped at the first iteration that hit it
  }
  {
    MappedFunction f(TestFunction::sphere, 5);
    StopCriteria stop = budget(100000);
    stop.max_iterations = 7;
    const OptimizationResult r = opt.minimize(f, stop, 1);
    EXPECT_EQ(r.stop_reason, "max_iterations");
    EXPECT_EQ(r.iterations, 7u);
    EXPECT_EQ(f.calls(), 8u * 60u);
  }
  {
    LambdaObjective flat(3, [](const double*) { return 1.0; });
    StopCriteria stop = budget(100000);
    stop.stall_iterations = 4;
    const OptimizationResult r = opt.minimize(flat, stop, 1);
    EXPECT_EQ(r.stop_reason, "stall");
    EXPECT_EQ(r.iterations, 4u);
  }
  {
    MappedFunction f(TestFunction::sphere, 5);
    StopCriteria stop = budget(30);  // fewer than one swarm
    const OptimizationResult r = opt.minimize(f, stop, 1);
    EXPECT_EQ(f.calls(), 30u);
    EXPECT_EQ(r.iterations, 0u);
    EXPECT_TRUE(std::isfinite(r.best_value));
  }
  {
    LambdaObjective slow(2, [](const double*) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      return 1.0;
    });
    StopCriteria stop = budget(1000000);
    stop.max_wall_seconds = 0.2;
    const OptimizationResult r = opt.minimize(slow, stop, 1);
    EXPECT_EQ(r.stop_reason, "wall_time");
    EXPECT_LT(r.wall_seconds, 2.0);
  }
}

TEST(SwarmRuns, CallbackSeesEveryRecord) {
  std::vector<std::size_t> seen;
  MappedFunction f(TestFunction::sphere, 3);
  PsoSettings s;
  s.threads = 1;
  const OptimizationResult r = PsoOptimizer(s).minimize(
      f, budget(600), 2, [&](const IterationRecord& rec) { seen.push_back(rec.iteration); });
  ASSERT_EQ(seen.size(), r.log.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i);
  // PSO records: the schedule, fixed c1 = c2 = 2, no state, no DE.
  EXPECT_EQ(r.log[1].w, 0.9);
  EXPECT_EQ(r.log.back().w, 0.4);
  for (std::size_t i = 1; i < r.log.size(); ++i) {
    EXPECT_EQ(r.log[i].c1, 2.0);
    EXPECT_EQ(r.log[i].c2, 2.0);
    EXPECT_EQ(r.log[i].state, "-");
    EXPECT_EQ(r.log[i].mutated, 0u);
  }
}

TEST(SwarmRuns, ObjectiveExceptionPropagates) {
  struct Failing : Objective {
    std::size_t dimension() const override { return 3; }
    std::size_t max_workers() const override { return 2; }
    Evaluation evaluate(const double* x, double, std::size_t) const override {
      if (x[0] > 0.9) throw std::domain_error("diverged");
      return {x[0], false};
    }
  } failing;
  AspsoSettings s;
  s.threads = 2;
  EXPECT_THROW(AspsoOptimizer(s).minimize(failing, budget(600), 1), std::domain_error);
}

}  // namespace
}  // namespace armtune
