// Interrupting and continuing an optimiser run (method.md §7.7, run_control.hpp): a run stopped at
// iteration k and continued from its checkpoint (swarms) or by replaying its evaluations (NLopt)
// ends with the uninterrupted run's best point, value, evaluation count and log, bit for bit
// (wall times aside), also when the continuation uses another thread count.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "armtune/optimisers/aspso.hpp"
#include "armtune/optimisers/nlopt_optimizer.hpp"
#include "armtune/optimisers/pso.hpp"
#include "armtune/optimisers/run_control.hpp"
#include "optimisers_test_functions.hpp"

using namespace armtune;
using armtune::testing::MappedFunction;
using armtune::testing::TestFunction;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_run(const OptimizationResult& a, const OptimizationResult& b) {
  ASSERT_EQ(a.best_x.size(), b.best_x.size());
  for (std::size_t k = 0; k < a.best_x.size(); ++k) EXPECT_TRUE(same_bits(a.best_x[k], b.best_x[k])) << k;
  EXPECT_TRUE(same_bits(a.best_value, b.best_value)) << a.best_value << " vs " << b.best_value;
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  ASSERT_EQ(a.log.size(), b.log.size());
  for (std::size_t i = 0; i < a.log.size(); ++i) {
    const IterationRecord &r = a.log[i], &s = b.log[i];
    EXPECT_EQ(r.iteration, s.iteration);
    EXPECT_EQ(r.evaluations, s.evaluations);
    EXPECT_TRUE(same_bits(r.best, s.best)) << i;
    EXPECT_TRUE(same_bits(r.mean, s.mean)) << i;
    EXPECT_TRUE(same_bits(r.diversity, s.diversity)) << i;
    EXPECT_EQ(r.state, s.state) << i;
    EXPECT_TRUE(same_bits(r.w, s.w) && same_bits(r.c1, s.c1) && same_bits(r.c2, s.c2)) << i;
    EXPECT_EQ(r.mutated, s.mutated) << i;
  }
}

// Runs `opt` with an interrupt requested once `stop_after` evaluations are done, keeping what a
// caller would store; then continues from it with `threads` threads (a new optimiser object).
struct Interrupted {
  OptimizationResult first;
  SwarmCheckpoint state;
  std::vector<IterationRecord> log;
  EvaluationTrace trace;
};

Interrupted interrupt(Optimizer& opt, const Objective& f, const StopCriteria& stop, std::uint64_t seed,
                      std::size_t stop_after) {
  Interrupted out;
  out.trace.dimension = f.dimension();
  std::size_t evaluations = 0;
  RunControl c;
  c.stop_requested = [&] { return evaluations >= stop_after; };
  c.checkpoint = [&](const SwarmCheckpoint& s, const std::vector<IterationRecord>& log, const char*) {
    out.state = s;
    out.log = log;
  };
  c.evaluated = [&](const double* x, std::size_t d, double J) {
    out.trace.x.insert(out.trace.x.end(), x, x + d);
    out.trace.J.push_back(J);
    evaluations = out.trace.size();
  };
  // a swarm's record comes before the poll of its boundary, as a signal during its batch would
  const IterationCallback cb = [&](const IterationRecord& r) { evaluations = r.evaluations; };
  out.first = opt.minimize(f, stop, seed, cb, &c);
  return out;
}

