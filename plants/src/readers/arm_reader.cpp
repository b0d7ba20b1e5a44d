#include "armtune/plants/readers/arm_reader.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "armtune/plants/dh.hpp"
#include "armtune/plants/readers/urdf_reader.hpp"

namespace armtune {

std::string inertia_problem(const Eigen::Matrix3d& I) {
  if (!I.allFinite()) return "has a non-finite entry";
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + I.cwiseAbs().maxCoeff())) return "is not symmetric";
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
  const std::string name = node.string_or("name", "arm");
  const Eigen::Vector3d gravity = node.array("gravity", 3, Range::any());
  const std::vector<ConfigNode> links = node.table_array("link");
  if (links.empty()) node.fail("link", "missing: at least one [[link]] table is required");
  const int n = static_cast<int>(links.size());
  std::vector<DhLink> table;
  for (const ConfigNode& l : links) {
    DhLink p;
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
    table.push_back(p);
  }
  ArmModel m = dh_arm(table);
  m.name = name;
  m.source = node.file();
  m.gravity = gravity;
  const ConfigNode lim = node.child("limits");
  m.effort_limit = lim.vector("effort", n, Range::positive());
  m.velocity_limit = lim.vector("velocity", n, Range::positive());
  if (lim.has("position_lower")) m.position_lower = lim.vector("position_lower", n, Range::any());
  if (lim.has("position_upper")) m.position_upper = lim.vector("position_upper", n, Range::any());
  for (int i = 0; i < n; ++i)
    if (!(m.position_lower[i] < m.position_upper[i]))
      lim.fail("position_upper", "must be > position_lower on every joint (joint " + std::to_string(i + 1) + ")");
  m.armature = node.has("armature") ? node.vector("armature", n, Range::non_negative()) : Eigen::VectorXd::Zero(n);
  m.friction = read_friction(node.child("friction"), n);
  return m;
}

FrictionParams read_friction(const ConfigNode& fr, int n) {
  FrictionParams f;
  f.coulomb = fr.vector("coulomb", n, Range::non_negative());
  f.viscous = fr.vector("viscous", n, Range::non_negative());
  f.stribeck = fr.boolean_or("stribeck", false);
  f.static_ = fr.has("static") ? fr.vector("static", n, Range::non_negative()) : f.coulomb;
  f.stribeck_velocity = fr.number_or("stribeck_velocity", 0.01, Range::positive());
  f.smoothing = fr.number("smoothing", Range::positive());
  return f;
}

ArmModel load_experiment_arm(const std::string& path, const ConfigNode& experiment) {
  if (is_urdf_path(path)) return load_urdf_arm(path, experiment.child_optional("urdf"));
  if (experiment.has("urdf"))
    experiment.fail("urdf", "the URDF side table is read only for a URDF arm, and arm = \"" + path +
                                "\" is a DH table (edit that file instead)");
  return load_arm(path);
}

ArmModel load_arm(const std::string& path, const std::vector<std::string>& overrides) {
  if (is_urdf_path(path)) {
    // A URDF's --set values address its side table (urdf_reader.hpp), from an empty document.
    auto side = ConfigDoc::parse("", path + " (side table)", overrides);
    ArmModel m = load_urdf_arm(path, side->root());
    side->check_unknown();
    return m;
  }
  auto doc = ConfigDoc::load(path, overrides);
  ArmModel m = read_arm(doc->root());
  doc->check_unknown();
  return m;
}

}  // namespace armtune
