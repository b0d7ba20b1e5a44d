// The arm as the lane kernels see it (method.md §1.1, joint placements): for each joint k a fixed
// placement — the rotation and translation from the frame of link k−1 (the base for k = 0) to
// the frame of joint k, whose z axis is the joint axis — and link k's mass properties in its own
// frame, which is the joint frame rotated by q_k + theta_offset_k about that z axis. Lane-
// invariant: every lane of a batch simulates the same arm.
//
// lane_arm(model) is the ONE place that reads the arm model (arm_model.hpp: any DH or URDF arm).
// A joint axis other than +z is folded in: with A_k a rotation taking e_z to joint k's axis,
// Rot(axis, θ) = A_k Rot_z(θ) A_kᵀ, so the lane link frame L_k A_k turns about its own z and
// joint k's lane placement is A_{k−1}ᵀ · placement_k · A_k; link k's mass properties move into
// that frame likewise. For z axes (every DH arm) A_k is the identity and the placements keep
// their bits; for x and y axes A_k is a permutation (exact); for others it is computed.
#pragma once

#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/lanes/lane_views.hpp"

namespace armtune::lanes {

struct LaneArm {
  int n = 0;
  std::vector<double> rotation, translation, theta_offset, mass, com, inertia, armature;
  double gravity[3] = {0.0, 0.0, 0.0};
  LaneArmView view() const;
};

// The lane form of an arm (see the file comment). Throws std::invalid_argument for an empty
// model, links not matching joints or an armature vector whose size is neither 0 nor n.
LaneArm lane_arm(const ArmModel& model);

}  // namespace armtune::lanes
