// Control-law parameters in lane arrays (method.md §3.2–3.6): the layout of one law's per-lane
// parameters and the one function that reads a ControllerSpec into it. When ControllerSpec is
// reorganised into one parameter struct per law, write_lane_parameters is what changes.
#pragma once

#include "armtune/toolkit/lanes/loop_views.hpp"
#include "armtune/toolkit/laws.hpp"

namespace armtune::lanes {

// The layout for `spec`'s law on n joints with control period T (s). The law, the RBF node
// count and the fractional method, order and hold fix the shape every lane of a batch shares.
// Throws std::invalid_argument for an unknown law, or for the Grünwald–Letnikov integral,
// whose full-memory sum runs on the scalar path only.
LawLayout law_layout(const ControllerSpec& spec, int n, double period);

// Validates spec as make_controller does and writes its parameters into lane `lane` of the
// parameter block `params` (layout.slots slots of `width` lanes). Throws std::invalid_argument
// naming the parameter, or when the spec's shape differs from the layout's.
void write_lane_parameters(const ControllerSpec& spec, const LawLayout& layout, double period, double* params,
                           int width, int lane);

}  // namespace armtune::lanes
