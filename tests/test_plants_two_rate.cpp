// Tests of the two-rate (Slotine–Li) inverse dynamics, tau = M(q) a + C(q,dq) v + G(q) (method.md §1.6,
// §3.1 τ_eq), against the separately computed mass matrix, Christoffel matrix and gravity, and
// against its two special cases (v = dq: classical RNEA; a = 0 without gravity: C·v); and the
// contract of forward dynamics' LDLᵀ solve that the plant relies on (not positive definite →
// std::runtime_error, a NaN state → NaN, no throw), and that neither allocates.
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "arm_fixtures.hpp"
#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/dynamics.hpp"

namespace armtune {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

std::vector<ArmModel> arms() {
  std::vector<ArmModel> out;
  unsigned seed = 31;
  for (int n : {1, 3, 6, 7}) out.push_back(test::random_arm(n, seed++));
  ArmModel ur3 = test::ur3_nominal();  // with armature and tilted gravity: every term is live
  ur3.armature << 0.02, 0.02, 0.01, 0.003, 0.003, 0.001;
  ur3.gravity = Vector3d(1.0, -2.0, -9.5);
  out.push_back(ur3);
  return out;
}

using test::random_vector;

// max |x − y| relative to the size of the terms that make up y
double rel_error(const VectorXd& x, const VectorXd& y, double scale) {
  return (x - y).cwiseAbs().maxCoeff() / scale;
}

TEST(TwoRateDynamics, EqualsMassTimesAPlusCoriolisTimesVPlusGravity) {
  std::mt19937 gen(17);
  for (const ArmModel& m : arms()) {
    const int n = m.dof();
    ArmData d(m);
    for (int sample = 0; sample < 10; ++sample) {
      const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0),
                     v = random_vector(gen, n, 2.0), a = random_vector(gen, n, 5.0);
      const VectorXd tau = inverse_dynamics_two_rate(m, d, q, dq, v, a);
      const MatrixXd M = mass_matrix(m, d, q);
      const MatrixXd C = coriolis_matrix(m, d, q, dq);
      const VectorXd G = gravity(m, d, q);
      const VectorXd Ma = M * a, Cv = C * v;
      const double scale =
          Ma.cwiseAbs().maxCoeff() + Cv.cwiseAbs().maxCoeff() + G.cwiseAbs().maxCoeff() + 1e-300;
      EXPECT_LT(rel_error(tau, Ma + Cv + G, scale), 1e-12) << m.name << " n=" << n;
    }
  }
}

TEST(TwoRateDynamics, ReducesToRneaAndToCoriolisTimes) {
  std::mt19937 gen(19);
  for (const ArmModel& m : arms()) {
    const int n = m.dof();
    ArmData d(m);
    ArmModel weightless = m;
    weightless.gravity.setZero();
    for (int sample = 0; sample < 5; ++sample) {
      const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0),
                     v = random_vector(gen, n, 2.0), a = random_vector(gen, n, 5.0);
      const VectorXd rnea = inverse_dynamics(m, d, q, dq, a);
      const VectorXd two_rate_same = inverse_dynamics_two_rate(m, d, q, dq, dq, a);
      const double s1 = rnea.cwiseAbs().maxCoeff() + 1e-300;
      EXPECT_LT(rel_error(two_rate_same, rnea, s1), 1e-12) << m.name << " n=" << n;
      const VectorXd cv = coriolis_times(m, d, q, dq, v);
      const VectorXd two_rate_cv = inverse_dynamics_two_rate(weightless, d, q, dq, v, VectorXd::Zero(n));
      const double s2 = cv.cwiseAbs().maxCoeff() + 1e-300;
      EXPECT_LT(rel_error(two_rate_cv, cv, s2), 1e-12) << m.name << " n=" << n;
    }
  }
}

// The sliding-mode laws' identity: M a + C(q,dq)(dq − s) + G = RNEA(q, dq, a) − C(q,dq) s.
TEST(TwoRateDynamics, MatchesRneaMinusCoriolisOfSurface) {
  std::mt19937 gen(23);
  const ArmModel m = test::ur3_nominal();
  ArmData d(m);
  for (int sample = 0; sample < 10; ++sample) {
    const VectorXd q = random_vector(gen, 6, kPi), dq = random_vector(gen, 6, 2.0),
                   s = random_vector(gen, 6, 0.5), a = random_vector(gen, 6, 5.0);
    const VectorXd dq_r = dq - s;
    const VectorXd tau = inverse_dynamics_two_rate(m, d, q, dq, dq_r, a);
    const VectorXd rnea = inverse_dynamics(m, d, q, dq, a);
    const VectorXd ref = rnea - coriolis_times(m, d, q, dq, s);
    EXPECT_LT(rel_error(tau, ref, rnea.cwiseAbs().maxCoeff() + 1e-300), 1e-12);
  }
}

TEST(TwoRateDynamics, SizeMismatchesThrow) {
  const ArmModel m = test::ur3_nominal();
  ArmData d(m);
  const VectorXd v6 = VectorXd::Zero(6), v5 = VectorXd::Zero(5);
  EXPECT_THROW(inverse_dynamics_two_rate(m, d, v5, v6, v6, v6), std::invalid_argument);
  EXPECT_THROW(inverse_dynamics_two_rate(m, d, v6, v5, v6, v6), std::invalid_argument);
  EXPECT_THROW(inverse_dynamics_two_rate(m, d, v6, v6, v5, v6), std::invalid_argument);
  EXPECT_THROW(inverse_dynamics_two_rate(m, d, v6, v6, v6, v5), std::invalid_argument);
}

TEST(TwoRateDynamics, TwoRateAndForwardDynamicsDoNotAllocate) {
  for (const ArmModel& m : arms()) {
    const int n = m.dof();
    ArmData d(m);
    std::mt19937 gen(29);
    const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0),
                   v = random_vector(gen, n, 2.0), a = random_vector(gen, n, 5.0);
    double sink = 0.0;
    const test::AllocationCount count;
    for (int rep = 0; rep < 3; ++rep) {
      sink += inverse_dynamics_two_rate(m, d, q, dq, v, a)[0];
      sink += forward_dynamics(m, d, q, dq, a)[0];
    }
    EXPECT_EQ(count.count(), 0) << m.name << " n=" << n;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

// The fixed-size (n = 6) and general solve paths: not positive definite throws, NaN propagates.
TEST(TwoRateDynamics, ForwardDynamicsRejectsIndefiniteMassAndPropagatesNan) {
  for (int n : {6, 3}) {
    ArmModel m = n == 6 ? test::ur3_nominal() : test::random_arm(n, 41);
    ArmData d(m);
    const VectorXd q = VectorXd::Constant(n, 0.3), dq = VectorXd::Constant(n, 0.1), tau = VectorXd::Zero(n);
    EXPECT_NO_THROW(forward_dynamics(m, d, q, dq, tau));
    ArmModel bad = m;
    bad.links.back().mass = -50.0;  // the last joint's inertia becomes negative
    bad.links.back().inertia *= -1.0;
    EXPECT_THROW(forward_dynamics(bad, d, q, dq, tau), std::runtime_error) << "n=" << n;
    VectorXd q_nan = q;
    q_nan[0] = std::numeric_limits<double>::quiet_NaN();
    VectorXd ddq;
    EXPECT_NO_THROW(ddq = forward_dynamics(m, d, q_nan, dq, tau)) << "n=" << n;
    EXPECT_FALSE(ddq.allFinite()) << "n=" << n;
  }
}

}  // namespace
}  // namespace armtune
