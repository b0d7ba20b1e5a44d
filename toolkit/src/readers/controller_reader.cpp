#include "armtune/toolkit/readers/controller_reader.hpp"

#include <variant>

namespace armtune {

namespace {

// The fixed operator settings of RBF-IITSMC: [controllers.rbf-iitsmc.fractional] and [.rbf].
void read_operators(const ConfigNode& node, double horizon, RbfIitsmcParams& p) {
  const ConfigNode f = node.child("fractional");
  FractionalApproximation& fa = p.fractional;
  fa.method = f.string("method", {"oustaloup", "refined_oustaloup", "grunwald_letnikov"});
  fa.omega_b = f.number("omega_b", Range::positive());
  fa.omega_h = f.number("omega_h", Range::positive());
  if (fa.omega_h <= fa.omega_b) f.fail("omega_h", "must be > omega_b");
  fa.order = static_cast<int>(f.integer("order", 1, 50));
  fa.hold = f.string("hold", {"first_order", "zero_order"});
  fa.refined_b = f.number("refined_b", Range::positive());
  fa.refined_d = f.number("refined_d", Range::positive());
  fa.memory = static_cast<int>(f.integer("memory", 0, 100000000));
  fa.horizon = horizon;
  fa.history = f.number("history", Range::closed(0.0, 100.0));
  const ConfigNode r = node.child("rbf");
  RbfLayout& rl = p.rbf;
  rl.nodes = static_cast<int>(r.integer("nodes", 1, 1000));
  rl.centre_lo = r.number("centre_min", Range::any());
  rl.centre_hi = r.number("centre_max", Range::any());
  if (rl.centre_hi < rl.centre_lo) r.fail("centre_max", "must be >= centre_min");
  rl.width = r.number("width", Range::positive());
}

}  // namespace

ControllerSpec read_controller(const ConfigNode& node, Law law, int n, double horizon) {
  ControllerSpec spec = empty_spec(law);
  const std::vector<ParameterInfo>& table = law_parameters(law);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const ParameterSlot slot = parameter_slot(spec, k);
    if (slot.vector)
      *slot.vector = node.vector(table[k].name, n, table[k].range);
    else
      *slot.scalar = node.number(table[k].name, table[k].range);
  }
  if (auto* p = std::get_if<RbfIitsmcParams>(&spec.params)) read_operators(node, horizon, *p);
  return spec;
}

}  // namespace armtune
