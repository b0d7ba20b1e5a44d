#include "armtune/toolkit/readers/experiment_reader.hpp"

#include <filesystem>

#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/toolkit/readers/controller_reader.hpp"
#include "armtune/toolkit/readers/scenario_reader.hpp"

namespace armtune {

void apply_params_file(ConfigDoc& doc, const std::string& params_file, const std::string& law, int n) {
  auto params = ConfigDoc::load(params_file);
  ConfigNode root = params->root();
  const std::string file_law = root.string_or("law", law, controller_laws());
  if (file_law != law)
    throw ConfigError(params_file + ": law = \"" + file_law + "\" but the controller run is \"" + law + "\"");
  root.mark_used("meta");  // provenance written by `armtune tune`, not a parameter
  const std::vector<std::string> names = tunable_parameters(law);
  for (const std::string& k : root.keys()) {
    if (k == "law" || k == "meta") continue;
    bool ok = false;
    for (const auto& name : names) ok = ok || name == k;
    if (!ok) {
      std::string allowed;
      for (const auto& name : names) allowed += (allowed.empty() ? "" : ", ") + name;
      root.fail(k, "is not a parameter of " + law + " (allowed: " + allowed + ")");
    }
    const Range r = parameter_range(k);
    if (is_per_joint(law, k))
      root.vector(k, n, r);
    else
      root.number(k, r);
  }
  params->check_unknown();
  // --set wins over the params file: keys set on the command line are not merged.
  std::vector<std::string> skip = {"law", "meta"};
  for (const std::string& k : root.keys())
    if (doc.overridden("controllers." + law + "." + k)) skip.push_back(k);
  doc.merge("controllers." + law, *params, skip);
}

Experiment load_experiment(const std::string& path, const LoadOptions& options) {
  Experiment x;
  x.config_path = path;
  // --controller and --plant become overrides of the document, so the recorded config is the
  // one that ran.
  std::vector<std::string> overrides = options.overrides;
  if (!options.plant.empty()) {
    if (options.plant != "analytic" && options.plant != "ode")
      throw ConfigError("--plant " + options.plant + ": must be analytic or ode");
    overrides.push_back("plant.kind=\"" + options.plant + "\"");
  }
  if (!options.controller.empty()) overrides.push_back("controller=\"" + options.controller + "\"");
  x.doc = ConfigDoc::load(path, overrides);
  ConfigNode root = x.doc->root();
  x.controller = options.controller.empty() ? root.string("controller", controller_laws()) : options.controller;
  root.mark_used("controller");
  bool known = false;
  for (const auto& l : controller_laws()) known = known || l == x.controller;
  if (!known) {
    std::string allowed;
    for (const auto& l : controller_laws()) allowed += (allowed.empty() ? "" : ", ") + l;
    throw ConfigError("--controller " + x.controller + ": must be one of " + allowed);
  }
  x.seed = static_cast<std::uint64_t>(root.integer("seed", 0, std::numeric_limits<long>::max()));
  root.string("arm");
  x.arm_path = x.doc->resolve_key("arm");
  x.nominal = load_arm(x.arm_path);
  const int n = x.nominal.dof();
  if (!options.params_file.empty()) apply_params_file(*x.doc, options.params_file, x.controller, n);

  const ConfigNode p = root.child("plant");
  x.plant.kind = p.string("kind", {"analytic", "ode"});
  x.plant.integrator = p.string("integrator", {"ode3", "rk4"}) == "rk4" ? Integrator::rk4 : Integrator::ode3;
  x.plant.step = p.number("step", Range::open(0.0, 0.1));

  x.scenario = read_scenario(root.child("scenario"), n, x.plant.step);
  x.scenario.noise_seed = x.seed * 0x9E3779B97F4A7C15ull + 1;
  if (x.scenario.perturbation.com_offset.empty())
    x.scenario.perturbation.com_offset.assign(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  x.true_model = perturbed(x.nominal, x.scenario.perturbation);

  const ConfigNode m = root.child("metrics");
  x.metrics.t_ss = m.number("t_ss", Range::non_negative());
  if (x.metrics.t_ss >= x.scenario.horizon) m.fail("t_ss", "must be < scenario.horizon");
  x.metrics.recovery_window = m.number("recovery_window", Range::positive());
  x.metrics.chatter_window = m.number("chatter_window", Range::positive());
  x.metrics.settling_fraction = m.number("settling_fraction", Range::open(0.0, 1.0));
  x.metrics.settling_floor = m.number("settling_floor", Range::positive());
  x.metrics.pre_impact_window = m.number("pre_impact_window", Range::positive());
  x.metrics.recovery_band_factor = m.number("recovery_band_factor", Range::at_least(1.0));
  x.metrics.impact_times = x.scenario.impact_times();

  const ConfigNode c = root.child("cost");
  x.cost.weights.w_ss = c.number("w_ss", Range::non_negative());
  x.cost.weights.w_tv = c.number("w_tv", Range::non_negative());
  x.cost.weights.w_os = c.number("w_os", Range::non_negative());
  x.cost.weights.w_ts = c.number("w_ts", Range::non_negative());
  x.cost.ceiling = c.number("ceiling", Range::positive());
  x.cost.penalty = c.number("penalty", Range::positive());
  if (x.cost.penalty < x.cost.ceiling) c.fail("penalty", "must be >= cost.ceiling");

  x.decimation = static_cast<int>(root.child("output").integer("decimation", 1, 1000000));

  const ConfigNode ctrl = root.child("controllers");
  for (const std::string& law : ctrl.keys()) {
    bool ok = false;
    for (const auto& l : controller_laws()) ok = ok || l == law;
    if (!ok) ctrl.fail(law, "unknown controller law (allowed: computed-torque, itsmc, st-itsmc, rbf-iitsmc)");
    x.controllers.emplace(law, read_controller(ctrl.child(law), law, n, x.scenario.horizon));
  }
  if (!x.controllers.count(x.controller))
    ctrl.fail(x.controller, "missing: the selected controller needs a [controllers." + x.controller + "] table");
  for (auto& [law, spec] : x.controllers) {
    try {
      validate(spec, n);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(x.doc->file() + ": controllers." + e.what());
    }
  }
  if (options.check_unknown) x.doc->check_unknown();
  return x;
}

}  // namespace armtune
