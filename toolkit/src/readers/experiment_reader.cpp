#include "armtune/toolkit/readers/experiment_reader.hpp"

#include <filesystem>
#include <limits>

#include "armtune/config/format.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/toolkit/readers/controller_reader.hpp"
#include "armtune/toolkit/readers/params_file.hpp"
#include "armtune/toolkit/readers/scenario_reader.hpp"
#include "armtune/toolkit/parallel.hpp"

namespace armtune {

namespace {

// The selected law: --controller (a name checked here) or the config's `controller`.
Law read_selected_law(ConfigNode& root, const std::string& option) {
  Law law = Law::rbf_iitsmc;
  if (!option.empty()) {
    if (!string_to_law(option, &law))
      throw ConfigError("--controller " + option + ": must be one of " + join(law_names()));
    root.mark_used("controller");
    return law;
  }
  string_to_law(root.string("controller", law_names()), &law);
  return law;
}

PlantSettings read_plant(const ConfigNode& p) {
  PlantSettings ps;
  string_to_plant_kind(p.string("kind", plant_kind_names()), &ps.kind);
  ps.integrator = p.string("integrator", {"ode3", "rk4"}) == "rk4" ? Integrator::rk4 : Integrator::ode3;
  ps.step = p.number("step", Range::open(0.0, 0.1));
  return ps;
}

MetricsSettings read_metrics(const ConfigNode& m, const Scenario& scenario) {
  MetricsSettings ms;
  ms.t_ss = m.number("t_ss", Range::non_negative());
  if (ms.t_ss >= scenario.horizon) m.fail("t_ss", "must be < scenario.horizon");
  ms.recovery_window = m.number("recovery_window", Range::positive());
  ms.chatter_window = m.number("chatter_window", Range::positive());
  ms.settling_fraction = m.number("settling_fraction", Range::open(0.0, 1.0));
  ms.settling_floor = m.number("settling_floor", Range::positive());
  ms.pre_impact_window = m.number("pre_impact_window", Range::positive());
  ms.recovery_band_factor = m.number("recovery_band_factor", Range::at_least(1.0));
  ms.impact_times = scenario.impact_times();
  return ms;
}

CostSettings read_cost(const ConfigNode& c) {
  CostSettings cs;
  cs.weights.w_ss = c.number("w_ss", Range::non_negative());
  cs.weights.w_tv = c.number("w_tv", Range::non_negative());
  cs.weights.w_os = c.number("w_os", Range::non_negative());
  cs.weights.w_ts = c.number("w_ts", Range::non_negative());
  cs.ceiling = c.number("ceiling", Range::positive());
  cs.penalty = c.number("penalty", Range::positive());
  if (cs.penalty < cs.ceiling) c.fail("penalty", "must be >= cost.ceiling");
  return cs;
}

// Every [controllers.<law>] table present; the selected law must have one.
void read_controllers(const ConfigNode& ctrl, Experiment& x) {
  const int n = x.nominal.dof();
  for (const std::string& name : ctrl.keys()) {
    Law law = Law::rbf_iitsmc;
    if (!string_to_law(name, &law)) ctrl.fail(name, "unknown controller law (allowed: " + join(law_names()) + ")");
    x.controllers.emplace(law, read_controller(ctrl.child(name), law, n, x.scenario.horizon));
  }
  const std::string selected = law_to_string(x.controller);
  if (!x.controllers.count(x.controller))
    ctrl.fail(selected, "missing: the selected controller needs a [controllers." + selected + "] table");
  for (auto& [law, spec] : x.controllers) {
    try {
      validate(spec, n);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(x.doc->file() + ": controllers." + e.what());
    }
  }
}

}  // namespace

Experiment load_experiment(const std::string& path, const LoadOptions& options) {
  Experiment x;
  x.config_path = path;
  // --controller and --plant become overrides of the document, so the recorded config is the
  // one that ran.
  std::vector<std::string> overrides = options.overrides;
  if (!options.plant.empty()) {
    PlantKind kind = PlantKind::analytic;
    if (!string_to_plant_kind(options.plant, &kind))
      throw ConfigError("--plant " + options.plant + ": must be " + join(plant_kind_names(), " or "));
    overrides.push_back("plant.kind=\"" + options.plant + "\"");
  }
  Law option_law = Law::rbf_iitsmc;
  if (!options.controller.empty() && string_to_law(options.controller, &option_law))
    overrides.push_back("controller=\"" + options.controller + "\"");
  x.doc = ConfigDoc::load(path, overrides);
  ConfigNode root = x.doc->root();
  x.controller = read_selected_law(root, options.controller);
  x.seed = static_cast<std::uint64_t>(root.integer("seed", 0, std::numeric_limits<long>::max()));
  root.string("arm");
  x.arm_path = x.doc->resolve_key("arm");
  x.nominal = load_experiment_arm(x.arm_path, root);
  const int n = x.nominal.dof();
  if (!options.params_file.empty()) apply_params_file(*x.doc, options.params_file, x.controller, n);

  x.plant = read_plant(root.child("plant"));
  x.scenario = read_scenario(root.child("scenario"), n, x.plant.step);
  x.scenario.noise_seed = x.seed * 0x9E3779B97F4A7C15ull + 1;
  if (x.scenario.perturbation.com_offset.empty())
    x.scenario.perturbation.com_offset.assign(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  x.true_model = perturbed(x.nominal, x.scenario.perturbation);
  x.metrics = read_metrics(root.child("metrics"), x.scenario);
  x.cost = read_cost(root.child("cost"));
  x.decimation = static_cast<int>(root.child("output").integer("decimation", 1, 1000000));
  const ConfigNode limits = root.child("limits");
  x.limits.max_threads = static_cast<std::size_t>(limits.integer("max_threads", 1, static_cast<long>(kMaxThreads)));
  x.limits.memory_mb = limits.number("memory_mb", Range::closed(1.0, 1e9));
  read_controllers(root.child("controllers"), x);
  if (options.check_unknown) x.doc->check_unknown();
  return x;
}

}  // namespace armtune
