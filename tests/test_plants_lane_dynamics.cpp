// The lane-batched dynamics and plant (plants/lanes, method.md §1.5–1.10) against the scalar
// implementation of dynamics.cpp / analytic_plant.cpp (a different Newton–Euler recursion and
// DH frames instead of joint placements), on the UR3 and random arms of 1, 2, 3, 5 and 7 links,
// for every SIMD target this CPU runs; and the exactness the closed loop relies on: a lane's
// result does not depend on its neighbours (even non-finite or huge ones) nor on the target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "alloc_counter.hpp"
#include "arm_fixtures.hpp"
#include "armtune/plants/analytic_plant.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/plants/lanes/lane_dynamics.hpp"
#include "armtune/plants/lanes/lane_plant.hpp"

namespace armtune::lanes {
namespace {

using Eigen::VectorXd;

// Lane arrays of n slots for q, dq, v (= ddq or the second rate) and a.
struct States {
  LaneBuffer q, dq, v, a;
  States(int n, int width) : q(n, width), dq(n, width), v(n, width), a(n, width) {}
  VectorXd lane(const LaneBuffer& b, int l) const {
    VectorXd x(static_cast<Eigen::Index>(b.slots()));
    for (std::size_t i = 0; i < b.slots(); ++i) x[static_cast<Eigen::Index>(i)] = b.at(i, l);
    return x;
  }
};

void randomise(States& s, std::mt19937& gen, int lane) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < s.q.slots(); ++i) {
    s.q.at(i, lane) = 3.0 * u(gen);
    s.dq.at(i, lane) = 2.0 * u(gen);
    s.v.at(i, lane) = 4.0 * u(gen);
    s.a.at(i, lane) = 1.5 * u(gen);
  }
}

VectorXd lane_of(const double* slots, int n, int width, int lane) {
  VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = slots[i * width + lane];
  return x;
}

void expect_close(const VectorXd& got, const VectorXd& want, double tol, const char* what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  const double scale = std::max(1.0, want.cwiseAbs().maxCoeff());
  EXPECT_LE((got - want).cwiseAbs().maxCoeff(), tol * scale)
      << what << "\n got " << got.transpose() << "\nwant " << want.transpose();
}

std::vector<ArmModel> arms() {
  std::vector<ArmModel> out = {test::ur3_nominal()};
  unsigned seed = 11;
  for (int n : {1, 2, 3, 5, 7}) out.push_back(test::random_arm(n, seed++));
  // Arms no DH table describes: every placement and axis kind, placed inertial frames.
  for (int n : {1, 2, 3, 6, 7})
    for (unsigned s : {3u, 11u}) out.push_back(test::random_placed_arm(n, s));
  return out;
}

TEST(LaneDynamics, AgreesWithTheScalarDynamicsOnEveryArmAndTarget) {
  for (const ArmModel& model : arms()) {
    const int n = model.dof();
    const LaneArm arm = lane_arm(model);
    ArmData data(model);
    for (SimdTarget target : supported_simd_targets()) {
      SCOPED_TRACE(std::string(simd_target_name(target)) + ", n = " + std::to_string(n));
      const DynamicsKernels& k = dynamics_kernels(target);
      const int W = k.width;
      DynamicsWork work(n, W);
      const DynamicsView& w = work.view();
      States s(n, W);
      std::mt19937 gen(5);
      for (int l = 0; l < W; ++l) randomise(s, gen, l);
      k.forward_kinematics(arm.view(), w, s.q.data());
      for (int l = 0; l < W; ++l) {
        forward_kinematics(model, data, s.lane(s.q, l));
        for (int j = 0; j < n; ++j)
          for (int c = 0; c < 3; ++c) {
            EXPECT_NEAR(w.axis[(3 * j + c) * W + l], data.joint_axis[j][c], 1e-14);
            EXPECT_NEAR(w.point[(3 * j + c) * W + l], data.joint_origin[j][c], 1e-14);
            EXPECT_NEAR(w.com[(3 * j + c) * W + l], data.com[j][c], 1e-14);
          }
      }
      k.inverse_dynamics(arm.view(), w, s.q.data(), s.dq.data(), s.v.data());
      for (int l = 0; l < W; ++l)
        expect_close(lane_of(w.tau, n, W, l),
                     inverse_dynamics(model, data, s.lane(s.q, l), s.lane(s.dq, l), s.lane(s.v, l)), 1e-12, "RNEA");
      k.inverse_dynamics_two_rate(arm.view(), w, s.q.data(), s.dq.data(), s.v.data(), s.a.data());
      for (int l = 0; l < W; ++l)
        expect_close(
            lane_of(w.tau, n, W, l),
            inverse_dynamics_two_rate(model, data, s.lane(s.q, l), s.lane(s.dq, l), s.lane(s.v, l), s.lane(s.a, l)),
            1e-12, "two-rate");
      k.mass_matrix(arm.view(), w, s.q.data());
      for (int l = 0; l < W; ++l) {
        const Eigen::MatrixXd& M = mass_matrix(model, data, s.lane(s.q, l));
        for (int i = 0; i < n; ++i)
          for (int j = 0; j < n; ++j) {
            EXPECT_NEAR(w.M[(i + j * n) * W + l], M(i, j), 1e-12 * M.cwiseAbs().maxCoeff());
            EXPECT_EQ(w.M[(i + j * n) * W + l], w.M[(j + i * n) * W + l]) << "symmetric";
          }
      }
      k.forward_dynamics(arm.view(), w, s.q.data(), s.dq.data(), s.a.data());
      for (int l = 0; l < W; ++l)
        expect_close(lane_of(w.ddq, n, W, l),
                     forward_dynamics(model, data, s.lane(s.q, l), s.lane(s.dq, l), s.lane(s.a, l)), 1e-10, "FD");
    }
  }
}

