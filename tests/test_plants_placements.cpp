// Joint placements (arm_model.hpp, dh.hpp): the rotation kinds, the DH builder against 4×4
// homogeneous DH products, forward kinematics of general placements against an independent
// chain of Eigen transforms, and the bit-identity of forward kinematics for DH-built models with
// the DH-specific recursion it replaced (kept below as the reference).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "arm_fixtures.hpp"
#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/dh.hpp"
#include "armtune/plants/dynamics.hpp"

namespace armtune {
namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Matrix4d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

// ---- the DH recursion forward_kinematics had before placements (same operations, same order) ----
struct V3 {
  double x, y, z;
};
V3 operator+(const V3& a, const V3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator-(const V3& a, const V3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator*(double s, const V3& a) { return {s * a.x, s * a.y, s * a.z}; }
V3 cross(const V3& a, const V3& b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Vector3d vec(const V3& v) { return Vector3d(v.x, v.y, v.z); }

struct DhFk {
  std::vector<Matrix3d> rotation, inertia_world;
  std::vector<Vector3d> origin, com, joint_axis, joint_origin, plucker;
};

DhFk dh_recursion(const ArmModel& m, const VectorXd& q) {
  DhFk out;
  V3 X{1.0, 0.0, 0.0}, Y{0.0, 1.0, 0.0}, Z{0.0, 0.0, 1.0}, o_prev{0.0, 0.0, 0.0};
  for (int k = 0; k < m.dof(); ++k) {
    const DhParams& dh = m.dh[k];
    const Link& link = m.links[k];
    const double ca = std::cos(dh.alpha), sa = std::sin(dh.alpha);
    const double theta = q[k] + dh.theta_offset;
    const double ct = std::cos(theta), st = std::sin(theta);
    out.joint_axis.push_back(vec(Z));
    out.joint_origin.push_back(vec(o_prev));
    out.plucker.push_back(vec(cross(o_prev, Z)));
    const V3 x_new = ct * X + st * Y;
    const V3 y_tmp = ct * Y - st * X;
    const V3 y_new = ca * y_tmp + sa * Z;
    const V3 z_new = ca * Z - sa * y_tmp;
    const V3 o = o_prev + dh.a * x_new + dh.d * Z;
    const double R[3][3] = {{x_new.x, y_new.x, z_new.x}, {x_new.y, y_new.y, z_new.y}, {x_new.z, y_new.z, z_new.z}};
    Matrix3d Rk;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) Rk(i, j) = R[i][j];
    out.rotation.push_back(Rk);
    out.origin.push_back(vec(o));
    const Vector3d& lc = link.com;
    out.com.push_back(vec(o + (lc[0] * x_new + lc[1] * y_new + lc[2] * z_new)));
    const Matrix3d& I = link.inertia;
    double T[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) T[i][j] = R[i][0] * I(0, j) + R[i][1] * I(1, j) + R[i][2] * I(2, j);
    Matrix3d W;
    for (int i = 0; i < 3; ++i) {
      for (int j = i; j < 3; ++j) {
        const double w = T[i][0] * R[j][0] + T[i][1] * R[j][1] + T[i][2] * R[j][2];
        W(i, j) = w;
        W(j, i) = w;
      }
    }
    out.inertia_world.push_back(W);
    X = x_new;
    Y = y_new;
    Z = z_new;
    o_prev = o;
  }
  return out;
}

// Bitwise equality (so +0 and −0 differ, and NaN equals itself).
template <typename M>
bool same_bits(const M& a, const M& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

// ---- an independent chain: Eigen transforms from the placements, AngleAxis joint motions ----
Isometry3d iso(const Placement& p) {
  Isometry3d T = Isometry3d::Identity();
  T.linear() = p.rotation;
  T.translation() = p.translation;
  return T;
}

struct Chain {
  std::vector<Isometry3d> joint, inertial;  // J_k, and link k's inertial frame
};

Chain chain(const ArmModel& m, const VectorXd& q) {
  Chain c;
  Isometry3d L = Isometry3d::Identity();
  for (int k = 0; k < m.dof(); ++k) {
    const Joint& j = m.joints[k];
    const Isometry3d J = L * iso(j.placement);
    L = J * Isometry3d(Eigen::AngleAxisd(q[k] + j.offset, j.axis));
    c.joint.push_back(J);
    c.inertial.push_back(L * iso(m.links[k].inertial_frame));
  }
  c.joint.push_back(L * iso(m.tip));
  return c;
}

std::vector<VectorXd> test_states(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  std::vector<VectorXd> qs{VectorXd::Zero(n), VectorXd::Constant(n, -0.0), VectorXd::Constant(n, kPi / 2)};
  VectorXd mixed(n);  // exact zeros and negative angles: every sign of zero the recursion can make
  for (int i = 0; i < n; ++i) mixed[i] = i % 2 ? 0.0 : -2.5;
  qs.push_back(mixed);
  for (int s = 0; s < 20; ++s) {
    VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = u(gen);
    qs.push_back(q);
  }
  return qs;
}

TEST(Placements, RotationKindsAreClassifiedExactly) {
  EXPECT_EQ(rotation_kind(Matrix3d::Identity()), RotationKind::identity);
  const Vector3d axes[3] = {Vector3d::UnitX(), Vector3d::UnitY(), Vector3d::UnitZ()};
  const RotationKind kinds[3] = {RotationKind::x, RotationKind::y, RotationKind::z};
  for (int a = 0; a < 3; ++a) {
    for (double angle : {0.3, -2.0, kPi / 2}) {
      const Matrix3d R = Eigen::AngleAxisd(angle, axes[a]).toRotationMatrix();
      EXPECT_EQ(rotation_kind(R), kinds[a]) << a << " " << angle;
      EXPECT_EQ(make_placement(R, Vector3d::Zero()).kind, kinds[a]);
    }
  }
  const Matrix3d G = Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_EQ(rotation_kind(G), RotationKind::general);
  Matrix3d not_rotation = Matrix3d::Identity();
  not_rotation(0, 0) = -1.0;  // a reflection
  EXPECT_THROW(make_placement(not_rotation, Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(make_placement(2.0 * G, Vector3d::Zero()), std::invalid_argument);

  EXPECT_EQ(make_joint("j", Placement{}, Vector3d(0, 0, 2)).axis_kind, RotationKind::z);
  EXPECT_EQ(make_joint("j", Placement{}, Vector3d(0, 0, -1)).axis_kind, RotationKind::general);
  EXPECT_EQ(make_joint("j", Placement{}, Vector3d(0, 1, 0)).axis_kind, RotationKind::y);
  EXPECT_THROW(make_joint("j", Placement{}, Vector3d::Zero()), std::invalid_argument);
}

TEST(Placements, StructureChecksRejectKindsThatDoNotFit) {
  ArmModel m = test::ur3_nominal();
  EXPECT_NO_THROW(check_structure(m));
  ArmModel bad = m;
  // joint 3's placement is Rot_x(0), kept as kind x by the DH builder; the identity fits it too
  // (then link 2's inertial frame, the same Rot_x(0) of kind x, is no longer the same placement)
  bad.joints[2].placement.kind = RotationKind::identity;
  bad.links[1].inertial_at = InertialAt::placed;
  EXPECT_NO_THROW(check_structure(bad));
  bad.joints[1].placement.kind = RotationKind::z;  // Rot_x(pi/2) is not a z rotation
  EXPECT_THROW(check_structure(bad), std::invalid_argument);
  EXPECT_THROW(ArmData{bad}, std::invalid_argument);
  bad = m;
  bad.joints[3].axis = Vector3d(0, 0, 2);
  EXPECT_THROW(check_structure(bad), std::invalid_argument);
  bad = m;
  bad.links.pop_back();
  EXPECT_THROW(check_structure(bad), std::invalid_argument);
  // the forward-kinematics shortcut of an inertial frame must be true
  EXPECT_EQ(m.links[2].inertial_at, InertialAt::next_joint);
  bad = m;
  bad.links[2].inertial_at = InertialAt::link;  // DH frame 3 is not the link frame
  EXPECT_THROW(check_structure(bad), std::invalid_argument);
  bad = m;
  bad.links[2].inertial_frame.translation.x() += 1e-3;  // no longer the next joint's placement
  EXPECT_THROW(check_structure(bad), std::invalid_argument);
  bad.links[2].inertial_at = InertialAt::placed;  // always true
  EXPECT_NO_THROW(check_structure(bad));
}

// A DH-built model's forward kinematics is the DH recursion bit for bit (every FK output, with the
// sign of every zero), so every result computed from a DH table is unchanged by placements. Also
// through the general loop (one link's inertial frame marked `placed` takes the whole chain off
// the DH-shaped fast path): its extra "+ 0 y" terms and branches change no bit either.
TEST(Placements, DhModelsReproduceTheDhRecursionBitForBit) {
  std::vector<ArmModel> arms{test::ur3_nominal()};
  for (int n : {1, 2, 5, 7}) arms.push_back(test::random_arm(n, 40u + static_cast<unsigned>(n)));
  for (std::size_t i = 0, count = arms.size(); i < count; ++i) {
    ArmModel general = arms[i];
    general.links[0].inertial_at = InertialAt::placed;
    general.name += " (general loop)";
    arms.push_back(general);
  }
  for (const ArmModel& m : arms) {
    ArmData d(m);
    for (const VectorXd& q : test_states(m.dof(), 3)) {
      forward_kinematics(m, d, q);
      const DhFk ref = dh_recursion(m, q);
      for (int k = 0; k < m.dof(); ++k) {
        EXPECT_TRUE(same_bits(d.rotation[k], ref.rotation[k])) << m.name << " k=" << k;
        EXPECT_TRUE(same_bits(d.origin[k], ref.origin[k])) << m.name << " k=" << k;
        EXPECT_TRUE(same_bits(d.com[k], ref.com[k])) << m.name << " k=" << k;
        EXPECT_TRUE(same_bits(d.joint_axis[k], ref.joint_axis[k])) << m.name << " k=" << k;
        EXPECT_TRUE(same_bits(d.joint_origin[k], ref.joint_origin[k])) << m.name << " k=" << k;
        EXPECT_TRUE(same_bits(d.plucker[k], ref.plucker[k])) << m.name << " k=" << k;
        EXPECT_TRUE(same_bits(d.inertia_world[k], ref.inertia_world[k])) << m.name << " k=" << k;
      }
    }
  }
}

// The DH builder: products of homogeneous Rot_z Trans_z Trans_x Rot_x matrices.
TEST(Placements, DhBuilderMatchesHomogeneousDhTransforms) {
  for (const ArmModel& m : {test::ur3_nominal(), test::random_arm(6, 9u)}) {
    ArmData d(m);
    for (const VectorXd& q : test_states(m.dof(), 5)) {
      forward_kinematics(m, d, q);
      Matrix4d T = Matrix4d::Identity();
      for (int k = 0; k < m.dof(); ++k) {
        const DhParams& l = m.dh[k];
        const double th = q[k] + l.theta_offset;
        Matrix4d rz = Matrix4d::Identity(), tz = Matrix4d::Identity(), tx = Matrix4d::Identity(),
                 rx = Matrix4d::Identity();
        rz.topLeftCorner<2, 2>() << std::cos(th), -std::sin(th), std::sin(th), std::cos(th);
        tz(2, 3) = l.d;
        tx(0, 3) = l.a;
        rx.block<2, 2>(1, 1) << std::cos(l.alpha), -std::sin(l.alpha), std::sin(l.alpha), std::cos(l.alpha);
        const Matrix4d prev = T;
        T = T * rz * tz * tx * rx;
        EXPECT_LT((d.rotation[k] - T.topLeftCorner<3, 3>()).norm(), 1e-13);
        EXPECT_LT((d.origin[k] - T.topRightCorner<3, 1>()).norm(), 1e-13);
        EXPECT_LT((d.com[k] - (T.topLeftCorner<3, 3>() * m.links[k].com + T.topRightCorner<3, 1>())).norm(), 1e-13);
        EXPECT_LT((d.joint_axis[k] - prev.block<3, 1>(0, 2)).norm(), 1e-13);
        EXPECT_LT((d.joint_origin[k] - prev.topRightCorner<3, 1>()).norm(), 1e-13);
      }
    }
  }
}

// General placements (every rotation and axis kind, offsets, inertial frames, a tip) against the
// independent chain of Eigen transforms.
TEST(Placements, ForwardKinematicsOfGeneralPlacementsMatchesEigenTransforms) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const ArmModel m = test::random_placed_arm(static_cast<int>(3 + seed), seed);
    ArmData d(m);
    for (const VectorXd& q : test_states(m.dof(), seed)) {
      forward_kinematics(m, d, q);
      const Chain c = chain(m, q);
      for (int k = 0; k < m.dof(); ++k) {
        const Isometry3d& J = c.joint[k];
        const Isometry3d& In = c.inertial[k];
        EXPECT_LT((d.joint_origin[k] - J.translation()).norm(), 1e-13) << seed << " k=" << k;
        EXPECT_LT((d.joint_axis[k] - J.linear() * m.joints[k].axis).norm(), 1e-13) << seed << " k=" << k;
        EXPECT_LT((d.origin[k] - c.joint[k + 1].translation()).norm(), 1e-13) << seed << " k=" << k;
        EXPECT_LT((d.rotation[k] - In.linear()).norm(), 1e-13) << seed << " k=" << k;
        EXPECT_LT((d.com[k] - In * m.links[k].com).norm(), 1e-13) << seed << " k=" << k;
        const Matrix3d Iw = In.linear() * m.links[k].inertia * In.linear().transpose();
        EXPECT_LT((d.inertia_world[k] - Iw).norm(), 1e-15) << seed << " k=" << k;
        EXPECT_LT((d.plucker[k] - J.translation().cross(J.linear() * m.joints[k].axis)).norm(), 1e-13);
      }
    }
  }
}

TEST(Placements, RandomPlacedArmsExerciseEveryKind) {
  int placement_kinds[5] = {0, 0, 0, 0, 0}, axis_kinds[5] = {0, 0, 0, 0, 0};
  for (unsigned seed : {1u, 2u, 3u, 4u}) {
    const ArmModel m = test::random_placed_arm(static_cast<int>(3 + seed), seed);
    for (const Joint& j : m.joints) {
      ++placement_kinds[static_cast<int>(j.placement.kind)];
      ++axis_kinds[static_cast<int>(j.axis_kind)];
    }
  }
  for (int k = 0; k < 5; ++k) EXPECT_GT(placement_kinds[k], 0) << "placement kind " << k;
  for (int k = 1; k < 5; ++k) EXPECT_GT(axis_kinds[k], 0) << "axis kind " << k;
}

}  // namespace
}  // namespace armtune
