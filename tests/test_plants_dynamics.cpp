// Tests of the analytic rigid-body dynamics (method.md §1.4–§1.9) against invariants, finite
// differences of an independent forward kinematics written here with Eigen transforms of the
// placements (the DH builder and FK itself: test_plants_placements.cpp), and the closed form of a
// one-link pendulum; on DH arms and on arms with general placements.
// This TU only: set_is_malloc_allowed(false) then traps Eigen allocations made in inline code here
// (it acts through eigen_assert, so only in builds without NDEBUG). The library is compiled
// without it, so the counter of alloc_counter.hpp (malloc family and operator new) counts every
// allocation in any build.
#define EIGEN_RUNTIME_NO_MALLOC

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "arm_fixtures.hpp"
#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/dh.hpp"
#include "armtune/plants/dynamics.hpp"

namespace armtune {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

// ---- independent forward kinematics: Eigen transforms of the placements, AngleAxis motions ----
struct Pose {
  std::vector<Eigen::Isometry3d> T;  // base → link k's inertial frame
  std::vector<Vector3d> com;         // CoM of link k, base
};

Pose chain_pose(const ArmModel& m, const VectorXd& q) {
  const auto iso = [](const Placement& p) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = p.rotation;
    T.translation() = p.translation;
    return T;
  };
  Pose p;
  Eigen::Isometry3d L = Eigen::Isometry3d::Identity();
  for (int k = 0; k < m.dof(); ++k) {
    const Joint& j = m.joints[k];
    L = L * iso(j.placement) * Eigen::Isometry3d(Eigen::AngleAxisd(q[k] + j.offset, j.axis));
    p.T.push_back(L * iso(m.links[k].inertial_frame));
    p.com.push_back(p.T.back() * m.links[k].com);
  }
  return p;
}

// Kinetic energy Σ ½ m |v_c|² + ½ ωᵀ I_world ω with v_c and ω from central differences of
// the independent kinematics along dq.
double kinetic_energy_fd(const ArmModel& m, const VectorXd& q, const VectorXd& dq) {
  const double eps = 1e-6;
  const Pose p0 = chain_pose(m, q), pp = chain_pose(m, q + eps * dq), pm = chain_pose(m, q - eps * dq);
  double T = 0.0;
  for (int k = 0; k < m.dof(); ++k) {
    const Vector3d vc = (pp.com[k] - pm.com[k]) / (2 * eps);
    const Matrix3d R = p0.T[k].linear();
    const Matrix3d Rdot = (pp.T[k].linear() - pm.T[k].linear()) / (2 * eps);
    const Matrix3d W = Rdot * R.transpose();  // [ω]×
    const Vector3d w(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
    const Matrix3d Iw = R * m.links[k].inertia * R.transpose();
    T += 0.5 * m.links[k].mass * vc.squaredNorm() + 0.5 * w.dot(Iw * w);
  }
  return T;
}

double potential_energy(const ArmModel& m, const VectorXd& q) {
  const Pose p = chain_pose(m, q);
  double U = 0.0;
  for (int k = 0; k < m.dof(); ++k) U -= m.links[k].mass * m.gravity.dot(p.com[k]);
  return U;
}

std::vector<ArmModel> test_arms() {
  std::vector<ArmModel> arms{test::ur3_nominal()};
  const int sizes[] = {1, 2, 3, 7};
  unsigned seed = 11;
  for (int n : sizes) arms.push_back(test::random_arm(n, seed++));
  // a UR3 with armature and a tilted gravity vector exercises the remaining terms
  ArmModel ur3b = test::ur3_nominal();
  ur3b.armature << 0.02, 0.02, 0.01, 0.003, 0.003, 0.001;
  ur3b.gravity = Vector3d(1.0, -2.0, -9.5);
  arms.push_back(ur3b);
  // arms no DH table describes: general placements, axes and inertial frames
  for (unsigned s : {1u, 2u, 3u}) arms.push_back(test::random_placed_arm(static_cast<int>(2 + 2 * s), s));
  return arms;
}

using test::random_vector;

constexpr int kSamples = 8;

TEST(Dynamics, MassMatrixIsSymmetricPositiveDefinite) {
  std::mt19937 gen(2);
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    for (int s = 0; s < kSamples; ++s) {
      const MatrixXd M = mass_matrix(m, d, random_vector(gen, m.dof(), kPi));
      EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15 * M.cwiseAbs().maxCoeff()) << m.name;
      Eigen::SelfAdjointEigenSolver<MatrixXd> eig(M);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << m.name << " n=" << m.dof();
    }
  }
}

