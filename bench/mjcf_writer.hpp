// MJCF (MuJoCo's XML model format) of an armtune ArmModel, for the MuJoCo peer benchmark
// (docs/benchmarks.md). Pure text generation: no MuJoCo dependency.
//
// Mapping (standard DH, SPEC §1, ArmModel's conventions):
// - MJCF body k (k = 1..n) has the frame F_k = DH frame k-1 · Rot_z(q_k + theta_offset_k), i.e.
//   the frame that joint k turns: its hinge sits at the body origin with axis (0 0 1) = z_{k-1},
//   so MuJoCo's qpos_k is exactly the DH joint angle q_k (theta_offset is baked into the body
//   orientation; qpos0 = 0).
// - DH frame k = F_k · Trans_z(d_k) Trans_x(a_k) Rot_x(alpha_k), so link k's inertial is
//   pos = (a_k, 0, d_k) + Rx(alpha_k) com_k and fullinertia = Rx(alpha_k) I_k Rx(alpha_k)ᵀ
//   (inertia about the CoM), and body k+1 sits at pos (a_k, 0, d_k), quat Rx(alpha_k)·Rz(offset_{k+1}).
// - No geoms (so no contacts), contact/constraint disabled, no damping, armature or frictionloss:
//   friction and disturbances are applied by the caller as joint torques, as armtune does.
//   A model with non-zero armature is rejected (the comparison runs without it).
#pragma once

#include <string>

#include "armtune/plants/arm_model.hpp"

namespace armtune::bench {

enum class MjcfIntegrator { rk4, euler };

// The MJCF document of `model`: gravity = model.gravity (m/s²), timestep h (s, > 0),
// integrator RK4 or Euler. Numbers are written with 17 significant digits (round-trip exact).
// Throws std::invalid_argument for a non-positive h or a model with armature.
std::string arm_to_mjcf(const ArmModel& model, double h, MjcfIntegrator integrator);

}  // namespace armtune::bench
