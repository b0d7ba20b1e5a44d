// Arm description: an immutable serial-chain model of revolute joints placed by general rigid
// transforms (method.md §1.1, Pinocchio's placement model). Algorithms (dynamics.hpp) are free
// functions on (ArmModel, ArmData). A DH table (dh.hpp) and a URDF (readers/urdf_reader.hpp)
// are two ways to build one.
//
// Frames, for joint/link k = 0..n-1:
//   joint frame J_k = L_{k-1} · joints[k].placement        (L_{-1} = the base frame)
//   link frame  L_k = J_k · Rot(joints[k].axis, q_k + joints[k].offset)
//   inertial frame of link k = L_k · links[k].inertial_frame
//   tip frame = L_{n-1} · tip
// Link k's mass properties (mass, CoM, inertia about the CoM) are given in its inertial frame,
// which is fixed in the link frame (URDF's <inertial><origin>; a DH table's frame i).
//
// What forward kinematics reads, per joint/link (the data a vectorised FK needs): the fixed
// rotation and translation of the joint placement with its RotationKind, the axis with its kind
// and the offset; the link's mass, CoM and inertia with where its inertial frame is (InertialAt,
// plus the inertial placement when it is `placed`); the tip placement. Names, the DH rows and
// the limits are descriptive only.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace armtune {

// How a rotation matrix is structured, so that forward kinematics applies it with exactly the
// operations it needs (method.md §1.1): the identity, an elementary rotation about a frame axis
// (cos/sin read from the matrix), or a general rotation. make_placement() picks the most special
// kind; a builder may choose a more general one that still fits (general always fits, x/y/z fit
// the identity too): the DH builder keeps x for alpha = 0 so that forward kinematics repeats the
// DH recursion's operations exactly.
enum class RotationKind { identity, x, y, z, general };

// A rigid transform from a parent frame to a child frame.
struct Placement {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: child axes in parent coordinates
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // child origin in parent coordinates, m
  RotationKind kind = RotationKind::identity;              // structure of `rotation`
};

// A placement with its rotation classified exactly (no tolerance): `rotation` must be a rotation
// matrix (orthonormal to 1e-9, det +1); throws std::invalid_argument otherwise.
Placement make_placement(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation);

// The kind of `rotation` (exact structure only; RotationKind::general when unstructured).
RotationKind rotation_kind(const Eigen::Matrix3d& rotation);

// A revolute joint. Its axis kind is x, y or z when `axis` is exactly that unit vector
// (Pinocchio's RX/RY/RZ joints), else general (RevoluteUnaligned).
struct Joint {
  std::string name;
  Placement placement;                              // joint frame in the parent link's frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit rotation axis, joint frame
  RotationKind axis_kind = RotationKind::z;         // x, y, z or general (never identity)
  double offset = 0.0;                              // rad, added to q_k (a DH theta_offset; 0 from a URDF)
};

// The joint for `axis` (normalised; throws std::invalid_argument for a zero or non-finite axis),
// with axis_kind classified exactly.
Joint make_joint(const std::string& name, const Placement& placement, const Eigen::Vector3d& axis, double offset = 0.0);

// Where a link's inertial frame is, as a shortcut for forward kinematics: `placed` (apply
// inertial_frame to the link frame; always correct), `link` (inertial_frame is the identity: the
// link frame itself, as a URDF reader leaves it) or `next_joint` (inertial_frame equals the next
// joint's placement, or the tip's for the last link: DH frame i+1, which forward kinematics has
// just computed). check_structure() verifies the claim exactly.
enum class InertialAt { placed, link, next_joint };

// The rigid body a joint moves.
struct Link {
  std::string name;
  double mass = 0.0;                                  // kg, > 0
  Placement inertial_frame;                           // inertial frame in the link frame
  InertialAt inertial_at = InertialAt::placed;        // see InertialAt
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // centre of mass in the inertial frame, m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the CoM, inertial-frame axes, kg·m²
};

// One row of a standard DH table, kept for reports when the placements were built from one
// (dh.hpp); the algorithms never read it.
struct DhParams {
  double d = 0.0;             // m
  double a = 0.0;             // m
  double alpha = 0.0;         // rad
  double theta_offset = 0.0;  // rad
};

// Plant-side joint friction, F(dq) = Fc ⊙ tanh(dq/eps) + Fv ⊙ dq
//   [+ (Fs − Fc) ⊙ exp(−(dq/vs)²) ⊙ tanh(dq/eps) when stribeck]. All vectors n, N·m or N·m·s/rad.
struct FrictionParams {
  Eigen::VectorXd coulomb;          // Fc, N·m
  Eigen::VectorXd viscous;          // Fv, N·m·s/rad
  Eigen::VectorXd static_;          // Fs, N·m (used when stribeck)
  double stribeck_velocity = 0.01;  // vs, rad/s
  double smoothing = 1e-3;          // eps, rad/s
  bool stribeck = false;
};

struct ArmModel {
  std::string name;
  std::string source;         // where it was read from (file name), for reports; may be empty
  std::vector<Joint> joints;  // n
  std::vector<Link> links;    // n, links[k] is moved by joints[k]
  Placement tip;              // tip (flange) frame in the last link's frame
  std::vector<DhParams> dh;   // the DH table the placements came from (n), or empty
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // m/s², base frame
  Eigen::VectorXd effort_limit;                            // N·m (n)
  Eigen::VectorXd velocity_limit;                          // rad/s (n)
  Eigen::VectorXd position_lower;                          // rad (n), −inf = none (stored for exports, not enforced)
  Eigen::VectorXd position_upper;                          // rad (n), +inf = none
  Eigen::VectorXd armature;                                // kg·m² added to M's diagonal (n), default 0
  FrictionParams friction;

  int dof() const { return static_cast<int>(joints.size()); }
};

// Checks what the algorithms rely on: as many links as joints (>= 1), every placement's kind
// fitting its rotation, every inertial_at true to its inertial frame, unit joint axes matching their kinds, a DH table of 0 or n rows.
// Throws std::invalid_argument naming the first problem.
void check_structure(const ArmModel& model);

// Perturbation of a model (method.md §1.2 "nominal vs true"): per-link factors on mass and on the
// inertia tensor, and CoM offsets (m, link k's inertial frame) added to the nominal CoM.
struct Perturbation {
  Eigen::VectorXd mass_factor;              // (n), 1 = nominal
  Eigen::VectorXd inertia_factor;           // (n)
  std::vector<Eigen::Vector3d> com_offset;  // (n) or empty
};

// The true (plant) model from the nominal one.
ArmModel perturbed(const ArmModel& nominal, const Perturbation& p);

}  // namespace armtune
