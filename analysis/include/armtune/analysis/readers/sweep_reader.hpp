// Reader of the [sweep_boundary] table of an experiment config (method.md §8.2–8.3): the sweep's
// span, points and threads, and in [sweep_boundary.fit] the Ceres fit of each curve. The keys
// are described once (boundary_sweep_fields(), sweep_fit_fields()); every key is required.
#pragma once

#include "armtune/analysis/boundary_sweep.hpp"
#include "armtune/config/node.hpp"

namespace armtune {

struct SweepBoundaryConfig {
  BoundarySweepSettings sweep;  // param is not a config key (--param chooses it)
  SweepFitSettings fit;
};

// Throws ConfigError naming file, key, value and what is allowed.
SweepBoundaryConfig read_sweep_boundary(const ConfigNode& node);

}  // namespace armtune
