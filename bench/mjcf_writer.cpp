// MJCF of an ArmModel; the mapping is documented in mjcf_writer.hpp.
#include "mjcf_writer.hpp"

#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

namespace armtune::bench {
namespace {

void write_vec(std::ostream& os, const Eigen::Vector3d& v) { os << v.x() << ' ' << v.y() << ' ' << v.z(); }

// MuJoCo quaternions are w x y z.
void write_quat(std::ostream& os, const Eigen::Quaterniond& q) {
  os << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
}

Eigen::Quaterniond rot_x(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())); }
Eigen::Quaterniond rot_z(double a) { return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ())); }

}  // namespace

std::string arm_to_mjcf(const ArmModel& model, double h, MjcfIntegrator integrator) {
  if (!(h > 0.0)) throw std::invalid_argument("arm_to_mjcf: timestep h must be > 0");
  if (model.armature.size() != 0 && (model.armature.array() != 0.0).any())
    throw std::invalid_argument("arm_to_mjcf: the peer comparison runs without armature");
  const int n = model.dof();
  std::ostringstream os;
  os.precision(17);
  os << "<mujoco model=\"" << (model.name.empty() ? "arm" : model.name) << "\">\n";
  os << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  os << "  <option timestep=\"" << h << "\" integrator=\"" << (integrator == MjcfIntegrator::rk4 ? "RK4" : "Euler")
     << "\" gravity=\"";
  write_vec(os, model.gravity);
  os << "\">\n    <flag contact=\"disable\" constraint=\"disable\"/>\n  </option>\n  <worldbody>\n";
  std::string indent = "    ";
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();  // body k's origin in body k-1's frame
  Eigen::Quaterniond quat = Eigen::Quaterniond::Identity();
  for (int k = 0; k < n; ++k) {
    const LinkParams& l = model.links[static_cast<std::size_t>(k)];
    quat = quat * rot_z(l.theta_offset);  // Rx(alpha_{k-1}) · Rz(offset_k); identity · Rz for the first
    os << indent << "<body name=\"link" << (k + 1) << "\" pos=\"";
    write_vec(os, pos);
    os << "\" quat=\"";
    write_quat(os, quat);
    os << "\">\n";
    os << indent << "  <joint name=\"joint" << (k + 1)
       << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 0 1\" limited=\"false\" damping=\"0\" armature=\"0\" "
          "frictionloss=\"0\" stiffness=\"0\"/>\n";
    const Eigen::Vector3d dh_origin(l.a, 0.0, l.d);
    const Eigen::Matrix3d Rx = rot_x(l.alpha).toRotationMatrix();
    const Eigen::Vector3d com = dh_origin + Rx * l.com;
    Eigen::Matrix3d I = Rx * l.inertia * Rx.transpose();
    I = 0.5 * (I + I.transpose());
    os << indent << "  <inertial pos=\"";
    write_vec(os, com);
    os << "\" mass=\"" << l.mass << "\" fullinertia=\"" << I(0, 0) << ' ' << I(1, 1) << ' ' << I(2, 2) << ' '
       << I(0, 1) << ' ' << I(0, 2) << ' ' << I(1, 2) << "\"/>\n";
    pos = dh_origin;
    quat = rot_x(l.alpha);
    indent += "  ";
  }
  for (int k = n - 1; k >= 0; --k) {
    indent.resize(indent.size() - 2);
    os << indent << "</body>\n";
  }
  os << "  </worldbody>\n</mujoco>\n";
  return os.str();
}

}  // namespace armtune::bench
