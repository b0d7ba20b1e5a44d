#include "armtune/toolkit/readers/parameter_space_reader.hpp"

#include <stdexcept>

#include "armtune/config/format.hpp"

namespace armtune {

namespace {

ParameterDef read_entry(const ConfigNode& e, int n) {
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
  return d;
}

}  // namespace

std::map<Law, ParameterSpace> read_parameter_spaces(const ConfigNode& node, int n) {
  if (node.has("parameter"))
    node.fail("parameter",
              "moved: the space of each law is now a [[tuning.space.<law>]] array, e.g. "
              "[[tuning.space.rbf-iitsmc]] (docs/configuration.md)");
  if (!node.has("space"))
    node.fail("space",
              "missing: at least one [[tuning.space.<law>]] array is required (laws: " + join(law_names()) + ")");
  const ConfigNode spaces = node.child("space");
  std::map<Law, ParameterSpace> out;
  for (const std::string& name : spaces.keys()) {
    Law law = Law::rbf_iitsmc;
    if (!string_to_law(name, &law)) spaces.fail(name, "not a law (allowed: " + join(law_names()) + ")");
    const std::vector<ConfigNode> entries = spaces.table_array(name);
    if (entries.empty()) spaces.fail(name, "must be an array of tables [[" + spaces.key_path(name) + "]], not empty");
    std::vector<ParameterDef> defs;
    for (const ConfigNode& e : entries) defs.push_back(read_entry(e, n));
    try {
      out.emplace(law, ParameterSpace(law, n, std::move(defs)));
    } catch (const std::invalid_argument& ex) {
      throw ConfigError(node.file() + ": " + ex.what());
    }
  }
  return out;
}

}  // namespace armtune
