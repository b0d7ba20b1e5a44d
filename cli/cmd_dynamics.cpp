// armtune dynamics: M, C·dq, G and RNEA torque of an arm at one state (issue 2).
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/plants/dynamics.hpp"
#include "commands.hpp"

namespace armtune::cli {

namespace {

nlohmann::json to_json(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

nlohmann::json to_json(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) rows.push_back(to_json(Eigen::VectorXd(m.row(i).transpose())));
  return rows;
}

struct DynamicsOptions {
  std::string arm;
  std::string q, dq, ddq;
  bool json = false;
  std::vector<std::string> sets;
};

int run_dynamics(const DynamicsOptions& o) {
  const ArmModel model = load_arm(o.arm, o.sets);
  const int n = model.dof();
  auto vec = [&](const std::string& text, const std::string& name) -> Eigen::VectorXd {
    if (text.empty()) return Eigen::VectorXd::Zero(n);
    Eigen::VectorXd v = parse_vector(text, name);
    if (v.size() != n)
      throw ConfigError(name + ": has " + std::to_string(v.size()) + " values: the arm " + o.arm +
                        " has " + std::to_string(n) + " joints");
    return v;
  };
  const Eigen::VectorXd q = vec(o.q, "--q"), dq = vec(o.dq, "--dq"), ddq = vec(o.ddq, "--ddq");
  ArmData data(model);
  const Eigen::MatrixXd M = mass_matrix(model, data, q);
  const Eigen::VectorXd c = coriolis_times(model, data, q, dq, dq);
  const Eigen::VectorXd g = gravity(model, data, q);
  const Eigen::VectorXd tau = inverse_dynamics(model, data, q, dq, ddq);
  if (o.json) {
    nlohmann::json j;
    // A DH arm lists its table (as before placements); any other arm its joint placements.
    const bool dh = !model.dh.empty();
    nlohmann::json links = nlohmann::json::array(), joints = nlohmann::json::array();
    for (int k = 0; k < n; ++k) {
      const Link& l = model.links[static_cast<std::size_t>(k)];
      nlohmann::json link;
      if (dh) {
        const DhParams& row = model.dh[static_cast<std::size_t>(k)];
        link = {{"d", row.d}, {"a", row.a}, {"alpha", row.alpha}, {"theta_offset", row.theta_offset}};
      } else {
        const Joint& jt = model.joints[static_cast<std::size_t>(k)];
        joints.push_back({{"name", jt.name},
                          {"origin", to_json(Eigen::VectorXd(jt.placement.translation))},
                          {"rotation", to_json(Eigen::MatrixXd(jt.placement.rotation))},
                          {"axis", to_json(Eigen::VectorXd(jt.axis))},
                          {"offset", jt.offset}});
        link["name"] = l.name;
      }
      link["mass"] = l.mass;
      link["com"] = {l.com.x(), l.com.y(), l.com.z()};
      link["inertia"] = {l.inertia(0, 0), l.inertia(1, 1), l.inertia(2, 2), l.inertia(0, 1), l.inertia(0, 2),
                         l.inertia(1, 2)};
      links.push_back(link);
    }
    j["model"] = {{"name", model.name},
                  {"gravity", {model.gravity.x(), model.gravity.y(), model.gravity.z()}},
                  {"links", links}};
    if (!dh) j["model"]["joints"] = joints;
    j["q"] = to_json(q);
    j["dq"] = to_json(dq);
    j["ddq"] = to_json(ddq);
    j["M"] = to_json(M);
    j["c"] = to_json(c);
    j["g"] = to_json(g);
    j["tau"] = to_json(tau);
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("arm %s, %d joints\n\n%-6s %12s %12s %12s %14s %14s %14s\n", model.name.c_str(), n, "joint", "q",
              "dq", "ddq", "c=C(q,dq)dq", "g=G(q)", "tau=RNEA");
  for (int i = 0; i < n; ++i)
    std::printf("%-6d %12.6g %12.6g %12.6g %14.6g %14.6g %14.6g\n", i + 1, q[i], dq[i], ddq[i], c[i], g[i], tau[i]);
  std::printf("\nM(q), kg m^2:\n");
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) std::printf(" %12.6g", M(i, k));
    std::printf("\n");
  }
  return 0;
}

}  // namespace

void register_dynamics(Registry& r) {
  auto o = std::make_shared<DynamicsOptions>();
  CLI::App* sub = r.app->add_subcommand("dynamics", "Mass matrix, Coriolis and gravity terms and RNEA torque at one state");
  sub->add_option("--arm", o->arm, "Arm description: a DH table (.toml) or a URDF (.urdf), e.g. configs/arms/ur3.toml")->required();
  sub->add_option("--q", o->q, "Joint positions, rad, comma-separated (n values)")->required();
  sub->add_option("--dq", o->dq, "Joint rates, rad/s, comma-separated (default 0)");
  sub->add_option("--ddq", o->ddq, "Joint accelerations, rad/s^2, for tau = RNEA(q, dq, ddq) (default 0)");
  sub->add_flag("--json", o->json, "Print one JSON object instead of a table");
  add_set_option(sub, o->sets);
  r.add(sub, [o] { return run_dynamics(*o); });
}

}  // namespace armtune::cli
