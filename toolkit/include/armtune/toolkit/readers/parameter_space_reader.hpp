// Reader of a [tuning] table's parameter spaces: one `[[tuning.space.<law>]]` array per law
// (method.md §6.5), so one config can tune any of its laws and `tuning.law` (or --law) chooses.
#pragma once

#include <map>
#include <string>

#include "armtune/config/node.hpp"
#include "armtune/toolkit/parameter_space.hpp"

namespace armtune {

// Reads every `[[space.<law>]]` array of the [tuning] table `node` (entries: name, joint (0 =
// all, 1..n), lower, upper, scale = "linear" | "log", tuned, value) — all of them, so a bad entry
// of a law not tuned now is still reported. A key under `space` that is not a law name, an empty
// array and the old `[[tuning.parameter]]` form throw ConfigError naming file and key.
std::map<Law, ParameterSpace> read_parameter_spaces(const ConfigNode& node, int n);

}  // namespace armtune
