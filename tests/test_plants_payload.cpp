// A payload on the last link (method.md §1.2, (1.4a)): the folded link against the reduced-mass
// closed form, the arm's M(q) and G(q) against those of a point mass carried by the tip link
// (m Jᵀ J and −Jᵀ m g with the point's Jacobian), and no payload bit-identical to none at all.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "arm_fixtures.hpp"
#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/dynamics.hpp"

namespace {
using armtune::ArmData;
using armtune::ArmModel;
using armtune::Link;
using armtune::Perturbation;

Perturbation factors(int n, double k) {
  Perturbation p;
  p.mass_factor = Eigen::VectorXd::Constant(n, k);
  p.inertia_factor = Eigen::VectorXd::Constant(n, k);
  return p;
}

Eigen::Matrix3d skew_free_shift(double m, const Eigen::Vector3d& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}
}  // namespace

TEST(PlantsPayload, FoldedLinkMatchesTheReducedMassClosedForm) {
  Link link;
  link.mass = 2.0;
  link.com = Eigen::Vector3d(0.01, -0.02, 0.03);
  link.inertia = Eigen::Vector3d(0.004, 0.005, 0.003).asDiagonal();
  const double mp = 0.5;
  const Eigen::Vector3d cp(0.05, 0.02, -0.04);
  const Eigen::Matrix3d Ip = Eigen::Vector3d(1e-4, 2e-4, 2.5e-4).asDiagonal();
  const Link out = armtune::with_payload(link, mp, cp, Ip);
  EXPECT_DOUBLE_EQ(out.mass, 2.5);
  // the combined centre by hand: (2 c_l + 0.5 c_p) / 2.5
  EXPECT_NEAR(out.com.x(), (2.0 * 0.01 + 0.5 * 0.05) / 2.5, 1e-15);
  EXPECT_NEAR(out.com.y(), (2.0 * -0.02 + 0.5 * 0.02) / 2.5, 1e-15);
  EXPECT_NEAR(out.com.z(), (2.0 * 0.03 + 0.5 * -0.04) / 2.5, 1e-15);
  // two bodies about their common centre: I_l + I_p + μ (|r|² E − r rᵀ), μ = m_l m_p / (m_l + m_p),
  // r = c_p − c_l (a formula that never computes the combined centre)
  const Eigen::Matrix3d expected = link.inertia + Ip + skew_free_shift(2.0 * 0.5 / 2.5, cp - link.com);
  EXPECT_LT((out.inertia - expected).cwiseAbs().maxCoeff(), 1e-16);
  // a point mass on the x axis of a link whose CoM is at its origin: Iyy, Izz grow by μ r² = 0.4·0.09
  Link simple;
  simple.mass = 2.0;
  simple.inertia = Eigen::Matrix3d::Identity() * 0.01;
  const Link s = armtune::with_payload(simple, 0.5, Eigen::Vector3d(0.3, 0, 0), Eigen::Matrix3d::Zero());
  EXPECT_NEAR(s.com.x(), 0.06, 1e-16);
  EXPECT_NEAR(s.inertia(0, 0), 0.01, 1e-16);
  EXPECT_NEAR(s.inertia(1, 1), 0.01 + 0.036, 1e-15);
  EXPECT_NEAR(s.inertia(2, 2), 0.01 + 0.036, 1e-15);
  EXPECT_THROW(armtune::with_payload(simple, 0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()),
               std::invalid_argument);
}

TEST(PlantsPayload, MassMatrixAndGravityGrowByThePointMassTerms) {
  const ArmModel nominal = armtune::test::ur3_nominal();
  const int n = nominal.dof();
  const Perturbation base = factors(n, 1.4);
  Perturbation with = base;
  with.payload_mass = 0.5;
  with.payload_com = Eigen::Vector3d(0.01, -0.02, 0.05);
  const ArmModel a = armtune::perturbed(nominal, base), b = armtune::perturbed(nominal, with);
  ArmData da(a), db(b);
  Eigen::VectorXd q(n);
  q << 0.1, -0.5, 0.3, 0.7, 0.2, -0.4;
  const Eigen::MatrixXd Ma = armtune::mass_matrix(a, da, q), Mb = armtune::mass_matrix(b, db, q);
  const Eigen::VectorXd Ga = armtune::gravity(a, da, q), Gb = armtune::gravity(b, db, q);
  // the payload point in base coordinates: the last link's inertial frame (DH frame n) carries it
  armtune::forward_kinematics(a, da, q);
  const Eigen::Vector3d p = da.origin[n - 1] + da.rotation[n - 1] * with.payload_com;
  Eigen::MatrixXd J(3, n);
  for (int i = 0; i < n; ++i) J.col(i) = da.joint_axis[i].cross(p - da.joint_origin[i]);
  const Eigen::MatrixXd dM = 0.5 * J.transpose() * J;
  const Eigen::VectorXd dG = -J.transpose() * (0.5 * a.gravity);
  EXPECT_LT((Mb - Ma - dM).cwiseAbs().maxCoeff(), 1e-12 * Ma.cwiseAbs().maxCoeff());
  EXPECT_LT((Gb - Ga - dG).cwiseAbs().maxCoeff(), 1e-12 * Ga.cwiseAbs().maxCoeff());
  EXPECT_GT(dM.cwiseAbs().maxCoeff(), 1e-4);  // the payload is heavy enough to see
}

TEST(PlantsPayload, NoPayloadIsBitIdentical) {
  const ArmModel nominal = armtune::test::ur3_nominal();
  const Perturbation p = factors(nominal.dof(), 1.2);
  Perturbation zero = p;
  zero.payload_com = Eigen::Vector3d(0.1, 0.2, 0.3);  // ignored without a mass
  const ArmModel a = armtune::perturbed(nominal, p), b = armtune::perturbed(nominal, zero);
  for (int i = 0; i < nominal.dof(); ++i) {
    EXPECT_EQ(a.links[i].mass, b.links[i].mass);
    EXPECT_TRUE(a.links[i].com == b.links[i].com);
    EXPECT_TRUE(a.links[i].inertia == b.links[i].inertia);
  }
  Perturbation bad = p;
  bad.payload_mass = -1.0;
  EXPECT_THROW(armtune::perturbed(nominal, bad), std::invalid_argument);
}
