// Arm description: an immutable serial-chain model in standard Denavit–Hartenberg form
// (SPEC §1). Algorithms (dynamics.hpp) are free functions on (ArmModel, ArmData).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace armtune {

// One link of a serial arm, standard DH convention: frame i follows frame i-1 by
//   Rot_z(theta_i + theta_offset) · Trans_z(d) · Trans_x(a) · Rot_x(alpha);
// joint i is revolute about z_{i-1}. Mass properties are of link i, in frame i.
struct LinkParams {
  double d = 0.0;             // m
  double a = 0.0;             // m
  double alpha = 0.0;         // rad
  double theta_offset = 0.0;  // rad, added to the joint angle
  double mass = 0.0;          // kg, > 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();       // m, centre of mass in frame i
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg·m², about the CoM, axes of frame i
};

// Plant-side joint friction, F(dq) = Fc ⊙ tanh(dq/eps) + Fv ⊙ dq
//   [+ (Fs − Fc) ⊙ exp(−(dq/vs)²) ⊙ tanh(dq/eps) when stribeck]. All vectors n, N·m or N·m·s/rad.
struct FrictionParams {
  Eigen::VectorXd coulomb;   // Fc, N·m
  Eigen::VectorXd viscous;   // Fv, N·m·s/rad
  Eigen::VectorXd static_;   // Fs, N·m (used when stribeck)
  double stribeck_velocity = 0.01;  // vs, rad/s
  double smoothing = 1e-3;          // eps, rad/s
  bool stribeck = false;
};

struct ArmModel {
  std::string name;
  std::vector<LinkParams> links;
  Eigen::Vector3d gravity = Eigen::Vector3d(0, 0, -9.81);  // m/s², base frame
  Eigen::VectorXd effort_limit;    // N·m (n)
  Eigen::VectorXd velocity_limit;  // rad/s (n)
  Eigen::VectorXd armature;        // kg·m² added to M's diagonal (n), default 0
  FrictionParams friction;

  int dof() const { return static_cast<int>(links.size()); }
};

// Perturbation of a model (SPEC §1 "nominal vs true"): per-link factors on mass and on the
// inertia tensor, and CoM offsets (m, frame i) added to the nominal CoM.
struct Perturbation {
  Eigen::VectorXd mass_factor;     // (n), 1 = nominal
  Eigen::VectorXd inertia_factor;  // (n)
  std::vector<Eigen::Vector3d> com_offset;  // (n) or empty
};

// The true (plant) model from the nominal one.
ArmModel perturbed(const ArmModel& nominal, const Perturbation& p);

}  // namespace armtune
