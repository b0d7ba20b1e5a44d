#include "armtune/toolkit/readers/scenario_reader.hpp"

#include <cmath>
#include <string>

namespace armtune {

Reference read_reference(const ConfigNode& node, int n) {
  Eigen::VectorXd offset = node.vector("offset", n, Range::any());
  std::vector<SineComponent> comps;
  for (const ConfigNode& c : node.table_array("component")) {
    SineComponent s;
    s.amplitude = c.vector("amplitude", n, Range::any());
    s.omega = c.vector("omega", n, Range::non_negative());
    s.phase = c.vector("phase", n, Range::any());
    comps.push_back(std::move(s));
  }
  return Reference(std::move(offset), std::move(comps));
}

Scenario read_scenario(const ConfigNode& node, int n, double plant_step) {
  Scenario s;
  s.horizon = node.number("horizon", Range::positive());
  s.control_period = node.number("control_period", Range::positive());
  const double ratio = s.control_period / plant_step;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1)
    node.fail("control_period", "must be a whole multiple (>= 1) of plant.step = " + std::to_string(plant_step));
  if (s.horizon < 10 * s.control_period) node.fail("horizon", "must span at least 10 control periods");
  s.reference = read_reference(node.child("reference"), n);
  s.initial_error = node.vector("initial_error", n, Range::any());
  s.initial_rate_error = node.vector("initial_rate_error", n, Range::any());
  s.max_abs_error = node.number("max_abs_error", Range::positive());
  s.max_rate_factor = node.number("max_rate_factor", Range::positive());

  s.loads.friction = node.boolean("friction");
  if (auto d = node.child_optional("disturbance")) {
    s.loads.disturbance.amplitude = d->vector("amplitude", n, Range::any());
    s.loads.disturbance.omega = d->vector("omega", n, Range::non_negative());
    s.loads.disturbance.phase = d->vector("phase", n, Range::any());
  }
  for (const ConfigNode& i : node.table_array("impact")) {
    Impact imp;
    imp.time = i.number("time", Range::positive());  // an impact at or after the horizon never happens
    imp.amplitude = i.vector("amplitude", n, Range::any());
    imp.duration = i.number("duration", Range::non_negative());
    if (!s.loads.disturbance.impacts.empty() && imp.time <= s.loads.disturbance.impacts.back().time)
      i.fail("time", "impacts must be listed in increasing time");
    s.loads.disturbance.impacts.push_back(imp);
  }

  const ConfigNode p = node.child("perturbation");
  s.perturbation.mass_factor = p.vector("mass_factor", n, Range::positive());
  s.perturbation.inertia_factor = p.vector("inertia_factor", n, Range::positive());
  if (p.has("com_offset")) {
    const std::vector<double> flat = p.list("com_offset", Range::any(), 3 * n, 3 * n);
    for (int i = 0; i < n; ++i) s.perturbation.com_offset.emplace_back(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
  }

  if (auto pr = node.child_optional("practical")) {
    s.practical.saturation = pr->boolean_or("saturation", false);
    s.practical.noise_q_std = pr->number_or("noise_q_std", 0.0, Range::non_negative());
    s.practical.noise_dq_std = pr->number_or("noise_dq_std", 0.0, Range::non_negative());
    s.practical.delay_ticks = static_cast<int>(pr->integer_or("delay_ticks", 0, 0, 100000));
  }
  return s;
}

}  // namespace armtune