// Forward dynamics of lane 0's state, wherever it sits and whatever its neighbours hold
// (random, huge angles beyond xsimd's small-argument reduction, NaN, infinity): same bits on
// every target.
TEST(LaneDynamics, ALaneIgnoresItsNeighboursAndTheTarget) {
  const ArmModel model = test::random_arm(5, 3);
  const int n = model.dof();
  const LaneArm arm = lane_arm(model);
  std::mt19937 gen(9);
  States ref(n, 1);
  randomise(ref, gen, 0);
  std::vector<double> first;
  const double odd[] = {1e3, -7e5, 3e8, std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()};
  for (SimdTarget target : supported_simd_targets()) {
    const DynamicsKernels& k = dynamics_kernels(target);
    const int W = k.width;
    DynamicsWork work(n, W);
    for (int place = 0; place < W; ++place)
      for (int trial = 0; trial < 4; ++trial) {
        States s(n, W);
        for (int l = 0; l < W; ++l) randomise(s, gen, l);
        for (int l = 0; l < W && trial > 0; ++l)
          if (l != place) s.q.at(static_cast<std::size_t>(l % n), l) = odd[(trial + l) % 5];
        for (std::size_t i = 0; i < s.q.slots(); ++i) {
          s.q.at(i, place) = ref.q.at(i, 0);
          s.dq.at(i, place) = ref.dq.at(i, 0);
          s.a.at(i, place) = ref.a.at(i, 0);
        }
        k.forward_dynamics(arm.view(), work.view(), s.q.data(), s.dq.data(), s.a.data());
        std::vector<double> got(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) got[static_cast<std::size_t>(i)] = work.view().ddq[i * W + place];
        if (first.empty()) first = got;
        ASSERT_EQ(std::memcmp(got.data(), first.data(), sizeof(double) * got.size()), 0)
            << simd_target_name(target) << " lane " << place << " trial " << trial;
      }
  }
}

PlantLoads paper_like_loads(int n) {
  PlantLoads loads;
  loads.friction = true;
  loads.disturbance.amplitude = VectorXd::LinSpaced(n, 1.0, 0.1);
  loads.disturbance.omega = VectorXd::Constant(n, 3.14159);
  loads.disturbance.phase = VectorXd::LinSpaced(n, 0.0, 1.0);
  Impact step;
  step.time = 0.0013;
  step.amplitude = VectorXd::Constant(n, 2.0);
  Impact pulse;
  pulse.time = 0.0004;
  pulse.duration = 0.0003;
  pulse.amplitude = VectorXd::Constant(n, -1.0);
  loads.disturbance.impacts = {pulse, step};
  return loads;
}

