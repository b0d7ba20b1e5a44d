// Placements, joints and the nominal → true model (method.md §1.1, §1.2).
#include "armtune/plants/arm_model.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>
#include <string>

namespace armtune {
namespace {

void check_factors(const Eigen::VectorXd& f, int n, const char* field) {
  if (f.size() != n) {
    throw std::invalid_argument(std::string("perturbed: Perturbation.") + field + " has " + std::to_string(f.size()) +
                                " entries, expected " + std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(f[i]) && f[i] > 0.0)) {
      throw std::invalid_argument(std::string("perturbed: Perturbation.") + field + "[" + std::to_string(i) +
                                  "] must be finite and > 0");
    }
  }
}

// An elementary rotation about axis `a` (0, 1, 2): R(a, a) = 1, the rest of row and column a is
// zero, and the other 2×2 block is [[c, −s], [s, c]] in the cyclic order (a+1, a+2).
bool is_elementary(const Eigen::Matrix3d& R, int a) {
  const int i = (a + 1) % 3, j = (a + 2) % 3;
  return R(a, a) == 1.0 && R(a, i) == 0.0 && R(a, j) == 0.0 && R(i, a) == 0.0 && R(j, a) == 0.0 && R(i, i) == R(j, j) &&
         R(i, j) == -R(j, i);
}

RotationKind axis_kind_of(const Eigen::Vector3d& u) {
  if (u == Eigen::Vector3d::UnitX()) return RotationKind::x;
  if (u == Eigen::Vector3d::UnitY()) return RotationKind::y;
  if (u == Eigen::Vector3d::UnitZ()) return RotationKind::z;
  return RotationKind::general;
}

// Whether forward kinematics may apply `R` as a rotation of `kind` (general always fits; the
// identity is also an elementary rotation with cos = 1, sin = 0).
bool kind_fits(RotationKind kind, const Eigen::Matrix3d& R) {
  switch (kind) {
    case RotationKind::identity:
      return R == Eigen::Matrix3d::Identity();
    case RotationKind::x:
      return is_elementary(R, 0);
    case RotationKind::y:
      return is_elementary(R, 1);
    case RotationKind::z:
      return is_elementary(R, 2);
    case RotationKind::general:
      return true;
  }
  return false;
}

void check_placement(const Placement& p, const std::string& what) {
  if (!p.rotation.allFinite() || !p.translation.allFinite())
    throw std::invalid_argument("ArmModel: " + what + " has a non-finite entry");
  if ((p.rotation.transpose() * p.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9 ||
      p.rotation.determinant() < 0.0)
    throw std::invalid_argument("ArmModel: " + what + ".rotation is not a rotation matrix");
  if (!kind_fits(p.kind, p.rotation))
    throw std::invalid_argument("ArmModel: " + what + ".kind does not fit its rotation (use make_placement)");
}

}  // namespace

RotationKind rotation_kind(const Eigen::Matrix3d& R) {
  if (R == Eigen::Matrix3d::Identity()) return RotationKind::identity;
  if (is_elementary(R, 0)) return RotationKind::x;
  if (is_elementary(R, 1)) return RotationKind::y;
  if (is_elementary(R, 2)) return RotationKind::z;
  return RotationKind::general;
}

Placement make_placement(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  Placement p;
  p.rotation = rotation;
  p.translation = translation;
  p.kind = rotation_kind(rotation);
  check_placement(p, "placement");
  return p;
}

Joint make_joint(const std::string& name, const Placement& placement, const Eigen::Vector3d& axis, double offset) {
  const double norm = axis.norm();
  if (!(std::isfinite(norm) && norm > 0.0))
    throw std::invalid_argument("make_joint: joint " + name + " has a zero or non-finite axis");
  Joint j;
  j.name = name;
  j.placement = placement;
  // An exact unit vector stays exact (division by 1); anything else is normalised.
  j.axis = axis / norm;
  j.axis_kind = axis_kind_of(j.axis);
  j.offset = offset;
  return j;
}

void check_structure(const ArmModel& m) {
  const int n = m.dof();
  if (n < 1) throw std::invalid_argument("ArmModel: the model has no joints");
  if (static_cast<int>(m.links.size()) != n)
    throw std::invalid_argument("ArmModel: " + std::to_string(m.links.size()) + " links for " + std::to_string(n) +
                                " joints");
  if (!m.dh.empty() && static_cast<int>(m.dh.size()) != n)
    throw std::invalid_argument("ArmModel: the DH table has " + std::to_string(m.dh.size()) + " rows, expected 0 or " +
                                std::to_string(n));
  for (int k = 0; k < n; ++k) {
    const Joint& j = m.joints[static_cast<std::size_t>(k)];
    const std::string jname = "joints[" + std::to_string(k) + "]";
    check_placement(j.placement, jname + ".placement");
    check_placement(m.links[static_cast<std::size_t>(k)].inertial_frame,
                    "links[" + std::to_string(k) + "].inertial_frame");
    if (!(std::abs(j.axis.norm() - 1.0) <= 1e-12) || j.axis_kind != axis_kind_of(j.axis))
      throw std::invalid_argument("ArmModel: " + jname + ".axis must be a unit vector whose kind matches (make_joint)");
    if (!std::isfinite(j.offset)) throw std::invalid_argument("ArmModel: " + jname + ".offset is not finite");
  }
  check_placement(m.tip, "tip");
  const auto same = [](const Placement& a, const Placement& b) {
    return a.kind == b.kind && a.rotation == b.rotation && a.translation == b.translation;
  };
  for (int k = 0; k < n; ++k) {
    const Link& l = m.links[static_cast<std::size_t>(k)];
    const Placement& next = k + 1 < n ? m.joints[static_cast<std::size_t>(k + 1)].placement : m.tip;
    const bool ok = l.inertial_at == InertialAt::placed ||
                    (l.inertial_at == InertialAt::link && same(l.inertial_frame, Placement{})) ||
                    (l.inertial_at == InertialAt::next_joint && same(l.inertial_frame, next));
    if (!ok)
      throw std::invalid_argument("ArmModel: links[" + std::to_string(k) +
                                  "].inertial_at does not match its inertial frame");
  }
}

ArmModel perturbed(const ArmModel& nominal, const Perturbation& p) {
  const int n = nominal.dof();
  check_factors(p.mass_factor, n, "mass_factor");
  check_factors(p.inertia_factor, n, "inertia_factor");
  if (!p.com_offset.empty() && static_cast<int>(p.com_offset.size()) != n) {
    throw std::invalid_argument("perturbed: Perturbation.com_offset has " + std::to_string(p.com_offset.size()) +
                                " entries, expected 0 or " + std::to_string(n));
  }
  ArmModel out = nominal;
  for (int i = 0; i < n; ++i) {
    Link& link = out.links[static_cast<std::size_t>(i)];
    link.mass *= p.mass_factor[i];
    link.inertia *= p.inertia_factor[i];
    if (!p.com_offset.empty()) {
      const Eigen::Vector3d& off = p.com_offset[static_cast<std::size_t>(i)];
      if (!off.allFinite()) {
        throw std::invalid_argument("perturbed: Perturbation.com_offset[" + std::to_string(i) + "] is not finite");
      }
      link.com += off;
    }
  }
  return out;
}

}  // namespace armtune
