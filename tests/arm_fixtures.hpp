// Arms built in code for tests: the UR3 of method.md §1.1 (the same numbers as configs/arms/ur3.toml,
// so a test can check the loader against it) and random serial arms of any length.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/dh.hpp"

namespace armtune::test {

// Inertia of a solid cylinder of mass m, radius r, length l about its centre, with its axis
// along coordinate `axis` (0 = x, 1 = y, 2 = z).
inline Eigen::Matrix3d cylinder_inertia(double m, double r, double l, int axis) {
  const double along = 0.5 * m * r * r;
  const double across = m * (3.0 * r * r + l * l) / 12.0;
  Eigen::Matrix3d I = Eigen::Matrix3d::Identity() * across;
  I(axis, axis) = along;
  return I;
}

inline ArmModel ur3_nominal() {
  const double pi = 3.14159265358979323846;
  const double d[6] = {0.1519, 0, 0, 0.11235, 0.08535, 0.0819};
  const double a[6] = {0, -0.24365, -0.21325, 0, 0, 0};
  const double al[6] = {pi / 2, 0, 0, pi / 2, -pi / 2, 0};
  const double mass[6] = {2.0, 3.42, 1.26, 0.8, 0.8, 0.35};
  const double com[6][3] = {{0, -0.02, 0}, {0.13, 0, 0.1157}, {0.05, 0, 0.0238},
                            {0, 0, 0.01},  {0, 0, 0.01},      {0, 0, -0.02}};
  // cylinder (radius, length, axis) per link, as documented in configs/arms/ur3.toml
  const double cyl_r[6] = {0.06, 0.054, 0.04, 0.03, 0.03, 0.03};
  const double cyl_l[6] = {0.15, 0.24365, 0.21325, 0.09, 0.09, 0.03};
  const int cyl_axis[6] = {1, 0, 0, 2, 2, 2};
  std::vector<DhLink> table;
  for (int i = 0; i < 6; ++i) {
    DhLink l;
    l.d = d[i];
    l.a = a[i];
    l.alpha = al[i];
    l.mass = mass[i];
    l.com = Eigen::Vector3d(com[i][0], com[i][1], com[i][2]);
    l.inertia = cylinder_inertia(mass[i], cyl_r[i], cyl_l[i], cyl_axis[i]);
    table.push_back(l);
  }
  ArmModel m = dh_arm(table);
  m.name = "ur3";
  m.effort_limit.resize(6);
  m.effort_limit << 56, 56, 28, 12, 12, 12;
  m.velocity_limit.resize(6);
  m.velocity_limit << pi, pi, pi, 2 * pi, 2 * pi, 2 * pi;
  m.armature = Eigen::VectorXd::Zero(6);
  m.friction.coulomb.resize(6);
  m.friction.coulomb << 0.8, 0.8, 0.5, 0.05, 0.05, 0.01;
  m.friction.viscous.resize(6);
  m.friction.viscous << 0.3, 0.3, 0.2, 0.02, 0.02, 0.005;
  m.friction.static_ = m.friction.coulomb * 1.2;
  return m;
}

// n values uniform in (−scale, scale).
inline Eigen::VectorXd random_vector(std::mt19937& gen, int n, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(gen);
  return v;
}

// A random rotation (a normalised quaternion of uniform components).
inline Eigen::Matrix3d random_rotation(std::mt19937& gen) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return Eigen::Quaterniond(Eigen::Vector4d(u(gen), u(gen), u(gen), u(gen)).normalized()).toRotationMatrix();
}

// A random SPD inertia tensor about the CoM whose principal moments satisfy the triangle
// inequality, in random principal axes.
inline Eigen::Matrix3d random_inertia(std::mt19937& gen) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double a1 = 0.002 + 0.001 * u(gen), a2 = 0.002 + 0.001 * u(gen);
  const double a3 = std::abs(a1 - a2) + (a1 + a2 - std::abs(a1 - a2)) * 0.5 * (1.0 + u(gen)) * 0.99;
  const Eigen::Matrix3d R = random_rotation(gen);
  return R * Eigen::Vector3d(a1, a2, a3).asDiagonal() * R.transpose();
}

