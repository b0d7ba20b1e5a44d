// MJCF of an ArmModel; the mapping is documented in mjcf_writer.hpp.
#include "armtune/plants/exporters/mjcf_writer.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace armtune {
namespace {

void write_vec(std::ostream& os, const Eigen::Vector3d& v) { os << v.x() << ' ' << v.y() << ' ' << v.z(); }

// MuJoCo quaternions are w x y z.
void write_quat(std::ostream& os, const Eigen::Matrix3d& R) {
  const Eigen::Quaterniond q(R);
  os << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
}

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Principal moments (ascending) and axes (columns, right-handed) of an inertia tensor.
struct Principal {
  Eigen::Vector3d moments;
  Eigen::Matrix3d axes;
};
Principal principal(const Eigen::Matrix3d& inertia) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(inertia);
  Principal p{es.eigenvalues(), es.eigenvectors()};
  if (p.axes.determinant() < 0) p.axes.col(2) = -p.axes.col(2);
  return p;
}

// Link k's inertial in principal form (quat + diaginertia), so that MuJoCo need not diagonalise a
// fullinertia itself: MuJoCo 2.2 stops its Jacobi iteration at an absolute off-diagonal 1e-12
// kg·m², about 1e-9 relative for a wrist link.
void write_inertial(std::ostream& os, const std::string& indent, double mass, const Eigen::Vector3d& com,
                    const Principal& p) {
  os << indent << "<inertial pos=\"";
  write_vec(os, com);
  os << "\" quat=\"";
  write_quat(os, p.axes);
  os << "\" mass=\"" << mass << "\" diaginertia=\"";
  write_vec(os, p.moments);
  os << "\"/>\n";
}

// The box with the link's mass and principal moments (side² along axis i = 6 (I_j + I_k − I_i) / m),
// centred at the CoM along the principal axes: what MuJoCo's viewer draws as the inertia box.
void write_inertia_box(std::ostream& os, const std::string& indent, double mass, const Eigen::Vector3d& com,
                       const Principal& p) {
  const Eigen::Vector3d& I = p.moments;
  Eigen::Vector3d half;
  for (int i = 0; i < 3; ++i) half[i] = 0.5 * std::sqrt(std::max(0.0, 6.0 * (I.sum() - 2.0 * I[i]) / mass));
  os << indent << "<geom type=\"box\" size=\"";
  write_vec(os, half);
  os << "\" pos=\"";
  write_vec(os, com);
  os << "\" quat=\"";
  write_quat(os, p.axes);
  os << "\" contype=\"0\" conaffinity=\"0\" group=\"1\"/>\n";
}

void write_header(std::ostream& os, const ArmModel& model, const MjcfOptions& o) {
  os << "<mujoco model=\"" << escaped(model.name.empty() ? "arm" : model.name) << "\">\n";
  os << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  os << "  <option";
  if (o.timestep > 0.0) os << " timestep=\"" << o.timestep << "\"";
  if (o.integrator != MjcfIntegrator::mujoco_default)
    os << " integrator=\"" << (o.integrator == MjcfIntegrator::rk4 ? "RK4" : "Euler") << "\"";
  os << " gravity=\"";
  write_vec(os, model.gravity);
  os << "\">\n";
  if (o.disable_constraints) os << "    <flag contact=\"disable\" constraint=\"disable\"/>\n";
  os << "  </option>\n  <worldbody>\n";
}

void write_joint(std::ostream& os, const std::string& indent, const ArmModel& model, int k, const MjcfOptions& o) {
  const Joint& j = model.joints[static_cast<std::size_t>(k)];
  const double armature = model.armature.size() == 0 ? 0.0 : model.armature[k];
  os << indent << "<joint name=\"" << escaped(j.name) << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"";
  write_vec(os, j.axis);
  os << "\" armature=\"" << armature << "\" stiffness=\"0\"";
  const bool friction = o.joint_friction && model.friction.viscous.size() == model.dof();
  os << " damping=\"" << (friction ? model.friction.viscous[k] : 0.0) << "\" frictionloss=\""
     << (friction ? model.friction.coulomb[k] : 0.0) << "\"";
  const bool limited = o.joint_limits && model.position_lower.size() == model.dof() &&
                       std::isfinite(model.position_lower[k]) && std::isfinite(model.position_upper[k]);
  if (limited)
    os << " limited=\"true\" range=\"" << model.position_lower[k] << ' ' << model.position_upper[k] << "\"";
  else
    os << " limited=\"false\"";
  os << "/>\n";
}

}  // namespace

std::string arm_to_mjcf(const ArmModel& model, const MjcfOptions& o) {
  if (!(o.timestep >= 0.0) || !std::isfinite(o.timestep))
    throw std::invalid_argument("arm_to_mjcf: timestep must be >= 0 (0 = MuJoCo's default)");
  check_structure(model);
  const int n = model.dof();
  std::ostringstream os;
  os.precision(17);
  write_header(os, model, o);
  std::string indent = "    ";
  for (int k = 0; k < n; ++k) {
    const Joint& j = model.joints[static_cast<std::size_t>(k)];
    const Link& l = model.links[static_cast<std::size_t>(k)];
    const Eigen::Matrix3d body_rotation = j.placement.rotation * Eigen::AngleAxisd(j.offset, j.axis).toRotationMatrix();
    os << indent << "<body name=\"" << escaped(l.name.empty() ? "link" + std::to_string(k + 1) : l.name) << "\" pos=\"";
    write_vec(os, j.placement.translation);
    os << "\" quat=\"";
    write_quat(os, body_rotation);
    os << "\">\n";
    const std::string inner = indent + "  ";
    write_joint(os, inner, model, k, o);
    const Placement& f = l.inertial_frame;
    const Eigen::Vector3d com = f.translation + f.rotation * l.com;
    Eigen::Matrix3d I = f.rotation * l.inertia * f.rotation.transpose();
    const Principal p = principal(0.5 * (I + I.transpose()));
    write_inertial(os, inner, l.mass, com, p);
    if (o.inertia_boxes) write_inertia_box(os, inner, l.mass, com, p);
    if (k == n - 1) {
      os << inner << "<site name=\"tip\" pos=\"";
      write_vec(os, model.tip.translation);
      os << "\" quat=\"";
      write_quat(os, model.tip.rotation);
      os << "\"/>\n";
    }
    indent = inner;
  }
  for (int k = n - 1; k >= 0; --k) {
    indent.resize(indent.size() - 2);
    os << indent << "</body>\n";
  }
  os << "  </worldbody>\n";
  if (o.motors && model.effort_limit.size() == n) {
    os << "  <actuator>\n";
    for (int k = 0; k < n; ++k) {
      const std::string& name = model.joints[static_cast<std::size_t>(k)].name;
      os << "    <motor name=\"" << escaped(name) << "_motor\" joint=\"" << escaped(name)
         << "\" gear=\"1\" ctrllimited=\"true\" ctrlrange=\"" << -model.effort_limit[k] << ' ' << model.effort_limit[k]
         << "\"/>\n";
    }
    os << "  </actuator>\n";
  }
  os << "</mujoco>\n";
  return os.str();
}

}  // namespace armtune
