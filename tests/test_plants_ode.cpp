// The Open Dynamics Engine plant (method.md §1.11) against known answers and against the
// independent joint-space implementation (AnalyticPlant, dynamics.hpp).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <ode/ode.h>

#include <Eigen/Dense>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <new>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "arm_fixtures.hpp"
#include "armtune/plants/analytic_plant.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/plants/ode_plant.hpp"
#include "armtune/plants/plant.hpp"

// ODE allocations through its own hooks (the C++ and malloc heap: alloc_counter.hpp).
namespace {
std::atomic<long> g_ode_allocs{0};
}  // namespace

namespace armtune {
namespace {

constexpr double kPi = 3.14159265358979323846;

// ODE's own allocator hooks, counting and forwarding to malloc (ODE's default), so memory taken
// before the hooks were installed can still be freed through them.
void* counting_ode_alloc(dsizeint size) {
  g_ode_allocs.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size);
}
void* counting_ode_realloc(void* ptr, dsizeint, dsizeint size) {
  g_ode_allocs.fetch_add(1, std::memory_order_relaxed);
  return std::realloc(ptr, size);
}
void forwarding_ode_free(void* ptr, dsizeint) { std::free(ptr); }

// One link swinging about z0 under gravity along −y: a physical pendulum with pivot–CoM
// distance L, hanging at q = 0 (theta_offset = −π/2).
ArmModel pendulum(double mass, double L, double I_c) {
  DhLink l;
  l.mass = mass;
  l.com = Eigen::Vector3d(L, 0.0, 0.0);
  l.theta_offset = -kPi / 2;
  l.inertia = Eigen::Matrix3d::Identity() * I_c;
  ArmModel m = dh_arm({l});
  m.name = "pendulum";
  m.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
  m.armature = Eigen::VectorXd::Zero(1);
  m.friction.coulomb = Eigen::VectorXd::Zero(1);
  m.friction.viscous = Eigen::VectorXd::Zero(1);
  return m;
}

// The scenario of the agreement test: UR3 friction on, a per-joint sinusoidal disturbance scaled
// to each joint (the amplitudes of method.md §4.5).
PlantLoads friction_and_disturbance() {
  PlantLoads loads;
  loads.friction = true;
  loads.disturbance.amplitude.resize(6);
  loads.disturbance.amplitude << 1.0, 1.0, 0.5, 0.05, 0.05, 0.01;
  loads.disturbance.omega = Eigen::VectorXd::Constant(6, kPi);
  loads.disturbance.phase = Eigen::VectorXd::LinSpaced(6, 0.0, 1.0);
  return loads;
}

// Computed-torque PD law on the analytic (true = nominal) model, gains at the acceleration level:
//   τ = M(q)(q̈_d − Kd ė − Kp e) + C(q,dq) dq + G(q),  q_d = 0.5 sin(πt/2) on every joint.
class ComputedTorque {
 public:
  explicit ComputedTorque(const ArmModel& model)
      : model_(model), data_(model), a_(model.dof()), tau_(model.dof()) {}
  const Eigen::VectorXd& operator()(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    const double w = kPi / 2, kp = 100.0, kd = 20.0;
    const double qd = 0.5 * std::sin(w * t), dqd = 0.5 * w * std::cos(w * t);
    const double ddqd = -0.5 * w * w * std::sin(w * t);
    for (int i = 0; i < model_.dof(); ++i) a_(i) = ddqd - kd * (dq(i) - dqd) - kp * (q(i) - qd);
    tau_.noalias() = mass_matrix(model_, data_, q) * a_;
    tau_ += coriolis_times(model_, data_, q, dq, dq);
    tau_ += gravity(model_, data_, q);
    return tau_;
  }

