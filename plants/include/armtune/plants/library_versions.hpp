// Versions of the libraries the plants are built on, for run records.
#pragma once

#include <string>

namespace armtune {

// "0.16 (<dGetConfiguration() tokens>)": the Open Dynamics Engine and how it was configured.
std::string ode_library_version();

// "3.4.0": Eigen.
std::string eigen_library_version();

}  // namespace armtune
