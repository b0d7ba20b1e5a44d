// A standard Denavit–Hartenberg table as joint placements (method.md §1.1).
//
// DH frame i follows frame i-1 by Rot_z(q_i + theta_offset_i) · Trans_z(d_i) · Trans_x(a_i) · Rot_x(alpha_i);
// joint i turns about z_{i-1}. In the placement model of arm_model.hpp (k = i - 1 = 0..n-1):
//   joints[k].placement = F_{k-1} (identity for k = 0), axis z, offset theta_offset_k;
//   links[k].inertial_frame = F_k, so link k's CoM and inertia stay in DH frame k+1 as tabulated;
//   tip = F_{n-1} (DH frame n);
// with F_k = Trans(a_k, 0, d_k) · Rot_x(alpha_k), cos/sin of alpha evaluated once here and the
// rotation kind x (even for alpha = 0), so that forward kinematics performs exactly the
// operations of the DH recursion: results are bit-identical to a DH-specific implementation.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "armtune/plants/arm_model.hpp"

namespace armtune {

// One DH row with the mass properties of the link it ends, both in DH frame i.
struct DhLink {
  double d = 0.0;                                     // m
  double a = 0.0;                                     // m
  double alpha = 0.0;                                 // rad
  double theta_offset = 0.0;                          // rad, added to the joint angle
  double mass = 0.0;                                  // kg, > 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // m, centre of mass in frame i
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg·m², about the CoM, axes of frame i
};

// F = Trans(a, 0, d) · Rot_x(alpha): the fixed part of a DH step.
Placement dh_placement(double d, double a, double alpha);

// The model of a DH table (n = table.size() >= 1): joints, links, tip and the DH rows; joints
// named joint1..n, links link1..n. Everything else (gravity, limits, friction, armature) keeps
// ArmModel's defaults, limits and friction empty, position limits ±inf. Throws
// std::invalid_argument for an empty table or a non-finite entry.
ArmModel dh_arm(const std::vector<DhLink>& table);

}  // namespace armtune
