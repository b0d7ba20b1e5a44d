// URDF → ArmModel; what is read and refused is documented in urdf_reader.hpp.
#include "armtune/plants/readers/urdf_reader.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <mutex>
#include <set>
#include <stdexcept>
#include <vector>

#include "armtune/config/input_file.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "urdf_side_table.hpp"

namespace armtune {
namespace {

// urdfdom reports through console_bridge; collect its errors while one parse runs.
class CollectErrors : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors_ += (errors_.empty() ? "" : "; ") + text;
  }
  const std::string& errors() const { return errors_; }

 private:
  std::string errors_;
};

// urdfdom accepts joints that close a loop (a link below itself, or reached by two joints) as long
// as one root remains; walking such a chain would never end. Every link must be reached from the
// root exactly once.
void check_tree(const urdf::ModelInterface& model, const std::string& file) {
  std::set<const urdf::Link*> seen{model.getRoot().get()};
  std::vector<const urdf::Link*> todo{model.getRoot().get()};
  while (!todo.empty()) {
    const urdf::Link* link = todo.back();
    todo.pop_back();
    for (const urdf::JointSharedPtr& j : link->child_joints) {
      const urdf::Link* child = model.getLink(j->child_link_name).get();
      if (!seen.insert(child).second)
        throw ConfigError(file + ": joint '" + j->name + "' closes a loop: link '" + j->child_link_name +
                          "' is reached twice from the root link (the links must form a tree)");
      todo.push_back(child);
    }
  }
  for (const auto& entry : model.links_)
    if (!seen.count(entry.second.get()))
      throw ConfigError(file + ": link '" + entry.first + "' is not connected to the root link '" +
                        model.getRoot()->name + "' (its joints form a loop; the links must form a tree)");
}

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, const std::string& file) {
  static std::mutex console_mutex;  // console_bridge's handler is process-wide
  std::lock_guard<std::mutex> lock(console_mutex);
  CollectErrors collect;
  console_bridge::useOutputHandler(&collect);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    console_bridge::restorePreviousOutputHandler();
    throw ConfigError(file + ": not a valid URDF (urdfdom: " + e.what() + ")");
  }
  console_bridge::restorePreviousOutputHandler();
  // urdfdom links hold their child links by shared_ptr, so a loop of joints (refused below) would
  // keep its links alive for ever: the model handed on empties every child list when released.
  if (model)
    model = urdf::ModelInterfaceSharedPtr(model.get(), [owner = model](urdf::ModelInterface* m) mutable {
      for (auto& entry : m->links_) {
        entry.second->child_links.clear();
        entry.second->child_joints.clear();
      }
      owner.reset();
    });
  // urdfdom returns a model even after some errors (e.g. an <inertial> it could not read).
  if (!model || !collect.errors().empty())
    throw ConfigError(file + ": not a valid URDF (urdfdom: " +
                      (collect.errors().empty() ? std::string("no model") : collect.errors()) + ")");
  check_tree(*model, file);
  return model;
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

// One <inertial> expressed in a moving link's frame: mass, CoM and inertia about the CoM.
struct Part {
  double mass;
  Eigen::Vector3d com;
  Eigen::Matrix3d inertia;
};

