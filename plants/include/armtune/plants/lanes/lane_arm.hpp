// The arm as the lane kernels see it (method.md §1.1, joint placements): for each joint k a fixed
// placement — the rotation and translation from the frame of link k−1 (the base for k = 0) to
// the frame of joint k, whose z axis is the joint axis — and link k's mass properties in its own
// frame, which is the joint frame rotated by q_k + theta_offset_k about that z axis. Lane-
// invariant: every lane of a batch simulates the same arm.
//
// lane_arm(model) is the ONE place that knows the arm description: it turns today's standard
// DH table into placements (frame k+1 = frame k · Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α), so
// joint k+1 sits at Trans_z(d_k) Trans_x(a_k) Rot_x(α_k) in link k's frame). An arm described by
// general joint placements and axes needs only another version of that function (an axis other
// than z is folded into the placement rotation and the link's mass properties).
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

// The placement form of a DH arm (see the file comment). Throws std::invalid_argument for an
// empty model or an armature vector whose size is neither 0 nor n.
LaneArm lane_arm(const ArmModel& model);

}  // namespace armtune::lanes