 private:
  const ArmModel& model_;
  ArmData data_;
  Eigen::VectorXd a_, tau_;
};

// Runs the computed-torque loop (control period = h) on the ODE plant and on the RK4 analytic
// plant, each controlled from its own state, and returns max over time and joints of |Δq|.
double closed_loop_max_dq(const ArmModel& model, const PlantLoads& loads, double h, double horizon,
                          double* seconds = nullptr) {
  OdePlant ode(model, loads, h);
  AnalyticPlant ana(model, loads, Integrator::rk4, h);
  ComputedTorque law_ode(model), law_ana(model);
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(model.dof(), 0.05);  // e(0) = 0.05 rad
  const Eigen::VectorXd dq0 = Eigen::VectorXd::Zero(model.dof());
  ode.reset(q0, dq0);
  ana.reset(q0, dq0);
  const long steps = std::lround(horizon / h);
  double max_dq = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (long k = 0; k < steps; ++k) {
    ode.advance(law_ode(ode.time(), ode.q(), ode.dq()), h);
    ana.advance(law_ana(ana.time(), ana.q(), ana.dq()), h);
    max_dq = std::max(max_dq, (ode.q() - ana.q()).cwiseAbs().maxCoeff());
  }
  if (seconds)
    *seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return max_dq;
}

double closed_loop_max_dq(double h, double horizon, double* seconds = nullptr) {
  return closed_loop_max_dq(test::ur3_nominal(), friction_and_disturbance(), h, horizon, seconds);
}

// Zero torque, gravity on, no loads, from a non-trivial state: max |Δq| over the horizon.
double open_loop_max_dq(double h, double horizon) {
  const ArmModel model = test::ur3_nominal();
  OdePlant ode(model, PlantLoads{}, h);
  AnalyticPlant ana(model, PlantLoads{}, Integrator::rk4, h);
  Eigen::VectorXd q0(6), dq0(6);
  q0 << 0.3, -0.8, 1.0, -0.5, 0.7, 0.2;
  dq0 << 0.2, -0.3, 0.4, 0.5, -0.6, 1.0;
  ode.reset(q0, dq0);
  ana.reset(q0, dq0);
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
  double max_dq = 0.0;
  for (long k = 0, steps = std::lround(horizon / h); k < steps; ++k) {
    ode.advance(tau, h);
    ana.advance(tau, h);
    max_dq = std::max(max_dq, (ode.q() - ana.q()).cwiseAbs().maxCoeff());
  }
  return max_dq;
}

TEST(OdePlant, PendulumPeriodMatchesClosedForm) {
  const double m = 1.0, L = 0.3, I_c = 1e-3, g = 9.81, amp = 0.02, h = 1e-4;
  OdePlant plant(pendulum(m, L, I_c), PlantLoads{}, h);
  plant.reset(Eigen::VectorXd::Constant(1, amp), Eigen::VectorXd::Zero(1));
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(1);
  // Downward zero crossings of q, linearly interpolated; track the amplitude on the way.
  double prev = plant.q()(0), first = 0.0, last = 0.0, peak = 0.0;
  int crossings = 0;
  for (int k = 0; k < 60000; ++k) {
    plant.advance(tau, h);
    const double cur = plant.q()(0);
    peak = std::max(peak, std::abs(cur));
    if (prev > 0.0 && cur <= 0.0) {
      const double tc = plant.time() - h * cur / (cur - prev);
      (crossings == 0 ? first : last) = tc;
      last = tc;
      ++crossings;
    }
    prev = cur;
  }
  ASSERT_GE(crossings, 4);
  const double period = (last - first) / (crossings - 1);
  // Physical pendulum with the finite-amplitude correction T0 (1 + θ0²/16).
  const double expected =
      2 * kPi * std::sqrt((I_c + m * L * L) / (m * g * L)) * (1 + amp * amp / 16);
  EXPECT_NEAR(period / expected, 1.0, 1e-6);
  EXPECT_NEAR(peak, amp, 1e-3 * amp);  // no numerical damping (no damping set, symplectic stepper)
}

TEST(OdePlant, BodiesFollowForwardKinematicsAndCarryTheJointRates) {
  for (const ArmModel& model : {test::ur3_nominal(), test::random_arm(5, 7u), test::random_placed_arm(5, 3u)}) {
    const int n = model.dof();
    OdePlant plant(model, PlantLoads{}, 1e-4);
    ArmData data(model);
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.4, -0.9);
    const Eigen::VectorXd dq = Eigen::VectorXd::LinSpaced(n, -0.7, 1.1);
    plant.reset(q, dq, 0.25);
    EXPECT_DOUBLE_EQ(plant.time(), 0.25);
    EXPECT_LT((plant.q() - q).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((plant.dq() - dq).cwiseAbs().maxCoeff(), 1e-12);  // hinge rates = dq
    forward_kinematics(model, data, q);
    double kinetic = 0.0;
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      EXPECT_LT((plant.body_rotation(i) - data.rotation[k]).cwiseAbs().maxCoeff(), 1e-12) << i;
      EXPECT_LT((plant.body_position(i) - data.com[k]).cwiseAbs().maxCoeff(), 1e-12) << i;
      const Eigen::Vector3d v = plant.body_linear_velocity(i), w = plant.body_angular_velocity(i);
      kinetic +=
          0.5 * model.links[k].mass * v.squaredNorm() + 0.5 * w.dot(data.inertia_world[k] * w);
    }
    // The body velocities are the rigid-body field of dq: same kinetic energy as ½ dqᵀ M dq.
    const double expected = 0.5 * dq.dot(mass_matrix(model, data, q) * dq);
    EXPECT_NEAR(kinetic, expected, 1e-12 * expected);

    // After motion the bodies still sit where forward kinematics puts them at the reported q:
    // the hinge angle, its sign and the reset offset map onto the DH joint variable.
    const Eigen::VectorXd tau = Eigen::VectorXd::Zero(n);
    for (int k = 0; k < 20; ++k) plant.advance(tau, 1e-2);
    EXPECT_GT((plant.q() - q).cwiseAbs().maxCoeff(), 0.05);  // it did move
    forward_kinematics(model, data, plant.q());
    for (int i = 0; i < n; ++i) {
      const auto k = static_cast<size_t>(i);
      EXPECT_LT((plant.body_rotation(i) - data.rotation[k]).cwiseAbs().maxCoeff(), 1e-5) << i;
      EXPECT_LT((plant.body_position(i) - data.com[k]).cwiseAbs().maxCoeff(), 1e-5) << i;
    }
  }
}

