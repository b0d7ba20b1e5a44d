// Commands that fit curves check, before any work, that the binary's curve-fit module loads
// (curve_solver_module.cpp). Private to cli/.
#pragma once

#include <string>

namespace armtune::cli {

// Throws ConfigError "<command>: cannot load the module armtune_curve_fit.so (...)".
void require_curve_fit(const std::string& command);

}  // namespace armtune::cli
