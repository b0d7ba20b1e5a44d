// MJCF (MuJoCo's XML model format) of an ArmModel: for `armtune export-mjcf` (a model to open in
// MuJoCo's viewer) and for the MuJoCo peer benchmark. Pure text generation: no MuJoCo dependency.
//
// Mapping (the placement model of arm_model.hpp, Pinocchio's, which is also MuJoCo's):
// - MJCF body k (named after link k) is link k's frame: pos/quat = joints[k].placement ·
//   Rot(axis_k, offset_k) in the parent body, so its hinge (at the body origin, axis = the
//   joint's axis) makes MuJoCo's qpos_k exactly armtune's q_k (qpos0 = 0);
// - its <inertial> is link k's CoM (inertial frame · com) and inertia about it in the link frame,
//   written in principal form (quat, diaginertia); compiler inertiafromgeom="false", so geoms
//   never add mass;
// - gravity = model.gravity; the tip frame is a site named "tip" in the last body;
// - armature is written on every joint (MuJoCo adds it to M's diagonal, as armtune does).
// Optional parts (MjcfOptions): joint damping = viscous friction and frictionloss = Coulomb
// friction (MuJoCo's frictionloss is hard dry friction where armtune smooths it with tanh), joint
// ranges where the position limits are finite, one motor per joint limited to ± the effort limit,
// and for the viewer one box per link with the link's mass and inertia (its equivalent-inertia
// box, contype = conaffinity = 0: no contacts).
#pragma once

#include <string>

#include "armtune/plants/arm_model.hpp"

namespace armtune {

enum class MjcfIntegrator { mujoco_default, euler, rk4 };

struct MjcfOptions {
  double timestep = 0.0;  // s, > 0; 0 = not written (MuJoCo's default)
  MjcfIntegrator integrator = MjcfIntegrator::mujoco_default;
  bool joint_friction = false;       // damping and frictionloss from model.friction
  bool joint_limits = false;         // range (limited) where position limits are finite
  bool motors = false;               // <actuator><motor>, ctrlrange = ± effort limit
  bool inertia_boxes = false;        // a box geom per link, for the viewer
  bool disable_constraints = false;  // <flag contact="disable" constraint="disable"/>
};

// The MJCF document of `model`. Numbers are written with 17 significant digits (round-trip
// exact). Throws std::invalid_argument for a negative timestep or a model check_structure()
// rejects.
std::string arm_to_mjcf(const ArmModel& model, const MjcfOptions& options);

}  // namespace armtune
