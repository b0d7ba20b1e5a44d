// Exactness of the lane-batched closed loop (toolkit/lanes, method.md §4): a θ's J and cost terms
// carry the same bits whatever lane it runs in, whatever its neighbours, the lane count (2, 4,
// 8, 16), the SIMD target (sse2, avx2, avx512), the thread count, refilling and its
// early-termination bound; the tick loop does not allocate (a refill only a per-θ constant);
// and the kernel refuses what it does not simulate.
#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "alloc_counter.hpp"
#include "armtune/config/document.hpp"
#include "armtune/toolkit/parameter_space.hpp"
#include "armtune/toolkit/readers/parameter_space_reader.hpp"
#include "lanes_support.hpp"

namespace armtune {
namespace {

using lanes::LaneBatch;
using lanes::LaneOptions;
using test::expect_identical;
using test::lane_runs;
using test::load_short;

const Experiment& experiment() {
  static const Experiment x = load_short(
      "paper.toml", 0.2,
      {"scenario.impact=[{time=0.08, amplitude=[5.0,5.0,2.0,0.2,0.2,0.05], duration=0.0}]",
       "metrics.pre_impact_window=0.05", "scenario.practical.noise_q_std=1e-5", "scenario.practical.delay_ticks=1"});
  return x;
}

// k random θ of the paper's tuning space.
std::vector<ControllerSpec> random_specs(int k, unsigned seed) {
  const Experiment& x = experiment();
  const ParameterSpace space =
      read_parameter_spaces(x.doc->root().child("tuning"), x.nominal.dof()).at(Law::rbf_iitsmc);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<ControllerSpec> out;
  for (int i = 0; i < k; ++i) {
    std::vector<double> theta(space.dimension());
    for (double& v : theta) v = u(gen);
    ControllerSpec s = x.controllers.at(Law::rbf_iitsmc);
    space.apply(theta.data(), s);
    out.push_back(s);
  }
  return out;
}

LaneOptions on(lanes::SimdTarget target, int lanes) {
  LaneOptions o;
  o.target = lanes::simd_target_name(target);
  o.lanes = lanes;
  return o;
}

TEST(LanesExactness, SameThetaSameBitsInAnyLaneBesideAnyNeighboursAtAnyWidthAndTarget) {
  const Experiment& x = experiment();
  const ControllerSpec& theta = x.controllers.at(Law::rbf_iitsmc);
  const RunResult reference = lane_runs(x, {theta}, {}, on(lanes::SimdTarget::sse2, 1)).front();
  EXPECT_TRUE(reference.ok());
  unsigned seed = 1;
  for (lanes::SimdTarget target : lanes::supported_simd_targets()) {
    const int width = lanes::simd_target_width(target);
    for (int count : {width, 2 * width}) {
      for (int place : {0, count / 2, count - 1}) {
        SCOPED_TRACE(std::string(lanes::simd_target_name(target)) + " lanes " + std::to_string(count) + " place " +
                     std::to_string(place));
        std::vector<ControllerSpec> specs = random_specs(count, seed++);
        specs[static_cast<std::size_t>(place)] = theta;
        const std::vector<RunResult> r = lane_runs(x, specs, {}, on(target, count), false);
        expect_identical(r[static_cast<std::size_t>(place)], reference);
      }
    }
  }
}

// Twelve θ (some stop early) with per-θ bounds through 4 lanes with refilling (lanes start at
// different ticks), in waves, and each alone; and on two threads at once.
TEST(LanesExactness, RefillingWavesAloneAndThreadsGiveTheSameBits) {
  const Experiment& x = experiment();
  const std::vector<ControllerSpec> specs = random_specs(12, 77);
  std::vector<double> bounds(specs.size(), std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < bounds.size(); k += 3) bounds[k] = 40.0;
  const LaneOptions four = on(lanes::best_simd_target(), 4);
  const std::vector<RunResult> refilled = lane_runs(x, specs, bounds, four, true);
  const std::vector<RunResult> waves = lane_runs(x, specs, bounds, four, false);
  int early = 0;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    SCOPED_TRACE("theta " + std::to_string(k));
    expect_identical(refilled[k], waves[k]);
    expect_identical(refilled[k], lane_runs(x, {specs[k]}, {bounds[k]}).front());
    early += refilled[k].ok() ? 0 : 1;
    if (refilled[k].truncated()) {
      EXPECT_GT(refilled[k].J, bounds[k]);
    }
  }
  EXPECT_GE(early, 2) << "some runs should stop early, so that refilled lanes run out of step";
  std::vector<RunResult> a, b;
  std::thread ta([&] { a = lane_runs(x, specs, bounds, four); });
  std::thread tb([&] { b = lane_runs(x, specs, bounds, four); });
  ta.join();
  tb.join();
  for (std::size_t k = 0; k < specs.size(); ++k) {
    expect_identical(a[k], refilled[k]);
    expect_identical(b[k], refilled[k]);
  }
}

TEST(LanesExactness, RefillingKeepsTheLanesBusy) {
  const Experiment& x = experiment();
  const std::vector<ControllerSpec> specs = random_specs(16, 5);
  std::vector<double> bounds(specs.size(), 30.0);
  double idle[2];
  for (bool refill : {false, true}) {
    LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, specs.front(),
                    on(lanes::best_simd_target(), 4));
    lanes::run_all(batch, specs, bounds, refill);
    ASSERT_GT(batch.lane_ticks(), 0);
    EXPECT_LE(batch.busy_lane_ticks(), batch.lane_ticks());
    idle[refill] = 1.0 - static_cast<double>(batch.busy_lane_ticks()) / static_cast<double>(batch.lane_ticks());
  }
  EXPECT_LT(idle[1], idle[0]) << "refilling should waste fewer lane-ticks";
}