TEST(Dynamics, KineticEnergyMatchesIndependentKinematics) {
  std::mt19937 gen(3);
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    for (int s = 0; s < kSamples; ++s) {
      const VectorXd q = random_vector(gen, m.dof(), kPi);
      const VectorXd dq = random_vector(gen, m.dof(), 2.0);
      ArmModel no_armature = m;
      no_armature.armature.setZero();
      const double T_crba = 0.5 * dq.dot(mass_matrix(no_armature, d, q) * dq);
      const double T_fd = kinetic_energy_fd(m, q, dq);
      EXPECT_NEAR(T_crba, T_fd, 1e-8 * (1.0 + T_fd)) << m.name << " n=" << m.dof();
    }
  }
}

TEST(Dynamics, GravityIsGradientOfPotentialEnergy) {
  std::mt19937 gen(4);
  const double eps = 1e-6;
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    for (int s = 0; s < kSamples; ++s) {
      const VectorXd q = random_vector(gen, m.dof(), kPi);
      const VectorXd G = gravity(m, d, q);
      for (int i = 0; i < m.dof(); ++i) {
        VectorXd e = VectorXd::Zero(m.dof());
        e[i] = eps;
        const double dU = (potential_energy(m, q + e) - potential_energy(m, q - e)) / (2 * eps);
        EXPECT_NEAR(G[i], dU, 1e-7 * (1.0 + G.cwiseAbs().maxCoeff()));
      }
      // and G is RNEA at rest
      const VectorXd z = VectorXd::Zero(m.dof());
      EXPECT_LT((inverse_dynamics(m, d, q, z, z) - G).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + G.norm()));
    }
  }
}

TEST(Dynamics, RneaEqualsMassCoriolisGravity) {
  std::mt19937 gen(5);
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    for (int s = 0; s < kSamples; ++s) {
      const int n = m.dof();
      const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0),
                     ddq = random_vector(gen, n, 5.0);
      const VectorXd tau = inverse_dynamics(m, d, q, dq, ddq);
      const MatrixXd M = mass_matrix(m, d, q);
      const MatrixXd C = coriolis_matrix(m, d, q, dq);
      const VectorXd G = gravity(m, d, q);
      const VectorXd Mddq = M * ddq, Cdq = C * dq;
      const double scale = 1.0 + Mddq.cwiseAbs().maxCoeff() + Cdq.cwiseAbs().maxCoeff() + G.cwiseAbs().maxCoeff();
      EXPECT_LT((tau - (Mddq + Cdq + G)).cwiseAbs().maxCoeff(), 1e-13 * scale) << m.name << " n=" << n;
      // and the bias C dq + G alone
      EXPECT_LT((inverse_dynamics(m, d, q, dq, VectorXd::Zero(n)) - (Cdq + G)).cwiseAbs().maxCoeff(), 1e-13 * scale);
    }
  }
}

// Ṁ from central differences of M along dq: Ṁ − 2C must be skew-symmetric.
TEST(Dynamics, MdotMinusTwoCIsSkewSymmetric) {
  std::mt19937 gen(6);
  const double eps = 1e-6;
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    for (int s = 0; s < kSamples; ++s) {
      const int n = m.dof();
      const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0);
      const MatrixXd Mp = mass_matrix(m, d, q + eps * dq);
      const MatrixXd Mm = mass_matrix(m, d, q - eps * dq);
      const MatrixXd Mdot = (Mp - Mm) / (2 * eps);
      const MatrixXd C = coriolis_matrix(m, d, q, dq);
      const MatrixXd S = Mdot - 2 * C;
      const double scale = Mdot.cwiseAbs().maxCoeff() + C.cwiseAbs().maxCoeff();
      // central-difference truncation ~eps² of the scale, rounding ~1e-16/eps of |M|
      const double tol = 1e-7 * scale + 1e-9 * Mp.cwiseAbs().maxCoeff();
      EXPECT_LT((S + S.transpose()).cwiseAbs().maxCoeff(), tol) << m.name << " n=" << n;
      // not vacuous: the matrix itself is not small
      if (n > 1) {
        EXPECT_GT(S.cwiseAbs().maxCoeff(), 1e-3 * scale);
      }
    }
  }
}

