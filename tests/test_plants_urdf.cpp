// URDF arms (readers/urdf_reader.hpp): the shipped UR3 URDF against the UR3 DH table, what is
// read (limits, dynamics, the side table), fixed-joint folding in closed form, and the dynamics
// invariants of a non-DH URDF arm (tests/data/placed_arm.urdf). MuJoCo's own URDF import is the
// oracle of test_plants_mujoco.cpp; refusals are in test_plants_urdf_refusals.cpp.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "arm_fixtures.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/plants/readers/urdf_reader.hpp"

namespace armtune {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;
const std::string kUr3Toml = std::string(ARMTUNE_SOURCE_DIR) + "/configs/arms/ur3.toml";
const std::string kUr3Urdf = std::string(ARMTUNE_SOURCE_DIR) + "/configs/arms/ur3.urdf";
const std::string kPlaced = std::string(ARMTUNE_SOURCE_DIR) + "/tests/data/placed_arm.urdf";

using test::random_vector;

double max_rel(const MatrixXd& a, const MatrixXd& b) { return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff(); }

// The same arm, the same inertias: M, C q̇ and G agree to 1e-12 relative at random states.
TEST(UrdfArm, Ur3UrdfEqualsTheUr3DhTable) {
  const ArmModel t = load_arm(kUr3Toml), u = load_arm(kUr3Urdf);
  ASSERT_EQ(u.dof(), 6);
  EXPECT_EQ(u.name, "ur3");
  EXPECT_TRUE(u.dh.empty());
  ArmData dt(t), du(u);
  std::mt19937 gen(21);
  double worst_m = 0, worst_c = 0, worst_g = 0;
  for (int s = 0; s < 50; ++s) {
    const VectorXd q = random_vector(gen, 6, kPi), dq = random_vector(gen, 6, 2.0);
    worst_m = std::max(worst_m, max_rel(mass_matrix(u, du, q), mass_matrix(t, dt, q)));
    worst_c = std::max(worst_c, max_rel(coriolis_times(u, du, q, dq, dq), coriolis_times(t, dt, q, dq, dq)));
    worst_g = std::max(worst_g, max_rel(gravity(u, du, q), gravity(t, dt, q)));
  }
  std::cout << "[ur3.urdf vs ur3.toml, 50 states] max rel diff: M " << worst_m << ", C dq " << worst_c << ", G "
            << worst_g << "\n";
  RecordProperty("max_rel_M", std::to_string(worst_m));
  EXPECT_LT(worst_m, 1e-12);
  EXPECT_LT(worst_c, 1e-12);
  EXPECT_LT(worst_g, 1e-12);
  // and everything else the DH file says
  EXPECT_EQ(u.effort_limit, t.effort_limit);
  EXPECT_EQ(u.velocity_limit, t.velocity_limit);
  EXPECT_EQ(u.friction.coulomb, t.friction.coulomb);
  EXPECT_EQ(u.friction.viscous, t.friction.viscous);
  EXPECT_EQ(u.friction.smoothing, t.friction.smoothing);
  EXPECT_EQ(u.gravity, t.gravity);
  EXPECT_EQ(u.armature, t.armature);
  EXPECT_EQ(u.joints[0].name, "shoulder_pan_joint");
  EXPECT_EQ(u.links[5].name, "wrist_3_link");
  EXPECT_EQ(u.position_upper[0], 2 * kPi);
  EXPECT_EQ(u.position_upper[5], std::numeric_limits<double>::infinity());  // continuous
}

TEST(UrdfArm, ReadsLimitsDynamicsAndTheDefaultSideTable) {
  const ArmModel m = load_urdf_arm(kPlaced, std::nullopt);
  ASSERT_EQ(m.dof(), 4);
  EXPECT_EQ(m.name, "placed_arm");
  EXPECT_EQ(m.joints[1].name, "j2");
  EXPECT_EQ(m.links[1].name, "l2");
  EXPECT_EQ(m.joints[1].axis_kind, RotationKind::general);
  EXPECT_EQ(m.joints[2].axis_kind, RotationKind::x);
  EXPECT_NEAR(m.joints[1].axis.dot(Vector3d(0.3, -0.5, 0.81).normalized()), 1.0, 1e-15);
  EXPECT_EQ(m.effort_limit, (VectorXd(4) << 40, 30, 15, 8).finished());
  EXPECT_EQ(m.velocity_limit, (VectorXd(4) << 2, 2.5, 3, 4).finished());
  EXPECT_EQ(m.position_lower.head(3), (VectorXd(3) << -3, -2, -2.5).finished());
  EXPECT_EQ(m.position_upper[3], std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.friction.viscous, (VectorXd(4) << 0.2, 0.1, 0.0, 0.02).finished());  // j3: no <dynamics>
  EXPECT_EQ(m.friction.coulomb, (VectorXd(4) << 0.5, 0.3, 0.0, 0.05).finished());
  EXPECT_EQ(m.friction.static_, m.friction.coulomb);
  // the compiled-in defaults (configs/arms/urdf-defaults.toml)
  EXPECT_EQ(m.gravity, Vector3d(0, 0, -9.81));
  EXPECT_EQ(m.armature, VectorXd::Zero(4));
  EXPECT_EQ(m.friction.smoothing, 0.01);
  EXPECT_FALSE(m.friction.stribeck);
  // the tip defaults to the last link's frame
  EXPECT_EQ(m.tip.rotation, Matrix3d::Identity());
}

TEST(UrdfArm, SideTableOverridesAndFillsIn) {
  auto doc = ConfigDoc::parse(R"(
[urdf]
gravity = [0.0, -9.81, 0.0]
armature = [0.01, 0.02, 0.0, 0.001]
tip_link = "tool"
[urdf.limits]
effort = 5.0
[urdf.friction]
coulomb = [0.1, 0.1, 0.1, 0.1]
static = 0.2
stribeck = true
stribeck_velocity = 0.05
smoothing = 0.02
)",
                              "exp.toml");
  const ArmModel m = load_urdf_arm(kPlaced, doc->root().child_optional("urdf"));
  EXPECT_NO_THROW(doc->check_unknown());  // every key was read
  EXPECT_EQ(m.gravity, Vector3d(0, -9.81, 0));
  EXPECT_EQ(m.armature, (VectorXd(4) << 0.01, 0.02, 0.0, 0.001).finished());
  EXPECT_EQ(m.effort_limit, VectorXd::Constant(4, 5.0));
  EXPECT_EQ(m.velocity_limit, (VectorXd(4) << 2, 2.5, 3, 4).finished());  // not given: the URDF's
  EXPECT_EQ(m.friction.coulomb, VectorXd::Constant(4, 0.1));
  EXPECT_EQ(m.friction.viscous, (VectorXd(4) << 0.2, 0.1, 0.0, 0.02).finished());
  EXPECT_EQ(m.friction.static_, VectorXd::Constant(4, 0.2));
  EXPECT_TRUE(m.friction.stribeck);
  EXPECT_EQ(m.friction.stribeck_velocity, 0.05);
  EXPECT_EQ(m.friction.smoothing, 0.02);
  // tool: 0.06 m along y of l4, turned by pi/2 about z
  EXPECT_LT((m.tip.translation - Vector3d(0, 0.06, 0)).norm(), 1e-15);
  EXPECT_LT((m.tip.rotation - Eigen::AngleAxisd(kPi / 2, Vector3d::UnitZ()).toRotationMatrix()).norm(), 1e-15);

