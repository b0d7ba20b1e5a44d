// Reader of a [tuning] table's [[parameter]] entries (the tuned parameter space).
#pragma once

#include <string>

#include "armtune/config/node.hpp"
#include "armtune/toolkit/parameter_space.hpp"

namespace armtune {

// Reads `[[parameter]]` entries (name, joint (0 = all, 1..n), lower, upper, scale = "linear" |
// "log", tuned, value) of a [tuning] table. Throws ConfigError naming file and key.
ParameterSpace read_parameter_space(const ConfigNode& node, Law law, int n);

}  // namespace armtune