// A random serial arm with n links: DH lengths up to 0.3 m, twists from {0, ±pi/2} and random,
// masses 0.2..3 kg, CoMs within 0.1 m, inertias SPD from random rotations of random
// principal moments that satisfy the triangle inequality.
inline ArmModel random_arm(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double pi = 3.14159265358979323846;
  std::vector<DhLink> table;
  for (int i = 0; i < n; ++i) {
    DhLink l;
    l.d = 0.15 * u(gen);
    l.a = 0.3 * u(gen);
    const double twists[4] = {0.0, pi / 2, -pi / 2, 0.7 * u(gen)};
    l.alpha = twists[std::uniform_int_distribution<int>(0, 3)(gen)];
    l.theta_offset = 0.5 * u(gen);
    l.mass = 1.6 + 1.4 * u(gen);
    l.com = Eigen::Vector3d(0.1 * u(gen), 0.1 * u(gen), 0.1 * u(gen));
    l.inertia = random_inertia(gen);
    table.push_back(l);
  }
  ArmModel m = dh_arm(table);
  m.name = "random";
  m.effort_limit = Eigen::VectorXd::Constant(n, 50.0);
  m.velocity_limit = Eigen::VectorXd::Constant(n, 3.0);
  m.armature = Eigen::VectorXd::Zero(n);
  m.friction.coulomb = Eigen::VectorXd::Constant(n, 0.1);
  m.friction.viscous = Eigen::VectorXd::Constant(n, 0.05);
  m.friction.static_ = Eigen::VectorXd::Constant(n, 0.15);
  return m;
}

// A random serial arm that no DH table describes: joint placements cycle through the identity,
// elementary x/y/z rotations and general rotations (with random translations up to 0.2 m),
// axes through x, y, z, −z and unaligned unit vectors, every link has a rotated and shifted
// inertial frame, and the tip frame is a general transform.
inline ArmModel random_placed_arm(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto translation = [&](double scale) {
    return Eigen::Vector3d(scale * u(gen), scale * u(gen), scale * u(gen));
  };
  ArmModel m;
  m.name = "placed";
  for (int k = 0; k < n; ++k) {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    const int kind = (k + static_cast<int>(seed)) % 5;
    if (kind >= 1 && kind <= 3) R = Eigen::AngleAxisd(2.0 * u(gen), Eigen::Vector3d::Unit(kind - 1)).toRotationMatrix();
    if (kind == 4) R = random_rotation(gen);
    Eigen::Vector3d axis;
    switch ((k + 2 * static_cast<int>(seed)) % 5) {
      case 0:
        axis = Eigen::Vector3d::UnitX();
        break;
      case 1:
        axis = Eigen::Vector3d::UnitY();
        break;
      case 2:
        axis = Eigen::Vector3d::UnitZ();
        break;
      case 3:
        axis = -Eigen::Vector3d::UnitZ();
        break;
      default:
        axis = Eigen::Vector3d(u(gen), u(gen), u(gen));
        break;
    }
    m.joints.push_back(
        make_joint("j" + std::to_string(k + 1), make_placement(R, translation(0.2)), axis, 0.3 * u(gen)));
    Link l;
    l.name = "l" + std::to_string(k + 1);
    l.mass = 1.6 + 1.4 * u(gen);
    l.inertial_frame = make_placement(random_rotation(gen), translation(0.05));
    l.com = translation(0.05);
    l.inertia = random_inertia(gen);
    m.links.push_back(l);
  }
  m.tip = make_placement(random_rotation(gen), translation(0.1));
  m.effort_limit = Eigen::VectorXd::Constant(n, 50.0);
  m.velocity_limit = Eigen::VectorXd::Constant(n, 3.0);
  m.position_lower = Eigen::VectorXd::Constant(n, -3.0);
  m.position_upper = Eigen::VectorXd::Constant(n, 3.0);
  m.armature = Eigen::VectorXd::Zero(n);
  m.friction.coulomb = Eigen::VectorXd::Constant(n, 0.1);
  m.friction.viscous = Eigen::VectorXd::Constant(n, 0.05);
  m.friction.static_ = Eigen::VectorXd::Constant(n, 0.15);
  return m;
}

}  // namespace armtune::test