// Σ of rigidly joined parts: total mass, mass-weighted CoM and the inertias moved to that CoM by
// the parallel-axis theorem, I = Σ (I_i + m_i (|d_i|² 1 − d_i d_iᵀ)), d_i = c_i − c. One part
// is kept as it is.
Link combine(const std::vector<Part>& parts) {
  Link l;
  if (parts.size() == 1) {
    l.mass = parts[0].mass;
    l.com = parts[0].com;
    l.inertia = parts[0].inertia;
    return l;
  }
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  for (const Part& p : parts) {
    l.mass += p.mass;
    first += p.mass * p.com;
  }
  l.com = first / l.mass;
  for (const Part& p : parts) {
    const Eigen::Vector3d d = p.com - l.com;
    l.inertia += p.inertia + p.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return l;
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

// The walk down the tree: each moving joint starts a body; fixed joints extend it.
class ChainBuilder {
 public:
  ChainBuilder(const urdf::ModelInterface& urdf, const std::string& file) : urdf_(urdf), file_(file) {}

  [[noreturn]] void fail(const std::string& what) const { throw ConfigError(file_ + ": " + what); }

  // Walks the rigid body that starts at `link` (frame T_body_link in the body frame), recording its
  // parts (unless it is the base) and the moving joints below it. Returns them.
  void collect(const urdf::Link& link, const Eigen::Isometry3d& T_body_link, bool base, std::vector<Part>& parts,
               std::vector<std::pair<const urdf::Joint*, Eigen::Isometry3d>>& moving,
               std::vector<std::pair<std::string, Eigen::Isometry3d>>& frames) const {
    frames.emplace_back(link.name, T_body_link);
    if (!base && link.inertial) parts.push_back(part_of(link, T_body_link));
    for (const urdf::JointSharedPtr& j : link.child_joints) {
      if (j->mimic) fail("joint " + quoted(j->name) + ": <mimic> joints are not supported");
      const Eigen::Isometry3d T = T_body_link * to_isometry(j->parent_to_joint_origin_transform);
      switch (j->type) {
        case urdf::Joint::FIXED:
          collect(*urdf_.getLink(j->child_link_name), T, base, parts, moving, frames);
          break;
        case urdf::Joint::REVOLUTE:
        case urdf::Joint::CONTINUOUS:
          moving.emplace_back(j.get(), T);
          break;
        default:
          fail("joint " + quoted(j->name) + " is of type " + type_name(j->type) +
               ": only revolute, continuous and fixed joints are supported");
      }
    }
  }

  Part part_of(const urdf::Link& link, const Eigen::Isometry3d& T_body_link) const {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link " + quoted(link.name) + " <inertial>";
    if (!(std::isfinite(in.mass) && in.mass > 0.0))
      fail(where + " mass = " + std::to_string(in.mass) + ": must be > 0");
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const std::string why = inertia_problem(I);
    if (!why.empty()) fail(where + ": the inertia [ixx iyy izz ixy ixz iyz] " + why);
    const Eigen::Isometry3d T = T_body_link * to_isometry(in.origin);
    return {in.mass, T.translation(), T.linear() * I * T.linear().transpose()};
  }

  static const char* type_name(int type) {
    switch (type) {
      case urdf::Joint::PRISMATIC:
        return "prismatic";
      case urdf::Joint::FLOATING:
        return "floating";
      case urdf::Joint::PLANAR:
        return "planar";
      default:
        return "unknown";
    }
  }

 private:
  const urdf::ModelInterface& urdf_;
  std::string file_;
};

// The side table: the user's [urdf] table over the compiled-in defaults, key by key.
struct SideTable {
  std::optional<ConfigNode> user;
  std::optional<ConfigNode> defaults;
  // The node to read `key` from: the user's where given (the default then counts as read too).
  const ConfigNode& at(const std::string& key) const {
    if (!(user && user->has(key))) return *defaults;
    if (defaults && defaults->has(key)) defaults->mark_used(key);
    return *user;
  }
  bool has(const std::string& key) const { return (user && user->has(key)) || (defaults && defaults->has(key)); }
  SideTable child(const std::string& key) const {
    return {user ? user->child_optional(key) : std::nullopt, defaults ? defaults->child_optional(key) : std::nullopt};
  }
};

}  // namespace

namespace {

// The joints' limits and friction: the side table's values where given, else the URDF's.
void read_joint_data(const std::vector<const urdf::Joint*>& uj, const SideTable& side, const std::string& file,
                     ArmModel& m) {
  const int n = m.dof();
  const SideTable lim = side.child("limits");
  const SideTable fr = side.child("friction");
  const auto fail = [&](const urdf::Joint& j, const std::string& what) {
    throw ConfigError(file + ": joint " + quoted(j.name) + " " + what);
  };
  m.effort_limit.resize(n);
  m.velocity_limit.resize(n);
  m.position_lower.resize(n);
  m.position_upper.resize(n);
  m.friction.coulomb.resize(n);
  m.friction.viscous.resize(n);
  const double inf = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) {
    const urdf::Joint& j = *uj[static_cast<std::size_t>(k)];
    const urdf::JointLimits* l = j.limits.get();
    for (const char* key : {"effort", "velocity"}) {
      if (lim.has(key)) continue;
      if (!l) fail(j, "has no <limit effort velocity>: give urdf.limits." + std::string(key));
      const double v = std::string(key) == "effort" ? l->effort : l->velocity;
      if (!(std::isfinite(v) && v > 0.0))
        fail(j, "<limit> " + std::string(key) + " = " + std::to_string(v) + ": must be > 0 (or give urdf.limits." +
                    key + ")");
      (std::string(key) == "effort" ? m.effort_limit : m.velocity_limit)[k] = v;
    }
    const bool continuous = j.type == urdf::Joint::CONTINUOUS;
    m.position_lower[k] = continuous ? -inf : l->lower;
    m.position_upper[k] = continuous ? inf : l->upper;
    if (!continuous && !(l->lower <= l->upper)) fail(j, "<limit> lower must be <= upper");
    const double damping = j.dynamics ? j.dynamics->damping : 0.0;
    const double friction = j.dynamics ? j.dynamics->friction : 0.0;
    if (!(std::isfinite(damping) && damping >= 0.0)) fail(j, "<dynamics> damping must be >= 0");
    if (!(std::isfinite(friction) && friction >= 0.0)) fail(j, "<dynamics> friction must be >= 0");
    m.friction.viscous[k] = damping;
    m.friction.coulomb[k] = friction;
  }
  if (lim.has("effort")) m.effort_limit = lim.at("effort").vector("effort", n, Range::positive());
  if (lim.has("velocity")) m.velocity_limit = lim.at("velocity").vector("velocity", n, Range::positive());
  if (fr.has("coulomb")) m.friction.coulomb = fr.at("coulomb").vector("coulomb", n, Range::non_negative());
  if (fr.has("viscous")) m.friction.viscous = fr.at("viscous").vector("viscous", n, Range::non_negative());
  m.friction.static_ =
      fr.has("static") ? fr.at("static").vector("static", n, Range::non_negative()) : m.friction.coulomb;
  m.friction.stribeck = fr.at("stribeck").boolean("stribeck");
  m.friction.stribeck_velocity = fr.at("stribeck_velocity").number("stribeck_velocity", Range::positive());
  m.friction.smoothing = fr.at("smoothing").number("smoothing", Range::positive());
}

const urdf::Link& named_link(const urdf::ModelInterface& u, const ConfigNode& node, const std::string& key,
                             const std::string& file) {
  const std::string name = node.string(key);
  const urdf::LinkConstSharedPtr link = u.getLink(name);
  if (!link) node.fail(key, "\"" + name + "\" is not a link of " + file);
  return *link;
}

}  // namespace