// The tick loop (advance) never allocates. A refill (load of a freed lane) validates the θ and
// designs its fractional filters, which allocates a fixed handful of blocks per θ — once per
// evaluation of 10^4–10^5 ticks, never per tick; the test pins that it stays a per-θ constant.
TEST(LanesExactness, TheTickLoopDoesNotAllocateAndARefillCostsAConstant) {
  const Experiment& x = experiment();
  const std::vector<ControllerSpec> specs = random_specs(20, 3);
  for (lanes::SimdTarget target : lanes::supported_simd_targets()) {
    LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, specs.front(), on(target, 8));
    std::size_t next = 0;
    for (int l = 0; l < batch.lanes(); ++l) batch.load(l, specs[next++], 40.0);  // bounded: early stops
    long tick_allocations = 0;
    std::vector<long> per_refill;
    while (batch.busy_lanes() > 0) {
      test::AllocationCount count;
      const std::vector<int>& done = batch.advance();
      tick_allocations += count.stop();
      for (int lane : done) {
        batch.take(lane);  // the result (its reason string) is the caller's
        if (next < specs.size()) {
          test::AllocationCount refill;
          batch.load(lane, specs[next++], 40.0);
          per_refill.push_back(refill.stop());
        }
      }
    }
    EXPECT_EQ(tick_allocations, 0) << lanes::simd_target_name(target);
    ASSERT_EQ(per_refill.size(), specs.size() - static_cast<std::size_t>(batch.lanes())) << "refills";
    for (long a : per_refill) {
      EXPECT_EQ(a, per_refill.front()) << "a refill's allocations depend on nothing but the law's shape";
      EXPECT_LE(a, 64);
    }
  }
}

TEST(LanesExactness, RefusesWhatItDoesNotSimulate) {
  const Experiment& x = experiment();
  const ControllerSpec& spec = x.controllers.at(Law::rbf_iitsmc);
  ControllerSpec gl = spec;
  std::get<RbfIitsmcParams>(gl.params).fractional.method = "grunwald_letnikov";
  try {
    LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, gl);
    ADD_FAILURE() << "Grünwald–Letnikov accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scalar path only"), std::string::npos) << e.what();
  }
  PlantSettings ode = x.plant;
  ode.kind = PlantKind::ode;
  EXPECT_THROW(LaneBatch(x.nominal, x.true_model, x.scenario, ode, x.metrics, x.cost, spec), std::invalid_argument);
  LaneOptions bad;
  bad.target = "avx3";
  EXPECT_THROW(LaneBatch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, spec, bad),
               std::invalid_argument);
  LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, spec);
  EXPECT_THROW(batch.take(0), std::logic_error);
  batch.load(0, spec);
  EXPECT_THROW(batch.load(0, spec), std::invalid_argument) << "busy lane";
  ControllerSpec other = spec;
  std::get<RbfIitsmcParams>(other.params).rbf.nodes = 5;
  EXPECT_THROW(batch.load(1, other), std::invalid_argument) << "another RBF shape";
  EXPECT_THROW(batch.load(1, x.controllers.at(Law::itsmc)), std::invalid_argument) << "another law";
  ControllerSpec invalid = spec;
  std::get<RbfIitsmcParams>(invalid.params).mu = 1.5;
  EXPECT_THROW(batch.load(1, invalid), std::invalid_argument);
  EXPECT_STREQ(batch.target_name(), lanes::simd_target_name(lanes::best_simd_target()));
}

}  // namespace
}  // namespace armtune
