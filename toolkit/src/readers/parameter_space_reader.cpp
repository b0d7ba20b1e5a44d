#include "armtune/toolkit/readers/parameter_space_reader.hpp"

#include <stdexcept>

namespace armtune {

ParameterSpace read_parameter_space(const ConfigNode& node, Law law, int n) {
  std::vector<ParameterDef> defs;
  const std::vector<ConfigNode> entries = node.table_array("parameter");
  if (entries.empty()) node.fail("parameter", "missing: at least one [[tuning.parameter]] is required");
  for (const ConfigNode& e : entries) {
    ParameterDef d;
    d.name = e.string("name");
    d.joint = static_cast<int>(e.integer("joint", 0, n)) - 1;
    d.tuned = e.boolean("tuned");
    // A tuned entry needs bounds and a scale, a fixed one a value; the other keys may stay in
    // the file (to switch `tuned` back and forth) and are checked all the same.
    if (d.tuned || e.has("lower")) d.lower = e.number("lower", Range::any());
    if (d.tuned || e.has("upper")) d.upper = e.number("upper", Range::any());
    if (d.tuned || e.has("scale")) d.log_scale = e.string("scale", {"linear", "log"}) == "log";
    if (!d.tuned || e.has("value")) d.value = e.number("value", Range::any());
    defs.push_back(d);
  }
  try {
    return ParameterSpace(law, n, std::move(defs));
  } catch (const std::invalid_argument& ex) {
    throw ConfigError(node.file() + ": " + ex.what());
  }
}

}  // namespace armtune
