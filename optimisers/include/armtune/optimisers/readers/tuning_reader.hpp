// Reader of the [tuning] table of an experiment config.
#pragma once

#include "armtune/config/node.hpp"
#include "armtune/optimisers/tuning_config.hpp"

namespace armtune {

// Reads [tuning] (law, optimizer, budget, iterations, stall_iterations, target, wall_seconds,
// threads, early_termination, [tuning.aspso], [tuning.pso], [tuning.nlopt], [[tuning.space.<law>]])
// on n joints; `space` is the space of `law`, which must be present. Throws ConfigError naming
// file, key and allowed range.
TuningConfig read_tuning(const ConfigNode& node, int n);

}  // namespace armtune
