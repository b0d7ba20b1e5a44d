// Joint placements and axes → the lane kernels' z-axis placements (lane_arm.hpp, method.md §1.1).
#include "armtune/plants/lanes/lane_arm.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace armtune::lanes {

LaneArmView LaneArm::view() const {
  LaneArmView v;
  v.n = n;
  v.rotation = rotation.data();
  v.translation = translation.data();
  v.theta_offset = theta_offset.data();
  v.mass = mass.data();
  v.com = com.data();
  v.inertia = inertia.data();
  v.armature = armature.data();
  for (int i = 0; i < 3; ++i) v.gravity[i] = gravity[i];
  return v;
}

namespace {

// A rotation A whose third column is the joint axis, so that Rot(axis, θ) = A Rot_z(θ) Aᵀ. For
// the frame axes it is the identity or a cyclic permutation (exact 0s and 1s: a DH or an
// axis-aligned URDF arm keeps its placements' bits); for any other axis a right-handed frame
// completed from the axis.
Eigen::Matrix3d axis_frame(const Joint& joint) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  switch (joint.axis_kind) {
    case RotationKind::identity:
    case RotationKind::z:
      return Eigen::Matrix3d::Identity();
    case RotationKind::x:  // columns e_y, e_z, e_x
      A(1, 0) = A(2, 1) = A(0, 2) = 1.0;
      return A;
    case RotationKind::y:  // columns e_z, e_x, e_y
      A(2, 0) = A(0, 1) = A(1, 2) = 1.0;
      return A;
    case RotationKind::general:
      break;
  }
  const Eigen::Vector3d z = joint.axis.normalized();
  // The frame axis least aligned with z gives the first column by Gram–Schmidt.
  Eigen::Index least = 0;
  z.cwiseAbs().minCoeff(&least);
  Eigen::Vector3d x = Eigen::Vector3d::Unit(least) - z(least) * z;
  x.normalize();
  A.col(0) = x;
  A.col(1) = z.cross(x);
  A.col(2) = z;
  return A;
}

// Link k's mass properties in the lane link frame L_k A_k: the inertial frame F (in L_k) becomes
// Aᵀ F, so com = Aᵀ (F.t + F.R c) and inertia = (Aᵀ F.R) I (Aᵀ F.R)ᵀ (upper triangle stored).
void place_mass(const Link& link, const Eigen::Matrix3d& A, double* com, double* inertia) {
  const Eigen::Matrix3d& Fr = link.inertial_frame.rotation;
  const Eigen::Vector3d& Ft = link.inertial_frame.translation;
  double c_link[3];
  for (int i = 0; i < 3; ++i) {
    double c = Ft(i);
    for (int j = 0; j < 3; ++j) c += Fr(i, j) * link.com(j);
    c_link[i] = c;
  }
  const Eigen::Matrix3d R = A.transpose() * Fr;
  for (int i = 0; i < 3; ++i) {
    double c = 0.0;
    for (int j = 0; j < 3; ++j) c += A(j, i) * c_link[j];
    com[i] = c;
  }
  double I[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double s = 0.0;
      for (int l = 0; l < 3; ++l)
        for (int m = 0; m < 3; ++m) s += R(i, l) * link.inertia(l, m) * R(j, m);
      I[i][j] = s;
    }
  const double upper[6] = {I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2]};
  for (int i = 0; i < 6; ++i) inertia[i] = upper[i];
}

}  // namespace

LaneArm lane_arm(const ArmModel& model) {
  const int n = model.dof();
  if (n < 1) throw std::invalid_argument("lane_arm: the model has no links");
  if (static_cast<int>(model.links.size()) != n)
    throw std::invalid_argument("lane_arm: the model must have as many links as joints");
  if (model.armature.size() != 0 && model.armature.size() != n)
    throw std::invalid_argument("lane_arm: model.armature must have 0 or n entries");
  LaneArm a;
  a.n = n;
  const std::size_t un = static_cast<std::size_t>(n);
  a.rotation.assign(9 * un, 0.0);
  a.translation.assign(3 * un, 0.0);
  a.theta_offset.resize(un);
  a.mass.resize(un);
  a.com.resize(3 * un);
  a.inertia.resize(6 * un);
  a.armature.assign(un, 0.0);
  for (int i = 0; i < 3; ++i) a.gravity[i] = model.gravity[i];
  Eigen::Matrix3d A_prev = Eigen::Matrix3d::Identity();
  for (int k = 0; k < n; ++k) {
    const std::size_t uk = static_cast<std::size_t>(k);
    const Joint& joint = model.joints[uk];
    const Link& link = model.links[uk];
    const Eigen::Matrix3d A = axis_frame(joint);
    // Lane placement k: A_{k-1}ᵀ (R_k, p_k) A_k. With identity As (every z-axis chain, DH
    // included) the products are by exact 0s and 1s and keep the placement's own numbers.
    const Eigen::Matrix3d R = A_prev.transpose() * joint.placement.rotation * A;
    const Eigen::Vector3d p = A_prev.transpose() * joint.placement.translation;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) a.rotation[9 * uk + static_cast<std::size_t>(3 * r + c)] = R(r, c);
      a.translation[3 * uk + static_cast<std::size_t>(r)] = p(r);
    }
    a.theta_offset[uk] = joint.offset;
    a.mass[uk] = link.mass;
    if (model.armature.size() == n) a.armature[uk] = model.armature[k];
    place_mass(link, A, &a.com[3 * uk], &a.inertia[6 * uk]);
    A_prev = A;
  }
  return a;
}

bool same_geometry(const LaneArmView& a, const LaneArmView& b) {
  if (a.n != b.n) return false;
  const auto same = [](const double* x, const double* y, int count) {
    for (int i = 0; i < count; ++i)
      if (!(x[i] == y[i]) || std::signbit(x[i]) != std::signbit(y[i])) return false;
    return true;
  };
  return same(a.rotation, b.rotation, 9 * a.n) && same(a.translation, b.translation, 3 * a.n) &&
         same(a.theta_offset, b.theta_offset, a.n) && same(a.com, b.com, 3 * a.n);
}

}  // namespace armtune::lanes