// C from Christoffel symbols of finite-difference derivatives of M (an independent construction).
TEST(Dynamics, CoriolisMatrixEqualsChristoffelSymbolsOfM) {
  std::mt19937 gen(7);
  const double eps = 1e-6;
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    const int n = m.dof();
    for (int s = 0; s < 3; ++s) {
      const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0);
      std::vector<MatrixXd> dM(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) {
        VectorXd e = VectorXd::Zero(n);
        e[i] = eps;
        const MatrixXd Mp = mass_matrix(m, d, q + e);
        const MatrixXd Mm = mass_matrix(m, d, q - e);
        dM[static_cast<std::size_t>(i)] = (Mp - Mm) / (2 * eps);
      }
      MatrixXd C_ref = MatrixXd::Zero(n, n);
      for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
          for (int i = 0; i < n; ++i)
            C_ref(k, j) += 0.5 * (dM[i](k, j) + dM[j](k, i) - dM[k](i, j)) * dq[i];
      const MatrixXd C = coriolis_matrix(m, d, q, dq);
      EXPECT_LT((C - C_ref).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + C_ref.cwiseAbs().maxCoeff()))
          << m.name << " n=" << n << "\nC=\n" << C << "\nref=\n" << C_ref;
    }
  }
}

TEST(Dynamics, CoriolisTimesEqualsMatrixProductAndIsSymmetricInRates) {
  std::mt19937 gen(8);
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    for (int s = 0; s < kSamples; ++s) {
      const int n = m.dof();
      const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0),
                     v = random_vector(gen, n, 3.0);
      const MatrixXd C = coriolis_matrix(m, d, q, dq);
      const VectorXd Cv = coriolis_times(m, d, q, dq, v);
      const VectorXd Cv_ref = C * v;
      const double scale = 1.0 + C.cwiseAbs().maxCoeff() * v.cwiseAbs().maxCoeff();
      EXPECT_LT((Cv - Cv_ref).cwiseAbs().maxCoeff(), 1e-14 * scale) << m.name;
      // Christoffel symbols are symmetric in their two rate indices: C(q,dq) v = C(q,v) dq
      const VectorXd Cdq_v = coriolis_times(m, d, q, v, dq);
      EXPECT_LT((Cv - Cdq_v).cwiseAbs().maxCoeff(), 1e-14 * scale) << m.name;
      // with v = dq it is the velocity part of RNEA
      const VectorXd z = VectorXd::Zero(n);
      const VectorXd h = inverse_dynamics(m, d, q, dq, z) - gravity(m, d, q);
      EXPECT_LT((coriolis_times(m, d, q, dq, dq) - h).cwiseAbs().maxCoeff(), 1e-13 * scale) << m.name;
    }
  }
}

TEST(Dynamics, ForwardDynamicsInvertsInverseDynamics) {
  std::mt19937 gen(9);
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    for (int s = 0; s < kSamples; ++s) {
      const int n = m.dof();
      const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0),
                     ddq = random_vector(gen, n, 5.0);
      const VectorXd tau = inverse_dynamics(m, d, q, dq, ddq);
      const VectorXd ddq2 = forward_dynamics(m, d, q, dq, tau);
      // relative to the conditioning of M (the UR3 wrist makes it ~1e4)
      EXPECT_LT((ddq2 - ddq).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + ddq.cwiseAbs().maxCoeff())) << m.name;
    }
  }
}

