#include "armtune/plants/readers/arm_reader.hpp"

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace armtune {

std::string inertia_problem(const Eigen::Matrix3d& I) {
  if (!I.allFinite()) return "has a non-finite entry";
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + I.cwiseAbs().maxCoeff()))
    return "is not symmetric";
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
  const Eigen::Vector3d l = es.eigenvalues();  // ascending
  std::ostringstream os;
  os.precision(6);
  if (l[0] <= 0.0) {
    os << "is not positive definite (principal moments " << l.transpose() << ")";
    return os.str();
  }
  // Triangle inequality of principal moments: each is at most the sum of the other two.
  if (l[2] > l[0] + l[1] + 1e-12 * l[2]) {
    os << "violates the triangle inequality: principal moment " << l[2] << " > " << l[0] << " + " << l[1];
    return os.str();
  }
  return "";
}

ArmModel read_arm(const ConfigNode& node) {
  ArmModel m;
  m.name = node.string_or("name", "arm");
  const Eigen::VectorXd g = node.array("gravity", 3, Range::any());
  m.gravity = g;
  const std::vector<ConfigNode> links = node.table_array("link");
  if (links.empty()) node.fail("link", "missing: at least one [[link]] table is required");
  const int n = static_cast<int>(links.size());
  for (const ConfigNode& l : links) {
    LinkParams p;
    p.d = l.number("d", Range::any());
    p.a = l.number("a", Range::any());
    p.alpha = l.number("alpha", Range::closed(-2 * M_PI, 2 * M_PI));
    p.theta_offset = l.number_or("theta_offset", 0.0, Range::closed(-2 * M_PI, 2 * M_PI));
    p.mass = l.number("mass", Range::positive());
    p.com = l.array("com", 3, Range::any());
    const Eigen::VectorXd in = l.array("inertia", 6, Range::any());
    p.inertia << in[0], in[3], in[4],  //
        in[3], in[1], in[5],           //
        in[4], in[5], in[2];
    const std::string why = inertia_problem(p.inertia);
    if (!why.empty()) l.fail("inertia", "the tensor [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] " + why);
    m.links.push_back(p);
  }
  const ConfigNode lim = node.child("limits");
  m.effort_limit = lim.vector("effort", n, Range::positive());
  m.velocity_limit = lim.vector("velocity", n, Range::positive());
  m.armature = node.has("armature") ? node.vector("armature", n, Range::non_negative())
                                    : Eigen::VectorXd::Zero(n);
  const ConfigNode fr = node.child("friction");
  m.friction.coulomb = fr.vector("coulomb", n, Range::non_negative());
  m.friction.viscous = fr.vector("viscous", n, Range::non_negative());
  m.friction.stribeck = fr.boolean_or("stribeck", false);
  m.friction.static_ = fr.has("static") ? fr.vector("static", n, Range::non_negative()) : m.friction.coulomb;
  m.friction.stribeck_velocity = fr.number_or("stribeck_velocity", 0.01, Range::positive());
  m.friction.smoothing = fr.number("smoothing", Range::positive());
  return m;
}

ArmModel load_arm(const std::string& path, const std::vector<std::string>& overrides) {
  auto doc = ConfigDoc::load(path, overrides);
  ArmModel m = read_arm(doc->root());
  doc->check_unknown();
  return m;
}

}  // namespace armtune