  auto misspelt = ConfigDoc::parse("[urdf]\ngravty = [0.0, 0.0, -9.81]\n", "exp.toml");
  load_urdf_arm(kPlaced, misspelt->root().child_optional("urdf"));
  EXPECT_THROW(misspelt->check_unknown(), ConfigError);
}

// Link A (moved by j1, axis z) carries link B on a fixed joint at (0.3, 0, 0) turned by pi/2
// about z, and C on a fixed joint below B; B's inertial sits 0.05 m along its x. Folded: the mass
// adds, the CoM is the weighted mean and the inertia the parallel-axis sum, all in A's frame.
TEST(UrdfArm, FixedJointsFoldByTheParallelAxisTheorem) {
  const std::string xml = R"(<robot name="fold">
  <link name="base"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="A"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <link name="A"><inertial><origin xyz="0.1 0 0"/><mass value="2"/>
    <inertia ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="fB" type="fixed"><parent link="A"/><child link="B"/><origin xyz="0.3 0 0" rpy="0 0 1.5707963267948966"/></joint>
  <link name="B"><inertial><origin xyz="0.05 0 0"/><mass value="0.5"/>
    <inertia ixx="0.002" iyy="0.003" izz="0.004" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="fC" type="fixed"><parent link="B"/><child link="C"/><origin xyz="0 0 0.1"/></joint>
  <link name="C"><inertial><mass value="0.25"/>
    <inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/></inertial></link>
</robot>)";
  ArmModel m = parse_urdf_arm(xml, "fold.urdf", std::nullopt);
  ASSERT_EQ(m.dof(), 1);
  const Link& l = m.links[0];
  // parts in A's frame: A at (0.1, 0, 0); B at (0.3, 0.05, 0) with its x/y moments swapped; C at (0.3, 0, 0.1)
  const double mass = 2.0 + 0.5 + 0.25;
  const Vector3d com = (2.0 * Vector3d(0.1, 0, 0) + 0.5 * Vector3d(0.3, 0.05, 0) + 0.25 * Vector3d(0.3, 0, 0.1)) / mass;
  EXPECT_DOUBLE_EQ(l.mass, mass);
  EXPECT_LT((l.com - com).norm(), 1e-15);
  const auto shifted = [&](double m_i, const Vector3d& c_i, const Vector3d& moments) {
    const Vector3d d = c_i - com;
    Matrix3d I = moments.asDiagonal();
    I(0, 0) += m_i * (d.y() * d.y() + d.z() * d.z());
    I(1, 1) += m_i * (d.x() * d.x() + d.z() * d.z());
    I(2, 2) += m_i * (d.x() * d.x() + d.y() * d.y());
    I(0, 1) -= m_i * d.x() * d.y();
    I(0, 2) -= m_i * d.x() * d.z();
    I(1, 2) -= m_i * d.y() * d.z();
    I(1, 0) = I(0, 1);
    I(2, 0) = I(0, 2);
    I(2, 1) = I(1, 2);
    return I;
  };
  const Matrix3d I = shifted(2.0, Vector3d(0.1, 0, 0), Vector3d(0.01, 0.02, 0.03)) +
                     shifted(0.5, Vector3d(0.3, 0.05, 0), Vector3d(0.003, 0.002, 0.004)) +
                     shifted(0.25, Vector3d(0.3, 0, 0.1), Vector3d(0.0005, 0.0005, 0.0005));
  EXPECT_LT((l.inertia - I).cwiseAbs().maxCoeff(), 1e-15);
  // and the dynamics of the one joint: M = Σ (I_i,zz + m_i (x_i² + y_i²)); with gravity along −y,
  // G(q) = g Σ m_i (x_i cos q − y_i sin q)
  m.gravity = Vector3d(0, -9.81, 0);
  ArmData d(m);
  const double M_ref = 0.03 + 2.0 * 0.01 + 0.004 + 0.5 * (0.09 + 0.0025) + 0.0005 + 0.25 * 0.09;
  for (double q : {-0.7, 0.0, 0.4}) {
    const VectorXd qv = VectorXd::Constant(1, q);
    EXPECT_NEAR(mass_matrix(m, d, qv)(0, 0), M_ref, 1e-15);
    const double G_ref =
        9.81 * (2.0 * 0.1 * std::cos(q) + 0.5 * (0.3 * std::cos(q) - 0.05 * std::sin(q)) + 0.25 * 0.3 * std::cos(q));
    EXPECT_NEAR(gravity(m, d, qv)[0], G_ref, 1e-14);
  }
}