// Max |E(t) − E(0)| and max kinetic energy of the UR3 falling freely for 0.5 s (no torque, no
// loads), energies from the analytic model at the ODE plant's (q, dq).
std::pair<double, double> energy_drift(double h) {
  const ArmModel model = test::ur3_nominal();
  OdePlant plant(model, PlantLoads{}, h);
  ArmData data(model);
  Eigen::VectorXd q0(6), dq0(6);
  q0 << 0.3, -0.8, 1.0, -0.5, 0.7, 0.2;
  dq0 << 0.2, -0.3, 0.4, 0.5, -0.6, 1.0;
  double kinetic = 0.0;
  const auto energy = [&](const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
    forward_kinematics(model, data, q);
    double potential = 0.0;
    for (size_t i = 0; i < 6; ++i)
      potential -= model.links[i].mass * model.gravity.dot(data.com[i]);
    kinetic = 0.5 * dq.dot(mass_matrix(model, data, q) * dq);
    return kinetic + potential;
  };
  plant.reset(q0, dq0);
  const double e0 = energy(q0, dq0);
  double worst = 0.0, max_kinetic = 0.0;
  const Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
  for (int k = 0; k < 500; ++k) {
    plant.advance(tau, 1e-3);
    worst = std::max(worst, std::abs(energy(plant.q(), plant.dq()) - e0));
    max_kinetic = std::max(max_kinetic, kinetic);
  }
  return {worst, max_kinetic};
}

TEST(OdePlant, EnergyDriftIsSmallAndFirstOrder) {
  const auto [drift1, kinetic1] = energy_drift(1e-4);
  const auto [drift2, kinetic2] = energy_drift(5e-5);
  std::cout << "[ode energy, free fall 0.5 s] max|E - E0|: h=1e-4 " << drift1 << " J, h=5e-5 "
            << drift2 << " J; max kinetic " << kinetic1 << " J\n";
  RecordProperty("energy_drift_h1e-4_J", std::to_string(drift1));
  RecordProperty("energy_drift_h5e-5_J", std::to_string(drift2));
  EXPECT_LT(drift1, 0.01 * kinetic1);
  EXPECT_GT(drift1 / drift2, 1.5);
  EXPECT_NEAR(kinetic2 / kinetic1, 1.0, 0.01);
}

