// The lane kernel on arms no DH table describes (method.md §1.1): random joint placements with
// x, y, −z and unaligned axes and placed inertial frames, and the UR3 read from its URDF
// (configs/ur3-urdf.toml). Every law's batched run against the scalar ClosedLoop, which works on
// the placements directly: the same status, reason, ticks and t_stop, J within 1e-9 relative.
#include <gtest/gtest.h>

#include "arm_fixtures.hpp"
#include "armtune/plants/lanes/lane_arm.hpp"
#include "lanes_support.hpp"

namespace armtune {
namespace {

using test::lane_runs;
using test::load_short;
using test::scalar_run;

void expect_every_law_agrees(const Experiment& x) {
  for (Law law : all_laws()) {
    SCOPED_TRACE(law_to_string(law));
    const ControllerSpec& spec = x.controllers.at(law);
    const RunResult scalar = scalar_run(x, spec);
    for (const RunResult& r : lane_runs(x, {spec, spec, spec}))
      test::expect_agrees_within_conditioning(x, spec, r, scalar);
  }
}

// The paper scenario's loads and gains on a random placed arm of n links, friction smoothed over
// `smoothing` rad/s.
Experiment placed_arm_experiment(int n, unsigned seed, double smoothing) {
  Experiment x = test::on_arm(load_short("paper.toml", 0.2), test::random_placed_arm(n, seed), 1.1, 0.95);
  x.true_model.friction.smoothing = smoothing;
  x.scenario.loads.disturbance.impacts.clear();
  x.metrics.impact_times = x.scenario.impact_times();
  return x;
}

// These links are light: with friction smoothed over 1e-3 rad/s (FrictionModel's default; the
// shipped UR3 uses 1e-2), friction and the disturbance together make stiff stick phases in which
// one ulp of the initial state q(0) moves the scalar path's own J by 1e-10 to 2.5e-4 — the batched and scalar J then differ by less than
// that spread (4e-8 at n = 1), as two correct implementations rounding differently must. With
// smoother friction the loops are well conditioned and the placements are held to 1e-9.
TEST(LanesArms, RandomPlacedArmsOfOneToSevenLinks) {
  for (int n : {1, 2, 3, 5, 6, 7})
    for (unsigned seed : {3u, 11u}) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", seed " + std::to_string(seed));
      expect_every_law_agrees(placed_arm_experiment(n, seed, 1e-2));
    }
}

TEST(LanesArms, DefaultFrictionWithinTheScenariosOwnSpread) {
  for (int n : {1, 3, 6}) {
    SCOPED_TRACE("n = " + std::to_string(n));
    expect_every_law_agrees(placed_arm_experiment(n, 3u, 1e-3));
  }
}

TEST(LanesArms, Ur3FromItsUrdf) {
  const Experiment x = load_short("ur3-urdf.toml", 0.3);
  ASSERT_TRUE(x.nominal.dh.empty()) << "the URDF arm has no DH table";
  expect_every_law_agrees(x);
}

// Joint axes along x and y become exact permutations; the DH arm's placements keep their bits.
TEST(LanesArms, AlignedAxesAndDhPlacementsAreExact) {
  const ArmModel dh = test::ur3_nominal();
  const lanes::LaneArm a = lanes::lane_arm(dh);
  for (int k = 0; k < dh.dof(); ++k)
    for (int r = 0; r < 3; ++r) {
      EXPECT_EQ(a.translation[3 * k + r], dh.joints[k].placement.translation(r));
      for (int c = 0; c < 3; ++c) EXPECT_EQ(a.rotation[9 * k + 3 * r + c], dh.joints[k].placement.rotation(r, c));
    }
  ArmModel m = test::random_placed_arm(2, 0);  // joint axes x then y (seed 0)
  ASSERT_EQ(m.joints[0].axis_kind, RotationKind::x);
  ASSERT_EQ(m.joints[1].axis_kind, RotationKind::y);
  const lanes::LaneArm b = lanes::lane_arm(m);
  // Joint 0's lane placement is R_0 A_x: its third column is R_0's first, bit for bit.
  for (int r = 0; r < 3; ++r) EXPECT_EQ(b.rotation[3 * r + 2], m.joints[0].placement.rotation(r, 0));
}

}  // namespace
}  // namespace armtune
