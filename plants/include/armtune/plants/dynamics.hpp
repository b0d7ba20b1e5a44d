// Analytic rigid-body dynamics of a serial arm of revolute joints (method.md §1.4–§1.9):
//   M(q) ddq + C(q,dq) dq + G(q) = tau
// Free functions on (ArmModel, ArmData): recursive Newton–Euler (RNEA), composite rigid body
// (CRBA), the Christoffel Coriolis matrix and its product with a vector, gravity, and forward
// dynamics. All quantities are computed in base coordinates: forward_kinematics places the
// frames from the joint placements (arm_model.hpp) and rotates each link's inertia once per
// call; the other algorithms only read its outputs (joint axes and origins, CoMs, world
// inertias, the next joint's origin).
//
// Conventions used throughout (n = model.dof()):
//   - joints and links are numbered k = 0..n-1; joint k turns link k about its axis through
//     the origin of its joint frame J_k (for a DH table: z_k of DH frame k, link k = DH link k+1).
//   - q: joint positions, rad (n); dq: joint rates, rad/s (n); ddq: joint accelerations,
//     rad/s² (n); tau: joint torques, N·m (n). All are taken by Eigen::Ref: pass a VectorXd
//     (or a contiguous block) — an expression would be evaluated into a temporary that allocates.
//   - armature (reflected rotor inertia, kg·m², n or empty = none) is added to M's diagonal and
//     to inverse dynamics as armature ⊙ ddq; it plays no part in C or G.
//
// Every algorithm writes into the workspace and returns a reference to its output there; the
// reference stays valid until the next call that writes the same output. No algorithm call
// allocates (size mismatches throw std::invalid_argument before anything is written).
// An ArmData is sized for one model's dof; it may be reused with any model of the same dof
// (e.g. nominal and perturbed arm). It is not thread-safe: one workspace per thread.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <vector>

#include "armtune/plants/arm_model.hpp"

namespace armtune {

struct ArmData {
  // Sizes everything for model.dof() (>= 1). Throws std::invalid_argument for an empty model, a
  // model check_structure() rejects, or an armature vector whose size is neither 0 nor n.
  explicit ArmData(const ArmModel& model);

  int n = 0;  // dof

  // --- Forward kinematics (written by forward_kinematics and by every algorithm below) ---
  // Base coordinates, index k = 0..n-1 (for a DH table the frames named are DH frames).
  std::vector<Eigen::Matrix3d> rotation;       // axes of link k's inertial frame (DH frame k+1), columns x,y,z
  std::vector<Eigen::Vector3d> origin;         // origin of joint frame k+1 (the tip frame for k = n-1):
                                               // a point of link k on joint k+1's axis (DH frame k+1), m
  std::vector<Eigen::Vector3d> com;            // centre of mass of link k, m
  std::vector<Eigen::Vector3d> joint_axis;     // unit axis of joint k (z of DH frame k)
  std::vector<Eigen::Vector3d> joint_origin;   // origin of joint frame k, a point on joint k's axis, m
  std::vector<Eigen::Matrix3d> inertia_world;  // link k's inertia about its CoM, base axes, kg·m²

  // --- Outputs ---
  Eigen::VectorXd tau;   // inverse_dynamics, N·m (n)
  Eigen::MatrixXd M;     // mass_matrix, kg·m² (n×n), symmetric, armature included
  Eigen::MatrixXd C;     // coriolis_matrix, N·m·s/rad (n×n)
  Eigen::VectorXd cv;    // coriolis_times, N·m (n)
  Eigen::VectorXd g;     // gravity, N·m (n)
  Eigen::VectorXd bias;  // forward_dynamics: C(q,dq) dq + G(q), N·m (n)
  Eigen::VectorXd ddq;   // forward_dynamics, rad/s² (n)
  Eigen::MatrixXd ldlt;  // forward_dynamics: M = L D Lᵀ, L (unit lower) below the diagonal, D on it
                         // (n×n); the strict upper triangle is not written

