// Tests of the plant-side loads (method.md §1.3: friction, disturbance, impacts) and of the analytic
// plant: closed-form solutions, energy conservation, convergence order, no allocation.
// This TU only: set_is_malloc_allowed(false) then traps Eigen allocations made in inline code here
// (it acts through eigen_assert, so only in builds without NDEBUG). The library is compiled
// without it, so the counter of alloc_counter.hpp (malloc family and operator new) counts every
// allocation in any build.
#define EIGEN_RUNTIME_NO_MALLOC

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <stdexcept>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "arm_fixtures.hpp"
#include "armtune/plants/analytic_plant.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/plants/plant.hpp"

namespace armtune {
namespace {

using Eigen::VectorXd;

VectorXd vec(std::initializer_list<double> x) {
  VectorXd v(static_cast<Eigen::Index>(x.size()));
  Eigen::Index i = 0;
  for (double e : x) v[i++] = e;
  return v;
}

ArmModel three_link_with_friction() {
  ArmModel m = test::random_arm(3, 21);
  m.friction.coulomb = vec({0.8, 0.5, 0.1});
  m.friction.viscous = vec({0.3, 0.2, 0.05});
  m.friction.static_ = vec({1.0, 0.6, 0.2});
  m.friction.smoothing = 1e-3;
  m.friction.stribeck_velocity = 0.01;
  return m;
}

// Expected values worked out by hand (tanh(2) = 0.96402758..., exp(−0.04) = 0.96078944...,
// tanh(−10) = −0.99999999588...):
//   joint 0: 0.8·tanh(2) + 0.3·0.002 = 0.7718220640606536,
//            + (1.0 − 0.8)·exp(−(0.2)²)·tanh(2) = 0.9570675676583367 with Stribeck;
//   joint 1: 0.5·tanh(−10) − 0.2·0.01 = −0.5019999979388463, −0.5387879419043393 with Stribeck;
//   joint 2: dq = 0 → 0.
TEST(ExternalTorque, FrictionMatchesHandComputedValues) {
  ArmModel m = three_link_with_friction();
  PlantLoads loads;
  loads.friction = true;
  const VectorXd dq = vec({0.002, -0.01, 0.0});
  VectorXd out(3);
  external_torque(m, loads, 0.7, dq, out);
  EXPECT_NEAR(out[0], 0.7718220640606536, 1e-15);
  EXPECT_NEAR(out[1], -0.5019999979388463, 1e-15);
  EXPECT_EQ(out[2], 0.0);
  m.friction.stribeck = true;
  external_torque(m, loads, 0.7, dq, out);
  EXPECT_NEAR(out[0], 0.9570675676583367, 1e-15);
  EXPECT_NEAR(out[1], -0.5387879419043393, 1e-15);
  EXPECT_EQ(out[2], 0.0);
  // friction off → nothing
  loads.friction = false;
  external_torque(m, loads, 0.7, dq, out);
  EXPECT_EQ(out.cwiseAbs().maxCoeff(), 0.0);
}

// A = (1, 0.5, 0.05), ω = (2, 3, 4), φ = (0, 0.5, −1), t = 0.3:
//   sin(0.6) = 0.5646424733950354, 0.5·sin(1.4) = 0.4927248649942301, 0.05·sin(0.2) = 0.009933466539753058.
// Impacts: a lasting step (5, 2, 0.2) from t = 5 and a pulse (1, 1, 1) on [1, 1.1).
TEST(ExternalTorque, DisturbanceAndImpactsAtChosenTimes) {
  const ArmModel m = three_link_with_friction();
  PlantLoads loads;
  loads.disturbance.amplitude = vec({1.0, 0.5, 0.05});
  loads.disturbance.omega = vec({2.0, 3.0, 4.0});
  loads.disturbance.phase = vec({0.0, 0.5, -1.0});
  const VectorXd dq = vec({3.0, -2.0, 1.0});  // irrelevant without friction
  VectorXd out(3);
  external_torque(m, loads, 0.3, dq, out);
  EXPECT_NEAR(out[0], 0.5646424733950354, 1e-15);
  EXPECT_NEAR(out[1], 0.4927248649942301, 1e-15);
  EXPECT_NEAR(out[2], 0.009933466539753058, 1e-15);

  loads.disturbance.amplitude.resize(0);  // impacts only
  Impact step;
  step.time = 5.0;
  step.amplitude = vec({5.0, 2.0, 0.2});
  Impact pulse;
  pulse.time = 1.0;
  pulse.duration = 0.1;
  pulse.amplitude = vec({1.0, 1.0, 1.0});
  loads.disturbance.impacts = {step, pulse};
  auto at = [&](double t) {
    external_torque(m, loads, t, dq, out);
    return VectorXd(out);
  };
  EXPECT_EQ(at(0.999), vec({0, 0, 0}));
  EXPECT_EQ(at(1.0), vec({1, 1, 1}));
  EXPECT_EQ(at(1.0999), vec({1, 1, 1}));
  EXPECT_EQ(at(1.1), vec({0, 0, 0}));  // the pulse interval is half-open
  EXPECT_EQ(at(4.999), vec({0, 0, 0}));
  EXPECT_EQ(at(5.0), vec({5, 2, 0.2}));
  EXPECT_EQ(at(60.0), vec({5, 2, 0.2}));  // a lasting step stays

  // friction, disturbance and impacts add up
  loads.friction = true;
  loads.disturbance.amplitude = vec({1.0, 0.5, 0.05});
  const VectorXd sum = at(5.5);
  VectorXd f(3), d(3);
  PlantLoads only_friction;
  only_friction.friction = true;
  external_torque(m, only_friction, 5.5, dq, f);
  PlantLoads only_dist = loads;
  only_dist.friction = false;
  external_torque(m, only_dist, 5.5, dq, d);
  EXPECT_LT((sum - f - d).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ExternalTorque, RejectsBadSizes) {
  const ArmModel m = three_link_with_friction();
  PlantLoads loads;
  loads.disturbance.amplitude = vec({1.0, 0.5, 0.05});
  loads.disturbance.omega = vec({2.0, 3.0});
  VectorXd out(3);
  const VectorXd dq = VectorXd::Zero(3);
  EXPECT_THROW(external_torque(m, loads, 0.0, dq, out), std::invalid_argument);
  loads.disturbance.omega = vec({2.0, 3.0, 4.0});
  EXPECT_NO_THROW(external_torque(m, loads, 0.0, dq, out));  // empty phase = 0
  VectorXd out2(2);
  EXPECT_THROW(external_torque(m, loads, 0.0, dq, out2), std::invalid_argument);
}

// One link about a vertical axis (no gravity torque): M q̈ = τ − Fv q̇ − A sin(ω t) has the
// closed form used below; a wrong stage time would make the error O(h) instead of O(h³).
ArmModel one_link() {
  DhLink l;
  l.a = 0.3;
  l.mass = 2.0;
  l.com = Eigen::Vector3d(-0.1, 0.0, 0.0);
  l.inertia = test::cylinder_inertia(2.0, 0.03, 0.3, 0);
  ArmModel m = dh_arm({l});
  m.name = "one";
  m.armature = VectorXd::Zero(1);
  m.friction.coulomb = VectorXd::Zero(1);
  m.friction.viscous = VectorXd::Constant(1, 0.05);
  m.friction.static_ = VectorXd::Zero(1);
  return m;
}

TEST(AnalyticPlant, OneLinkMatchesClosedFormUnderDisturbanceAndViscousFriction) {
  const ArmModel m = one_link();
  ArmData d(m);
  const double M = mass_matrix(m, d, VectorXd::Zero(1))(0, 0);
  const double A = 0.3, w = 5.0, q0 = 0.2, v0 = 1.0;
  for (Integrator integ : {Integrator::ode3, Integrator::rk4}) {
    // (a) disturbance only: q = q0 + v0 t + A/(M ω) (sin(ω t)/ω − t)
    PlantLoads loads;
    loads.disturbance.amplitude = VectorXd::Constant(1, A);
    loads.disturbance.omega = VectorXd::Constant(1, w);
    AnalyticPlant plant(m, loads, integ, 1e-3);
    plant.reset(VectorXd::Constant(1, q0), VectorXd::Constant(1, v0));
    plant.advance(VectorXd::Zero(1), 1.0);
    const double t = plant.time();
    EXPECT_NEAR(t, 1.0, 1e-15);
    const double q_ref = q0 + v0 * t + A / (M * w) * (std::sin(w * t) / w - t);
    const double v_ref = v0 + A / (M * w) * (std::cos(w * t) - 1.0);
    EXPECT_NEAR(plant.q()[0], q_ref, 1e-8);
    EXPECT_NEAR(plant.dq()[0], v_ref, 1e-8);
    // (b) viscous friction only: q̇ = v0 e^{−t/τ}, q = q0 + v0 τ (1 − e^{−t/τ}), τ = M / Fv
    PlantLoads fr;
    fr.friction = true;
    AnalyticPlant p2(m, fr, integ, 1e-3);
    p2.reset(VectorXd::Constant(1, q0), VectorXd::Constant(1, v0), 2.0);
    p2.advance(VectorXd::Zero(1), 0.5);
    const double tc = M / 0.05;
    EXPECT_NEAR(p2.time(), 2.5, 1e-15);
    EXPECT_NEAR(p2.dq()[0], v0 * std::exp(-0.5 / tc), 1e-10);
    EXPECT_NEAR(p2.q()[0], q0 + v0 * tc * (1.0 - std::exp(-0.5 / tc)), 1e-10);
  }
}

double kinetic_energy(const ArmModel& m, ArmData& d, const VectorXd& q, const VectorXd& dq) {
  return 0.5 * dq.dot(mass_matrix(m, d, q) * dq);
}
double potential_energy(const ArmModel& m, ArmData& d, const VectorXd& q) {
  forward_kinematics(m, d, q);
  double U = 0.0;
  for (int k = 0; k < m.dof(); ++k) U -= m.links[k].mass * m.gravity.dot(d.com[k]);
  return U;
}

// Max relative drift of E = T (+ U) over 2 s at h = 1e-4 s, sampled every 10 ms.
double energy_drift(const ArmModel& m, Integrator integ, bool with_potential) {
  AnalyticPlant plant(m, PlantLoads{}, integ, 1e-4);
  ArmData d(m);
  const VectorXd q0 = vec({0.3, -1.0, 0.8, -0.5, 0.6, 0.2});
  const VectorXd dq0 = vec({0.8, -0.6, 1.0, 1.5, -1.2, 2.0});
  plant.reset(q0, dq0);
  auto energy = [&] {
    double E = kinetic_energy(m, d, plant.q(), plant.dq());
    if (with_potential) E += potential_energy(m, d, plant.q());
    return E;
  };
  const double E0 = energy();
  const double scale = with_potential ? kinetic_energy(m, d, q0, dq0) + std::abs(E0) : E0;
  double drift = 0.0;
  const VectorXd tau = VectorXd::Zero(6);
  for (int i = 0; i < 200; ++i) {
    plant.advance(tau, 0.01);
    drift = std::max(drift, std::abs(energy() - E0) / scale);
  }
  return drift;
}

// Measured (UR3 nominal, q0/dq0 above, 2 s at h = 1e-4 s, max over 10 ms samples): without
// gravity, RK4 kinetic-energy drift 1.1e-14; with gravity, total-energy drift RK4 1.6e-11 and
// ode3 9.9e-09 (relative to T0 + |E0|). The bounds leave a margin of ~30-100×.
TEST(AnalyticPlant, FreeMotionConservesEnergy) {
  ArmModel m = test::ur3_nominal();
  m.gravity.setZero();
  const double drift_free_rk4 = energy_drift(m, Integrator::rk4, false);
  m.gravity = Eigen::Vector3d(0, 0, -9.81);
  const double drift_rk4 = energy_drift(m, Integrator::rk4, true);
  const double drift_ode3 = energy_drift(m, Integrator::ode3, true);
  std::printf("energy drift over 2 s, h = 1e-4: free RK4 %.2e, gravity RK4 %.2e, gravity ode3 %.2e\n",
              drift_free_rk4, drift_rk4, drift_ode3);
  EXPECT_LT(drift_free_rk4, 1e-12);
  EXPECT_LT(drift_rk4, 5e-10);
  EXPECT_LT(drift_ode3, 3e-7);
}

// Error at T = 0.2 s against a fine RK4 run (h = 1e-5), UR3 with gravity, a held torque and a
// time-varying disturbance (so stage times matter). Halving h: ode3 ≈ 8×, RK4 ≈ 16×.
TEST(AnalyticPlant, ConvergenceOrderOfOde3AndRk4) {
  const ArmModel m = test::ur3_nominal();
  PlantLoads loads;
  loads.disturbance.amplitude = vec({1.0, 1.0, 0.5, 0.05, 0.05, 0.01});
  loads.disturbance.omega = vec({3.0, 4.0, 5.0, 6.0, 7.0, 8.0});
  loads.disturbance.phase = vec({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  const VectorXd q0 = vec({0.3, -1.0, 0.8, -0.5, 0.6, 0.2});
  const VectorXd dq0 = vec({0.5, -0.4, 0.6, 0.8, -0.7, 1.0});
  const VectorXd tau = vec({2.0, -10.0, -3.0, 0.1, 0.05, 0.01});
  const double T = 0.2;
  auto run = [&](Integrator integ, double h) {
    AnalyticPlant p(m, loads, integ, h);
    p.reset(q0, dq0);
    p.advance(tau, T);
    VectorXd s(12);
    s << p.q(), p.dq();
    return s;
  };
  const VectorXd ref = run(Integrator::rk4, 1e-5);
  auto err = [&](Integrator integ, double h) { return (run(integ, h) - ref).cwiseAbs().maxCoeff(); };
  const double e3a = err(Integrator::ode3, 2e-3), e3b = err(Integrator::ode3, 1e-3);
  const double e4a = err(Integrator::rk4, 4e-3), e4b = err(Integrator::rk4, 2e-3);
  std::printf("ode3 err %.3e -> %.3e (ratio %.2f); rk4 err %.3e -> %.3e (ratio %.2f)\n", e3a, e3b, e3a / e3b, e4a,
              e4b, e4a / e4b);
  EXPECT_GT(e3a / e3b, 5.0);
  EXPECT_LT(e3a / e3b, 12.0);
  EXPECT_GT(e4a / e4b, 10.0);
  EXPECT_LT(e4a / e4b, 24.0);
}

TEST(AnalyticPlant, InterfaceContract) {
  const ArmModel m = test::ur3_nominal();
  std::unique_ptr<Plant> p = make_analytic_plant(m, PlantLoads{}, Integrator::ode3, 1e-4);
  EXPECT_EQ(p->name(), "analytic");
  EXPECT_EQ(p->dof(), 6);
  const VectorXd q0 = vec({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  p->reset(q0, VectorXd::Zero(6), 3.0);
  EXPECT_EQ(p->q(), q0);
  EXPECT_EQ(p->time(), 3.0);
  const VectorXd tau = VectorXd::Zero(6);
  EXPECT_THROW(p->advance(tau, 1.5e-4), std::invalid_argument);  // not a whole number of steps
  EXPECT_THROW(p->advance(tau, 0.0), std::invalid_argument);
  EXPECT_THROW(p->advance(tau, -1e-4), std::invalid_argument);
  EXPECT_THROW(p->advance(VectorXd::Zero(5), 1e-4), std::invalid_argument);
  EXPECT_EQ(p->q(), q0);  // unchanged by the rejected calls
  EXPECT_EQ(p->time(), 3.0);
  p->advance(tau, 3e-4 * (1.0 + 1e-12));  // within the 1e-9 relative tolerance
  EXPECT_NEAR(p->time(), 3.0003, 1e-12);
  EXPECT_NE(p->q(), q0);  // gravity pulls
  for (int i = 0; i < 1000; ++i) p->advance(tau, 1e-4);
  EXPECT_NEAR(p->time(), 3.1003, 1e-12);  // no accumulated drift of the clock
  EXPECT_THROW(p->reset(VectorXd::Zero(5), VectorXd::Zero(6)), std::invalid_argument);
  EXPECT_THROW(make_analytic_plant(m, PlantLoads{}, Integrator::rk4, 0.0), std::invalid_argument);
  // a non-finite state propagates instead of throwing (the closed loop detects divergence)
  p->reset(VectorXd::Constant(6, std::nan("")), VectorXd::Zero(6));
  EXPECT_NO_THROW(p->advance(tau, 1e-4));
  EXPECT_FALSE(p->q().allFinite());
}

TEST(AnalyticPlant, AdvanceDoesNotAllocate) {
  ArmModel m = test::ur3_nominal();
  PlantLoads loads;
  loads.friction = true;
  m.friction.stribeck = true;
  loads.disturbance.amplitude = vec({1.0, 1.0, 0.5, 0.05, 0.05, 0.01});
  loads.disturbance.omega = VectorXd::Constant(6, 2.0);
  loads.disturbance.phase = VectorXd::Zero(6);
  Impact imp;
  imp.time = 0.001;
  imp.amplitude = vec({5, 5, 2, 0.2, 0.2, 0.05});
  loads.disturbance.impacts.push_back(imp);
  for (Integrator integ : {Integrator::ode3, Integrator::rk4}) {
    AnalyticPlant plant(m, loads, integ, 1e-5);
    plant.reset(VectorXd::Constant(6, 0.1), VectorXd::Zero(6));
    const VectorXd tau = vec({1.0, -5.0, -2.0, 0.0, 0.0, 0.0});
    const long before = test::heap_allocations();
    Eigen::internal::set_is_malloc_allowed(false);
    for (int i = 0; i < 20; ++i) plant.advance(tau, 1e-4);
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_EQ(test::heap_allocations() - before, 0);
    EXPECT_TRUE(plant.q().allFinite());
  }
}

}  // namespace
}  // namespace armtune