TEST(OptimiserResume, SwarmsContinueFromTheirCheckpointBitForBit) {
  AspsoSettings a;
  a.swarm_size = 10;
  a.threads = 2;
  a.c_max = 1;  // stagnation, hence the DE move, early
  PsoSettings p;
  p.swarm_size = 10;
  p.threads = 2;
  StopCriteria stop;
  stop.max_evaluations = 400;
  for (const bool aspso : {true, false}) {
    SCOPED_TRACE(aspso ? "aspso" : "pso");
    auto make = [&](std::size_t threads) -> std::unique_ptr<Optimizer> {
      if (aspso) {
        AspsoSettings s = a;
        s.threads = threads;
        return std::make_unique<AspsoOptimizer>(s);
      }
      PsoSettings s = p;
      s.threads = threads;
      return std::make_unique<PsoOptimizer>(s);
    };
    MappedFunction f(TestFunction::rastrigin, 5, 3);
    const OptimizationResult whole = make(2)->minimize(f, stop, 11);
    ASSERT_EQ(whole.stop_reason, "max_evaluations");
    for (const std::size_t after : {std::size_t{10}, std::size_t{95}, std::size_t{390}}) {
      SCOPED_TRACE("interrupted after " + std::to_string(after));
      const Interrupted cut = interrupt(*make(2), f, stop, 11, after);
      EXPECT_EQ(cut.first.stop_reason, kInterruptedReason);
      EXPECT_LT(cut.first.evaluations, whole.evaluations);
      EXPECT_EQ(cut.state.evaluations, cut.first.evaluations);
      // the interrupted run's log is the start of the whole one
      ASSERT_LE(cut.log.size(), whole.log.size());
      RunControl c;
      c.resume = &cut.state;
      c.resume_log = cut.log;
      const OptimizationResult rest = make(3)->minimize(f, stop, 11, {}, &c);
      expect_same_run(rest, whole);
    }
  }
}

TEST(OptimiserResume, ACheckpointOfAnotherSwarmIsRefused) {
  AspsoSettings a;
  a.swarm_size = 8;
  StopCriteria stop;
  stop.max_evaluations = 80;
  MappedFunction f(TestFunction::sphere, 3);
  const Interrupted cut = interrupt(*std::make_unique<AspsoOptimizer>(a), f, stop, 11, 20);
  a.swarm_size = 9;
  RunControl c;
  c.resume = &cut.state;
  c.resume_log = cut.log;
  EXPECT_THROW(AspsoOptimizer(a).minimize(f, stop, 11, {}, &c), std::invalid_argument);
}

TEST(OptimiserResume, NloptContinuesByReplayingItsEvaluations) {
  NloptSettings s;
  s.record_every = 7;
  StopCriteria stop;
  stop.max_evaluations = 150;
  for (const char* algo : {"GN_CRS2_LM", "GN_ISRES", "GN_DIRECT_L"}) {
    SCOPED_TRACE(algo);
    MappedFunction f(TestFunction::rosenbrock, 3);
    const OptimizationResult whole = NloptOptimizer(algo, s).minimize(f, stop, 5);
    for (const std::size_t after : {std::size_t{1}, std::size_t{40}, std::size_t{149}}) {
      SCOPED_TRACE("interrupted after " + std::to_string(after));
      NloptOptimizer first(algo, s);
      Interrupted cut = interrupt(first, f, stop, 5, after);
      cut.first = first.last_result();
      EXPECT_EQ(cut.first.stop_reason, kInterruptedReason);
      EXPECT_EQ(cut.trace.size(), after);
      RunControl c;
      c.replay = &cut.trace;
      const std::size_t calls_before = f.calls();
      const OptimizationResult rest = NloptOptimizer(algo, s).minimize(f, stop, 5, {}, &c);
      EXPECT_EQ(f.calls() - calls_before, whole.evaluations - after) << "replayed evaluations are not re-run";
      expect_same_run(rest, whole);
    }
  }
}

TEST(OptimiserResume, NloptRefusesATraceOfAnotherRun) {
  NloptSettings s;
  StopCriteria stop;
  stop.max_evaluations = 60;
  MappedFunction f(TestFunction::sphere, 3);
  NloptOptimizer first("GN_CRS2_LM", s);
  Interrupted cut = interrupt(first, f, stop, 5, 30);
  cut.trace.x[3 * 5 + 1] += 1e-3;  // evaluation 6 asked elsewhere
  RunControl c;
  c.replay = &cut.trace;
  EXPECT_THROW(NloptOptimizer("GN_CRS2_LM", s).minimize(f, stop, 5, {}, &c), std::runtime_error);
}

}  // namespace
