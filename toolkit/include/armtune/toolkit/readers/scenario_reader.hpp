// Readers of the [scenario] table and its [scenario.reference] (docs/configuration.md).
#pragma once

#include "armtune/config/node.hpp"
#include "armtune/toolkit/reference.hpp"
#include "armtune/toolkit/scenario.hpp"

namespace armtune {

// Reads [scenario.reference] (offset, [[component]] amplitude/omega/phase) for n joints.
Reference read_reference(const ConfigNode& node, int n);

// Reads a [scenario] table for an arm of n joints. `plant_step`: the plant's internal step,
// used to check that the control period is a whole multiple of it.
Scenario read_scenario(const ConfigNode& node, int n, double plant_step);

}  // namespace armtune