// One revolute link, twist alpha: the joint axis is z0, which in frame 1 is n = (0, sin α, cos α).
// CoM in the base plane: Rot_z(θ)·(a + cx, cα cy − sα cz), height d + sα cy + cα cz. So
//   M = nᵀ I n + m ((a+cx)² + (cα cy − sα cz)²) + armature,
//   with gravity (0, −g0, 0): U = m g0 [sθ (a+cx) + cθ (cα cy − sα cz)],
//   G = m g0 [cθ (a+cx) − sθ (cα cy − sα cz)],  θ = q + θ_offset,  and C = 0.
TEST(Dynamics, OneLinkPendulumMatchesClosedForm) {
  DhLink l;
  l.a = 0.4;
  l.d = 0.1;
  l.alpha = 0.7;
  l.theta_offset = 0.3;
  l.mass = 1.5;
  l.com = Vector3d(-0.15, 0.03, 0.05);
  l.inertia << 0.010, 0.001, -0.002, 0.001, 0.012, 0.0015, -0.002, 0.0015, 0.008;
  ArmModel m = dh_arm({l});
  m.name = "pendulum";
  const double g0 = 9.81;
  m.gravity = Vector3d(0, -g0, 0);
  m.armature = VectorXd::Constant(1, 0.004);
  ArmData d(m);

  const Vector3d nz(0, std::sin(l.alpha), std::cos(l.alpha));
  const double rx = l.a + l.com.x();
  const double ry = std::cos(l.alpha) * l.com.y() - std::sin(l.alpha) * l.com.z();
  const double M_ref = nz.dot(l.inertia * nz) + l.mass * (rx * rx + ry * ry) + 0.004;
  for (double q : {-2.0, -0.5, 0.0, 0.9, 2.5}) {
    const double th = q + l.theta_offset;
    const double G_ref = l.mass * g0 * (std::cos(th) * rx - std::sin(th) * ry);
    const VectorXd qv = VectorXd::Constant(1, q), dqv = VectorXd::Constant(1, 1.7);
    EXPECT_NEAR(mass_matrix(m, d, qv)(0, 0), M_ref, 1e-14);
    EXPECT_NEAR(gravity(m, d, qv)[0], G_ref, 1e-13);
    EXPECT_NEAR(coriolis_matrix(m, d, qv, dqv)(0, 0), 0.0, 1e-14);
    const double ddq = -3.2;
    EXPECT_NEAR(inverse_dynamics(m, d, qv, dqv, VectorXd::Constant(1, ddq))[0], M_ref * ddq + G_ref, 1e-13);
    EXPECT_NEAR(forward_dynamics(m, d, qv, dqv, VectorXd::Constant(1, 0.25))[0], (0.25 - G_ref) / M_ref, 1e-12);
  }
}