// Twenty control periods of two plant steps each, lanes starting at different plant steps (the
// per-lane clocks of a refilled batch) across the pulse and the step impact, against
// AnalyticPlant from the same state. h = 2^-13 s keeps every step time exact in both clocks.
TEST(LanePlant, AgreesWithTheAnalyticPlantForBothIntegratorsAndPerLaneClocks) {
  for (bool rk4 : {false, true})
    for (bool stribeck : {false, true}) {
      ArmModel model = test::ur3_nominal();
      model.friction.stribeck = stribeck;
      model.friction.smoothing = 1e-2;
      const int n = model.dof();
      const PlantLoads loads = paper_like_loads(n);
      PlantSettings settings;
      settings.integrator = rk4 ? Integrator::rk4 : Integrator::ode3;
      settings.step = std::ldexp(1.0, -13);
      const double period = 2.0 * settings.step;
      const LanePlantModel plant(model, loads, settings, period);
      AnalyticPlant scalar(model, loads, settings.integrator, settings.step);
      for (SimdTarget target : supported_simd_targets()) {
        SCOPED_TRACE(std::string(simd_target_name(target)) + (rk4 ? " rk4" : " ode3"));
        const PlantKernels& k = plant_kernels(target);
        const int W = k.width;
        LanePlantWork work(n, W);
        States s(n, W);
        std::mt19937 gen(2);
        LaneBuffer step(1, W);
        for (int l = 0; l < W; ++l) {
          randomise(s, gen, l);
          step.at(0, l) = 2.0 * l;  // lane l starts l ticks later in its own time
        }
        std::vector<VectorXd> q0, dq0;
        for (int l = 0; l < W; ++l) {
          q0.push_back(s.lane(s.q, l));
          dq0.push_back(s.lane(s.dq, l));
        }
        for (int tick = 0; tick < 20; ++tick) {
          k.advance(plant.view(), work.view(), s.q.data(), s.dq.data(), s.a.data(), step.data());
          for (int l = 0; l < W; ++l) step.at(0, l) += 2.0;
        }
        for (int l = 0; l < W; ++l) {
          scalar.reset(q0[static_cast<std::size_t>(l)], dq0[static_cast<std::size_t>(l)], period * l);
          for (int tick = 0; tick < 20; ++tick) scalar.advance(s.lane(s.a, l), period);
          expect_close(s.lane(s.q, l), scalar.q(), 1e-11, "q");
          expect_close(s.lane(s.dq, l), scalar.dq(), 1e-9, "dq");
        }
      }
    }
}

TEST(LanePlant, KernelsDoNotAllocate) {
  const ArmModel model = test::ur3_nominal();
  const int n = model.dof();
  PlantSettings settings;
  const LanePlantModel plant(model, paper_like_loads(n), settings, 1e-4);
  for (SimdTarget target : supported_simd_targets()) {
    const PlantKernels& pk = plant_kernels(target);
    const DynamicsKernels& dk = dynamics_kernels(target);
    LanePlantWork work(n, pk.width);
    States s(n, pk.width);
    std::mt19937 gen(1);
    for (int l = 0; l < pk.width; ++l) randomise(s, gen, l);
    LaneBuffer step(1, pk.width);
    test::AllocationCount count;
    for (int i = 0; i < 100; ++i) {
      pk.advance(plant.view(), work.view(), s.q.data(), s.dq.data(), s.a.data(), step.data());
      dk.inverse_dynamics_two_rate(plant.view().arm, work.view().dyn, s.q.data(), s.dq.data(), s.v.data(), s.a.data());
    }
    EXPECT_EQ(count.stop(), 0) << simd_target_name(target);
  }
}

TEST(LaneTargets, NamesParseAndTheBestIsSupported) {
  for (SimdTarget t : {SimdTarget::sse2, SimdTarget::avx2, SimdTarget::avx512})
    EXPECT_EQ(parse_simd_target(simd_target_name(t)), t);
  EXPECT_THROW(parse_simd_target("avx3"), std::invalid_argument);
  EXPECT_TRUE(simd_target_supported(SimdTarget::sse2));
  EXPECT_TRUE(simd_target_supported(best_simd_target()));
  EXPECT_EQ(simd_target_width(best_simd_target()), dynamics_kernels(best_simd_target()).width);
}

}  // namespace
}  // namespace armtune::lanes