// The non-DH URDF arm: Ṁ − 2C skew-symmetric (Ṁ by central differences), M's columns from RNEA
// (M e_j = RNEA(q, 0, e_j) − G) and RNEA = M q̈ + C q̇ + G.
TEST(UrdfArm, NonDhArmSatisfiesTheDynamicsInvariants) {
  const ArmModel m = load_urdf_arm(kPlaced, std::nullopt);
  const int n = m.dof();
  ArmData d(m);
  std::mt19937 gen(22);
  const double eps = 1e-6;
  double worst_skew = 0, worst_cols = 0;
  for (int s = 0; s < 10; ++s) {
    const VectorXd q = random_vector(gen, n, kPi), dq = random_vector(gen, n, 2.0), ddq = random_vector(gen, n, 5.0);
    const MatrixXd M = mass_matrix(m, d, q);
    const MatrixXd Mp = mass_matrix(m, d, q + eps * dq), Mm = mass_matrix(m, d, q - eps * dq);
    const MatrixXd Mdot = (Mp - Mm) / (2 * eps);
    const MatrixXd C = coriolis_matrix(m, d, q, dq);
    const MatrixXd S = Mdot - 2 * C;
    const double scale = Mdot.cwiseAbs().maxCoeff() + C.cwiseAbs().maxCoeff();
    worst_skew = std::max(worst_skew, (S + S.transpose()).cwiseAbs().maxCoeff() / scale);
    EXPECT_GT(S.cwiseAbs().maxCoeff(), 1e-3 * scale);  // not vacuous
    const VectorXd G = gravity(m, d, q), zero = VectorXd::Zero(n);
    for (int j = 0; j < n; ++j) {
      const VectorXd e = VectorXd::Unit(n, j);
      const VectorXd col = inverse_dynamics(m, d, q, zero, e) - G;
      worst_cols = std::max(worst_cols, (col - M.col(j)).cwiseAbs().maxCoeff() / M.cwiseAbs().maxCoeff());
    }
    const VectorXd tau = inverse_dynamics(m, d, q, dq, ddq);
    EXPECT_LT((tau - (M * ddq + C * dq + G)).cwiseAbs().maxCoeff(), 1e-13 * (1.0 + tau.cwiseAbs().maxCoeff()));
  }
  std::cout << "[placed_arm.urdf] max |Mdot - 2C + (Mdot - 2C)^T| / scale " << worst_skew
            << ", max rel |M e_j - (RNEA(q,0,e_j) - G)| " << worst_cols << "\n";
  EXPECT_LT(worst_skew, 1e-7);
  EXPECT_LT(worst_cols, 1e-13);
}

}  // namespace
}  // namespace armtune