  // --- Temporaries ---
  std::vector<Eigen::Vector3d> force;         // Newton–Euler: net force on link k, N
  std::vector<Eigen::Vector3d> moment;        // Newton–Euler: net moment of link k about the base origin, N·m
  std::vector<Eigen::Vector3d> plucker;       // joint_origin × joint_axis (moment of joint k's line), m
  std::vector<Eigen::Matrix3d> comp_inertia;  // CRBA: subtree k's inertia about the base origin, kg·m²
  std::vector<Eigen::Vector3d> comp_first;    // CRBA: subtree k's first moment Σ m c, kg·m
  std::vector<double> comp_mass;              // CRBA: subtree k's mass, kg
  Eigen::VectorXd ldlt_inv_d;                 // forward_dynamics: 1 / D_kk (n)
  Eigen::VectorXd unit;                       // coriolis_matrix: unit rate vector (n)
  Eigen::VectorXd zero;                       // zeros (n)
};

// Link frames, CoMs, joint axes and world inertias for q (rad, n) into data (see ArmData).
void forward_kinematics(const ArmModel& model, ArmData& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// Inverse dynamics by RNEA: tau = M(q) ddq + C(q,dq) dq + G(q) (armature included), N·m (n).
// q rad (n), dq rad/s (n), ddq rad/s² (n). Gravity is model.gravity (base frame). -> data.tau
const Eigen::VectorXd& inverse_dynamics(const ArmModel& model, ArmData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                        const Eigen::Ref<const Eigen::VectorXd>& ddq);

// Joint-space inertia M(q) by CRBA, kg·m² (n×n), exactly symmetric, armature on the diagonal.
// q rad (n). -> data.M
const Eigen::MatrixXd& mass_matrix(const ArmModel& model, ArmData& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// The Coriolis/centrifugal matrix C(q,dq) of the Christoffel symbols of the first kind,
//   C_kj = Σ_i ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) dq_i,
// so Ṁ − 2C is skew-symmetric and C(q,dq) v = C(q,v) dq. N·m·s/rad (n×n); column j is
// coriolis_times(q, dq, e_j). q rad (n), dq rad/s (n). -> data.C
const Eigen::MatrixXd& coriolis_matrix(const ArmModel& model, ArmData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                       const Eigen::Ref<const Eigen::VectorXd>& dq);

// C(q,dq) v for any v (rad/s, n) without forming C: a Newton–Euler pass with two rates (dq
// drives the frames, v the bodies) whose rotational term is symmetrised so that the result is
// the Christoffel product above. N·m (n). q rad (n), dq rad/s (n). -> data.cv
const Eigen::VectorXd& coriolis_times(const ArmModel& model, ArmData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& dq,
                                      const Eigen::Ref<const Eigen::VectorXd>& v);

// The two-rate (Slotine–Li) inverse dynamics in one Newton–Euler pass:
//   tau = M(q) a + C(q,dq) v + G(q)   (armature ⊙ a included), N·m (n),
// with C the Christoffel matrix of coriolis_matrix (so C(q,dq) v is coriolis_times' product).
// With v = dq it is inverse_dynamics(q, dq, a); with a = 0 and zero gravity it is
// coriolis_times(q, dq, v). Used by the sliding-mode laws for τ_eq = M0 q̈_r + C0 q̇_r + G0
// (method.md §3.1). q rad (n), dq rad/s (n), v rad/s (n), a rad/s² (n). -> data.tau
const Eigen::VectorXd& inverse_dynamics_two_rate(const ArmModel& model, ArmData& data,
                                                 const Eigen::Ref<const Eigen::VectorXd>& q,
                                                 const Eigen::Ref<const Eigen::VectorXd>& dq,
                                                 const Eigen::Ref<const Eigen::VectorXd>& v,
                                                 const Eigen::Ref<const Eigen::VectorXd>& a);

// Gravity torque G(q) = ∂U/∂q, N·m (n), from model.gravity. q rad (n). -> data.g
const Eigen::VectorXd& gravity(const ArmModel& model, ArmData& data, const Eigen::Ref<const Eigen::VectorXd>& q);

// Forward dynamics ddq = M(q)⁻¹ (tau − C(q,dq) dq − G(q)), rad/s² (n), by one RNEA (bias), CRBA
// (both on one forward-kinematics pass) and an LDLᵀ factorisation kept in data.ldlt (unrolled
// for n = 6). q rad (n), dq rad/s (n), tau N·m (n).
// Also leaves data.M and data.bias. Throws std::runtime_error if M is not positive definite.
// -> data.ddq
const Eigen::VectorXd& forward_dynamics(const ArmModel& model, ArmData& data,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        const Eigen::Ref<const Eigen::VectorXd>& dq,
                                        const Eigen::Ref<const Eigen::VectorXd>& tau);

}  // namespace armtune
