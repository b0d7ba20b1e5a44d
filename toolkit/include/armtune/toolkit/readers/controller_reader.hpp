// Reader of a [controllers.<law>] table.
#pragma once

#include <string>

#include "armtune/config/node.hpp"
#include "armtune/toolkit/controller.hpp"

namespace armtune {

// Reads [controllers.<law>] for an arm of n joints: every parameter of the law's table
// (laws.hpp) with its range (mu, alpha in (0, 1); delta, Phi > 0; gains >= 0), and for
// rbf-iitsmc the [fractional] and [rbf] operator tables. `horizon`: for the full-memory Grünwald–Letnikov buffer.
ControllerSpec read_controller(const ConfigNode& node, Law law, int n, double horizon);

}  // namespace armtune
