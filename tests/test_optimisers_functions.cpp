// Optimisers on reference problems with known minima (method.md §7): each optimiser reaches a
// stated tolerance at a stated budget on 15-D test functions. The thresholds were set after
// measuring medians with the disabled study at the end of this file (see its comment).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "armtune/optimisers/optimizer.hpp"
#include "optimisers_test_functions.hpp"

namespace armtune {
namespace {

using testing::MappedFunction;
using testing::TestFunction;

constexpr std::size_t kDim = 15;
constexpr std::size_t kBudget = 1860;  // method.md §7.3: N = 60, 30 iterations after the initial one

// Optimum moved off the box centre (DIRECT samples the centre first, so the textbook functions
// flatter it): 0.2 of the domain width, i.e. at normalised 0.7 (Rosenbrock 0.6).
double off_centre_shift(TestFunction f) {
  switch (f) {
    case TestFunction::sphere:
    case TestFunction::rastrigin:
      return 0.2 * 10.24;
    case TestFunction::rosenbrock:
      return 0.2 * 15.0;
    case TestFunction::ackley:
      return 0.2 * 65.536;
  }
  return 0.0;
}

double median_best(const std::string& name, TestFunction f, double shift, std::size_t seeds,
                   std::size_t budget = kBudget) {
  std::vector<double> best;
  OptimizerSettings settings;
  settings.aspso.threads = 1;
  settings.pso.threads = 1;
  auto opt = make_optimizer(name, settings);
  StopCriteria stop;
  stop.max_evaluations = budget;
  for (std::size_t s = 0; s < seeds; ++s) {
    MappedFunction fn(f, kDim, 1, shift);
    const OptimizationResult r = opt->minimize(fn, stop, 1000 + s);
    EXPECT_LE(fn.calls(), budget);
    best.push_back(r.best_value);
  }
  std::sort(best.begin(), best.end());
  const std::size_t m = best.size();
  return m % 2 == 1 ? best[m / 2] : 0.5 * (best[m / 2 - 1] + best[m / 2]);
}

struct Case {
  const char* optimiser;
  TestFunction function;
  bool off_centre;    // false: textbook function; true: optimum moved (off_centre_shift)
  double max_median;  // median best over 5 seeds at kBudget must be below this
};

// Thresholds: about 1.5–3× the median measured over 30 seeds with the study below (numbers in
// the comments), so a correct implementation passes with margin over 5 seeds and a broken one
// fails; random search at this budget (30 seeds) gives sphere 40, Rastrigin 151, Rosenbrock
// 1.1e5, Ackley 19. Swarms on the textbook functions (as method.md §7.3's reference: ASPSO Rastrigin
// ≈ 32, Rosenbrock ≈ 73, Ackley ≈ 3.6; PSO ≈ 71, 215, 6.0); NLopt on the off-centre variants,
// since DIRECT samples the box centre first and would solve three of them at evaluation one.
const Case kCases[] = {
    {"aspso", TestFunction::sphere, false, 0.2},                   // 30-seed median 0.084
    {"aspso", TestFunction::rastrigin, false, 50.0},               // 28
    {"aspso", TestFunction::rosenbrock, false, 150.0},             // 84
    {"aspso", TestFunction::ackley, false, 6.0},                   // 3.5
    {"pso", TestFunction::sphere, false, 1.5},                     // 0.66
    {"pso", TestFunction::rastrigin, false, 110.0},                // 75
    {"pso", TestFunction::rosenbrock, false, 500.0},               // 263
    {"pso", TestFunction::ackley, false, 9.0},                     // 6.2
    {"nlopt:GN_DIRECT_L", TestFunction::sphere, true, 4.0},        // 1.7 (deterministic)
    {"nlopt:GN_DIRECT_L", TestFunction::rastrigin, true, 30.0},    // 18
    {"nlopt:GN_DIRECT_L", TestFunction::rosenbrock, true, 30.0},   // 14
    {"nlopt:GN_CRS2_LM", TestFunction::sphere, true, 4.0},         // 1.75
    {"nlopt:GN_CRS2_LM", TestFunction::rosenbrock, true, 1500.0},  // 640
    {"nlopt:GN_ISRES", TestFunction::sphere, true, 35.0},          // 21
    {"nlopt:GN_ESCH", TestFunction::rastrigin, true, 80.0},        // 44
    {"nlopt:GN_ESCH", TestFunction::rosenbrock, true, 500.0},      // 210
    {"nlopt:GN_MLSL_LDS", TestFunction::sphere, true, 1e-12},      // 1.4e-29 (BOBYQA is exact)
    {"nlopt:GN_MLSL_LDS", TestFunction::rastrigin, true, 80.0},    // 54
};

TEST(OptimisersOnTestFunctions, MedianBestWithinStatedTolerance) {
  for (const Case& c : kCases) {
    const double m =
        median_best(c.optimiser, c.function, c.off_centre ? off_centre_shift(c.function) : 0.0, 5);
    EXPECT_LT(m, c.max_median) << c.optimiser << " on " << testing::to_string(c.function);
  }
}

// The study behind the thresholds (slow: run on purpose, not in the suite):
//   build/<dir>/bin/test_optimisers_functions --gtest_also_run_disabled_tests
//     --gtest_filter='*Study*'      (one command line; ARMTUNE_STUDY_SEEDS=30 by default)
TEST(OptimisersOnTestFunctions, DISABLED_Study) {
  const char* env = std::getenv("ARMTUNE_STUDY_SEEDS");
  const std::size_t seeds = env != nullptr ? std::strtoul(env, nullptr, 10) : 30;
  const TestFunction fs[] = {TestFunction::sphere, TestFunction::rastrigin,
                             TestFunction::rosenbrock, TestFunction::ackley};
  for (const bool shifted : {false, true}) {
    std::printf("median best, %zu seeds, %zu evaluations, %zu-D, optimum %s\n", seeds, kBudget,
                kDim, shifted ? "off-centre (0.7)" : "textbook");
    std::printf("%-20s %12s %12s %12s %12s\n", "optimiser", "sphere", "rastrigin", "rosenbrock",
                "ackley");
    for (const std::string& name : optimizer_names()) {
      std::printf("%-20s", name.c_str());
      for (TestFunction f : fs)
        std::printf(" %12.4g", median_best(name, f, shifted ? off_centre_shift(f) : 0.0, seeds));
      std::printf("\n");
      std::fflush(stdout);
    }
  }
}

}  // namespace
}  // namespace armtune