bool is_urdf_path(const std::string& path) {
  if (path.size() < 5) return false;
  std::string ext = path.substr(path.size() - 5);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".urdf";
}

const char* urdf_side_table_defaults() { return kUrdfSideTableDefaults; }

ArmModel parse_urdf_arm(const std::string& xml, const std::string& file, const std::optional<ConfigNode>& side_table) {
  const auto defaults_doc = ConfigDoc::parse(urdf_side_table_defaults(), "configs/arms/urdf-defaults.toml");
  const SideTable side{side_table, defaults_doc->root()};
  const urdf::ModelInterfaceSharedPtr u = parse_with_urdfdom(xml, file);
  const ChainBuilder walk(*u, file);

  const urdf::Link* start =
      side.has("root_link") ? &named_link(*u, side.at("root_link"), "root_link", file) : u->getRoot().get();
  ArmModel m;
  std::vector<const urdf::Joint*> moving_joints;
  std::vector<std::pair<std::string, Eigen::Isometry3d>> frames;  // links of the current rigid body
  for (bool base = true;; base = false) {
    std::vector<Part> parts;
    std::vector<std::pair<const urdf::Joint*, Eigen::Isometry3d>> moving;
    frames.clear();
    walk.collect(*start, Eigen::Isometry3d::Identity(), base, parts, moving, frames);
    if (!base) {
      const std::string& joint = moving_joints.back()->name;
      if (parts.empty())
        walk.fail("link " + quoted(start->name) + " (moved by joint " + quoted(joint) + ") has no <inertial>");
      Link link = combine(parts);
      link.name = start->name;
      link.inertial_at = InertialAt::link;  // combine() expresses it in the link frame
      const std::string why = inertia_problem(link.inertia);
      if (!why.empty()) walk.fail("link " + quoted(start->name) + ": the combined inertia " + why);
      m.links.push_back(link);
    }
    if (moving.size() > 1)
      walk.fail("joints " + quoted(moving[0].first->name) + " and " + quoted(moving[1].first->name) +
                " both hang from the rigid body of link " + quoted(start->name) +
                ": only a serial chain (no branches) is supported");
    if (moving.empty()) break;
    const urdf::Joint& j = *moving[0].first;
    const Eigen::Isometry3d& T = moving[0].second;
    try {
      m.joints.push_back(make_joint(j.name, make_placement(T.linear(), T.translation()),
                                    Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z)));
    } catch (const std::invalid_argument&) {
      walk.fail("joint " + quoted(j.name) + ": <axis> must be a non-zero vector");
    }
    moving_joints.push_back(&j);
    start = u->getLink(j.child_link_name).get();
  }
  if (m.joints.empty()) walk.fail("no revolute or continuous joint below link " + quoted(start->name));

  if (side.has("tip_link")) {
    const ConfigNode& node = side.at("tip_link");
    const std::string tip = named_link(*u, node, "tip_link", file).name;
    const auto it = std::find_if(frames.begin(), frames.end(), [&](const auto& f) { return f.first == tip; });
    if (it == frames.end())
      node.fail("tip_link", "\"" + tip + "\" is not rigidly attached to the last moving link " + quoted(start->name));
    m.tip = make_placement(it->second.linear(), it->second.translation());
  }
  m.name = u->getName();
  m.source = file;
  read_joint_data(moving_joints, side, file, m);
  const int n = m.dof();
  m.gravity = side.at("gravity").array("gravity", 3, Range::any());
  m.armature = side.at("armature").vector("armature", n, Range::non_negative());
  defaults_doc->check_unknown();
  return m;
}

ArmModel load_urdf_arm(const std::string& path, const std::optional<ConfigNode>& side_table) {
  return parse_urdf_arm(read_input_file(path), path, side_table);
}

}  // namespace armtune