// Friction on, sinusoidal disturbance, same law on both plants, 2 s. At h = 1e-4 the gap is led by
// joint 6 around its velocity reversal: its smoothed Coulomb friction has slope Fc/eps = 10
// N·m·s/rad on M66 ≈ 1.6e-4 kg·m², i.e. h·λ ≈ 6 — outside the explicit stability range of both
// plants (RK4 alone is then ~2e-4 rad off a 1e-6 s reference on that joint); the other joints
// show the clean first-order gap of ODE's stepper (≈ 1e-4 → 5e-5 rad).
TEST(OdePlant, AgreesWithAnalyticPlantInComputedTorqueLoop) {
  double s1 = 0, s2 = 0;
  const double d1 = closed_loop_max_dq(1e-4, 2.0, &s1);
  const double d2 = closed_loop_max_dq(5e-5, 2.0, &s2);
  std::cout << "[ode vs analytic RK4, computed torque, 2 s] max|dq|: h=1e-4 " << d1 << " rad ("
            << s1 << " s wall), h=5e-5 " << d2 << " (" << s2 << " s)\n";
  RecordProperty("max_dq_h1e-4", std::to_string(d1));
  RecordProperty("max_dq_h5e-5", std::to_string(d2));
  EXPECT_LT(d1, 1e-3);
  EXPECT_GT(d1 / d2, 1.5);  // at least first order: halving h at least about halves the gap
}

// The same loop on a URDF arm that no DH table describes (rpy-rotated joints, an unaligned axis,
// links folded in through fixed joints; its URDF friction on, a disturbance scaled to each
// joint): the ODE bodies and hinges come from the general placements. Same bound as above. The
// friction is smoothed over 0.05 rad/s rather than the side table's default 0.01: with 0.01 the
// light last link (M44 ≈ 2e-4 kg·m², Coulomb 0.05 N·m) gives h·λ ≈ 2.5 at h = 1e-4, past the
// explicit stability limit of ODE's stepper (as joint 6 of the UR3 above), and the h = 1e-4 gap
// is 1.3e-3 rad against 6e-5 at h = 5e-5.
TEST(OdePlant, UrdfArmAgreesWithAnalyticPlantInComputedTorqueLoop) {
  ArmModel model = load_arm(std::string(ARMTUNE_SOURCE_DIR) + "/tests/data/placed_arm.urdf");
  model.friction.smoothing = 0.05;  // see below
  PlantLoads loads;
  loads.friction = true;
  loads.disturbance.amplitude = (Eigen::VectorXd(4) << 0.5, 0.3, 0.1, 0.01).finished();
  loads.disturbance.omega = Eigen::VectorXd::Constant(4, kPi);
  loads.disturbance.phase = Eigen::VectorXd::LinSpaced(4, 0.0, 1.0);
  const double d1 = closed_loop_max_dq(model, loads, 1e-4, 2.0);
  const double d2 = closed_loop_max_dq(model, loads, 5e-5, 2.0);
  std::cout << "[ode vs analytic RK4, placed_arm.urdf, computed torque, 2 s] max|dq|: h=1e-4 " << d1
            << " rad, h=5e-5 " << d2 << "\n";
  RecordProperty("urdf_max_dq_h1e-4", std::to_string(d1));
  EXPECT_LT(d1, 1e-3);
  EXPECT_GT(d1 / d2, 1.5);
}

// The same study at h = 1e-5 (≈ 2–3 s of CPU, so not in the default run):
//   test_plants_ode --gtest_also_run_disabled_tests --gtest_filter='*ConvergenceStudy*'
TEST(OdePlant, DISABLED_ConvergenceStudyDownToTenMicroseconds) {
  const double d2 = closed_loop_max_dq(5e-5, 2.0);
  double s3 = 0;
  const double d3 = closed_loop_max_dq(1e-5, 2.0, &s3);
  std::cout << "[ode vs analytic RK4, computed torque, 2 s] max|dq|: h=5e-5 " << d2
            << " rad, h=1e-5 " << d3 << " (" << s3 << " s wall)\n";
  RecordProperty("max_dq_h1e-5", std::to_string(d3));
  EXPECT_GT(d2 / d3, 3.0);  // five times smaller step: at least 3x smaller gap
  EXPECT_LT(d3, 1e-4);
}