TEST(Dynamics, ArmatureAddsToDiagonalAndToInverseDynamics) {
  ArmModel m = test::ur3_nominal();
  ArmModel ma = m;
  ma.armature << 0.02, 0.02, 0.01, 0.003, 0.003, 0.001;
  ArmData d(m);
  std::mt19937 gen(10);
  const VectorXd q = random_vector(gen, 6, kPi), dq = random_vector(gen, 6, 2.0), ddq = random_vector(gen, 6, 5.0);
  const MatrixXd M0 = mass_matrix(m, d, q);
  const MatrixXd Ma = mass_matrix(ma, d, q);
  EXPECT_LT((Ma - M0 - MatrixXd(ma.armature.asDiagonal())).cwiseAbs().maxCoeff(), 1e-15);
  const VectorXd t0 = inverse_dynamics(m, d, q, dq, ddq);
  const VectorXd ta = inverse_dynamics(ma, d, q, dq, ddq);
  EXPECT_LT((ta - t0 - ma.armature.cwiseProduct(ddq)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((coriolis_matrix(ma, d, q, dq) - coriolis_matrix(m, d, q, dq)).cwiseAbs().maxCoeff(), 1e-15);
}

// Scaling every mass and inertia by the same factor scales M, C and G by it; scaling masses only
// scales G. A CoM offset moves the CoM in forward kinematics by R·offset.
TEST(Dynamics, PerturbedModelScalesAsExpected) {
  const ArmModel m = test::ur3_nominal();
  Perturbation p;
  p.mass_factor = VectorXd::Constant(6, 1.2);
  p.inertia_factor = VectorXd::Constant(6, 1.2);
  const ArmModel t = perturbed(m, p);
  for (int k = 0; k < 6; ++k) {
    EXPECT_DOUBLE_EQ(t.links[k].mass, 1.2 * m.links[k].mass);
    EXPECT_LT((t.links[k].inertia - 1.2 * m.links[k].inertia).norm(), 1e-16);
    EXPECT_EQ(t.links[k].com, m.links[k].com);
  }
  ArmData d(m);
  std::mt19937 gen(12);
  const VectorXd q = random_vector(gen, 6, kPi), dq = random_vector(gen, 6, 2.0);
  const MatrixXd M0 = mass_matrix(m, d, q), Mt = mass_matrix(t, d, q);
  EXPECT_LT((Mt - 1.2 * M0).cwiseAbs().maxCoeff(), 1e-14);
  const VectorXd G0 = gravity(m, d, q), Gt = gravity(t, d, q);
  EXPECT_LT((Gt - 1.2 * G0).cwiseAbs().maxCoeff(), 1e-13);
  const MatrixXd C0 = coriolis_matrix(m, d, q, dq), Ct = coriolis_matrix(t, d, q, dq);
  EXPECT_LT((Ct - 1.2 * C0).cwiseAbs().maxCoeff(), 1e-14);

  Perturbation mass_only;
  mass_only.mass_factor = VectorXd::Constant(6, 1.5);
  mass_only.inertia_factor = VectorXd::Ones(6);
  EXPECT_LT((gravity(perturbed(m, mass_only), d, q) - 1.5 * G0).cwiseAbs().maxCoeff(), 1e-13);

  Perturbation off = mass_only;
  off.com_offset.assign(6, Vector3d(0.01, -0.02, 0.005));
  const ArmModel to = perturbed(m, off);
  forward_kinematics(m, d, q);
  const std::vector<Vector3d> c0 = d.com;
  const std::vector<Matrix3d> R = d.rotation;
  forward_kinematics(to, d, q);
  for (int k = 0; k < 6; ++k) EXPECT_LT((d.com[k] - c0[k] - R[k] * off.com_offset[k]).norm(), 1e-15);
}

TEST(Dynamics, PerturbedRejectsBadSizesAndValues) {
  const ArmModel m = test::ur3_nominal();
  Perturbation p;
  p.mass_factor = VectorXd::Ones(5);
  p.inertia_factor = VectorXd::Ones(6);
  EXPECT_THROW(perturbed(m, p), std::invalid_argument);
  p.mass_factor = VectorXd::Ones(6);
  p.inertia_factor = VectorXd::Ones(7);
  EXPECT_THROW(perturbed(m, p), std::invalid_argument);
  p.inertia_factor = VectorXd::Ones(6);
  p.com_offset.assign(3, Vector3d::Zero());
  EXPECT_THROW(perturbed(m, p), std::invalid_argument);
  p.com_offset.clear();
  p.mass_factor[2] = -1.0;
  EXPECT_THROW(perturbed(m, p), std::invalid_argument);
  p.mass_factor[2] = 1.0;
  EXPECT_NO_THROW(perturbed(m, p));
}

TEST(Dynamics, SizeMismatchesThrow) {
  const ArmModel m = test::ur3_nominal();
  ArmData d(m);
  const VectorXd v6 = VectorXd::Zero(6), v5 = VectorXd::Zero(5);
  EXPECT_THROW(forward_kinematics(m, d, v5), std::invalid_argument);
  EXPECT_THROW(inverse_dynamics(m, d, v6, v5, v6), std::invalid_argument);
  EXPECT_THROW(coriolis_times(m, d, v6, v6, v5), std::invalid_argument);
  EXPECT_THROW(forward_dynamics(m, d, v6, v6, v5), std::invalid_argument);
  EXPECT_THROW(mass_matrix(test::random_arm(5, 1), d, v5), std::invalid_argument);
  ArmModel bad = m;
  bad.armature = VectorXd::Zero(3);
  EXPECT_THROW(ArmData{bad}, std::invalid_argument);
  EXPECT_THROW(ArmData{ArmModel{}}, std::invalid_argument);
}

TEST(Dynamics, AlgorithmsDoNotAllocate) {
  for (const ArmModel& m : test_arms()) {
    ArmData d(m);
    std::mt19937 gen(13);
    const int n = m.dof();
    const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0),
                   ddq = random_vector(gen, n, 5.0), v = random_vector(gen, n, 1.0);
    double sink = 0.0;
    const long before = test::heap_allocations();
    Eigen::internal::set_is_malloc_allowed(false);
    for (int rep = 0; rep < 3; ++rep) {
      forward_kinematics(m, d, q);
      sink += inverse_dynamics(m, d, q, dq, ddq)[0];
      sink += mass_matrix(m, d, q)(0, 0);
      sink += coriolis_matrix(m, d, q, dq)(0, 0);
      sink += coriolis_times(m, d, q, dq, v)[0];
      sink += gravity(m, d, q)[0];
      sink += forward_dynamics(m, d, q, dq, ddq)[0];
    }
    Eigen::internal::set_is_malloc_allowed(true);
    const long after = test::heap_allocations();
    EXPECT_EQ(after - before, 0) << m.name << " n=" << n;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

}  // namespace
}  // namespace armtune