TEST(OdePlant, AgreesWithAnalyticPlantOpenLoopUnderGravity) {
  const double d1 = open_loop_max_dq(1e-4, 0.5);
  const double d2 = open_loop_max_dq(5e-5, 0.5);
  std::cout << "[ode vs analytic RK4, open loop, 0.5 s] max|dq|: h=1e-4 " << d1 << " rad, h=5e-5 "
            << d2 << "\n";
  RecordProperty("open_loop_max_dq_h1e-4", std::to_string(d1));
  RecordProperty("open_loop_max_dq_h5e-5", std::to_string(d2));
  EXPECT_LT(d1, 5e-3);
  EXPECT_GT(d1 / d2, 1.5);
}

// The computed-torque loop on one OdePlant for 0.2 s; every q sample appended to `trace`.
void run_traced(std::vector<double>& trace) {
  const ArmModel model = test::ur3_nominal();
  OdePlant plant(model, friction_and_disturbance(), 1e-4);
  ComputedTorque law(model);
  plant.reset(Eigen::VectorXd::Constant(6, 0.05), Eigen::VectorXd::Zero(6));
  for (int k = 0; k < 2000; ++k) {
    plant.advance(law(plant.time(), plant.q(), plant.dq()), 1e-4);
    trace.insert(trace.end(), plant.q().data(), plant.q().data() + 6);
  }
}

TEST(OdePlant, ParallelPlantsAreBitIdenticalToSerial) {
  std::vector<double> serial;
  serial.reserve(2000 * 6);
  run_traced(serial);
  constexpr int kThreads = 3;
  std::vector<std::vector<double>> traces(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    traces[static_cast<size_t>(t)].reserve(2000 * 6);
    threads.emplace_back([&traces, t] { run_traced(traces[static_cast<size_t>(t)]); });
  }
  for (std::thread& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    const std::vector<double>& tr = traces[static_cast<size_t>(t)];
    ASSERT_EQ(tr.size(), serial.size());
    for (size_t k = 0; k < tr.size(); ++k)
      ASSERT_EQ(tr[k], serial[k]) << "thread " << t << " sample " << k;
  }
}

TEST(OdePlant, HingeAngleIsUnwrappedAcrossTurns) {
  ArmModel model = test::ur3_nominal();
  model.gravity.setZero();  // the wrist (CoM on its axis, principal inertia) then spins freely
  const double h = 1e-4;
  for (const double rate : {30.0, -30.0}) {
    OdePlant plant(model, PlantLoads{}, h);
    Eigen::VectorXd q0(6), dq0 = Eigen::VectorXd::Zero(6);
    q0 << 0.1, -0.5, 0.3, 0.2, 0.4, 3.0;  // joint 6 starts just short of π
    dq0(5) = rate;
    plant.reset(q0, dq0);
    const Eigen::VectorXd tau = Eigen::VectorXd::Zero(6);
    double prev = plant.q()(5), worst_jump = 0.0;
    for (int k = 0; k < 5000; ++k) {  // 0.5 s: 15 rad, more than two turns
      plant.advance(tau, h);
      worst_jump = std::max(worst_jump, std::abs(plant.q()(5) - prev));
      prev = plant.q()(5);
    }
    EXPECT_LE(worst_jump, 1.001 * std::abs(rate) * h);
    // ODE's first-order orientation update loses (hω)²/12 of the angle per step: ~1e-5 rad here.
    EXPECT_NEAR(plant.q()(5), 3.0 + rate * 0.5, 1e-4);
    EXPECT_NEAR(plant.dq()(5), rate, 1e-9);
    EXPECT_LT((plant.q().head(5) - q0.head(5)).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(OdePlant, AdvanceDoesNotAllocate) {
  dSetAllocHandler(counting_ode_alloc);
  dSetReallocHandler(counting_ode_realloc);
  dSetFreeHandler(forwarding_ode_free);
  const ArmModel model = test::ur3_nominal();
  OdePlant plant(model, friction_and_disturbance(), 1e-4);
  plant.reset(Eigen::VectorXd::Constant(6, 0.2), Eigen::VectorXd::Constant(6, 0.1));
  const Eigen::VectorXd tau = Eigen::VectorXd::Constant(6, 0.05);
  const long heap_before = test::heap_allocations(), ode_before = g_ode_allocs.load();
  for (int k = 0; k < 1000; ++k) plant.advance(tau, 1e-3);  // from the very first advance()
  const long heap_allocs = test::heap_allocations() - heap_before,
             ode_allocs = g_ode_allocs.load() - ode_before;
  dSetAllocHandler(nullptr);
  dSetReallocHandler(nullptr);
  dSetFreeHandler(nullptr);
  EXPECT_EQ(heap_allocs, 0);
  EXPECT_EQ(ode_allocs, 0);  // ODE's stepping arena is sized by the constructor's warm-up step
}

TEST(OdePlant, RejectsUnsupportedModelsAndBadArguments) {
  ArmModel model = test::ur3_nominal();
  EXPECT_THROW(OdePlant(model, PlantLoads{}, 0.0), std::invalid_argument);
  EXPECT_THROW(OdePlant(model, PlantLoads{}, -1e-4), std::invalid_argument);
  ArmModel with_armature = model;
  with_armature.armature(5) = 1e-4;
  EXPECT_THROW(OdePlant(with_armature, PlantLoads{}, 1e-4), std::invalid_argument);
  ArmModel massless = model;
  massless.links[2].mass = 0.0;
  EXPECT_THROW(OdePlant(massless, PlantLoads{}, 1e-4), std::invalid_argument);
  PlantLoads bad_loads;
  bad_loads.disturbance.amplitude = Eigen::VectorXd::Ones(3);  // wrong size
  bad_loads.disturbance.omega = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(OdePlant(model, bad_loads, 1e-4), std::invalid_argument);

  OdePlant plant(model, PlantLoads{}, 1e-4);
  EXPECT_EQ(plant.name(), "ode");
  EXPECT_EQ(plant.dof(), 6);
  EXPECT_THROW(plant.advance(Eigen::VectorXd::Zero(6), 1.5e-4), std::invalid_argument);
  EXPECT_THROW(plant.advance(Eigen::VectorXd::Zero(6), 0.0), std::invalid_argument);
  EXPECT_THROW(plant.advance(Eigen::VectorXd::Zero(5), 1e-4), std::invalid_argument);
  EXPECT_THROW(plant.reset(Eigen::VectorXd::Zero(5), Eigen::VectorXd::Zero(6)),
               std::invalid_argument);
  EXPECT_EQ(plant.time(), 0.0);  // nothing happened
}

TEST(MakePlant, BuildsBothKindsAndKnowsOnlyTheirNames) {
  const ArmModel model = test::ur3_nominal();
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(6, 0.3), dq0 = Eigen::VectorXd::Zero(6);
  PlantSettings settings;
  settings.step = 1e-4;
  std::vector<Eigen::VectorXd> finals;
  for (const char* kind : {"analytic", "ode"}) {
    ASSERT_TRUE(string_to_plant_kind(kind, &settings.kind));
    EXPECT_STREQ(plant_kind_to_string(settings.kind), kind);
    settings.integrator = Integrator::rk4;
    std::unique_ptr<Plant> plant = make_plant(model, PlantLoads{}, settings);
    ASSERT_TRUE(plant);
    EXPECT_EQ(plant->name(), kind);
    EXPECT_EQ(plant->dof(), 6);
    plant->reset(q0, dq0);
    for (int k = 0; k < 10; ++k) plant->advance(Eigen::VectorXd::Zero(6), 1e-2);
    EXPECT_NEAR(plant->time(), 0.1, 1e-12);
    finals.push_back(plant->q());
  }
  EXPECT_LT((finals[0] - finals[1]).cwiseAbs().maxCoeff(), 1e-3);  // the same arm fell the same way
  EXPECT_GT((finals[0] - q0).cwiseAbs().maxCoeff(), 1e-2);

  PlantKind unknown = PlantKind::ode;
  EXPECT_FALSE(string_to_plant_kind("mujoco", &unknown));  // unknown names are refused ...
  EXPECT_EQ(unknown, PlantKind::ode);                       // ... and leave the value alone
  EXPECT_EQ(plant_kind_names(), (std::vector<std::string>{"analytic", "ode"}));
}

}  // namespace
}  // namespace armtune
