#include "armtune/plants/library_versions.hpp"

#include <ode/ode.h>

#include <Eigen/Core>

namespace armtune {

std::string ode_library_version() { return std::string("0.16 (") + dGetConfiguration() + ")"; }

std::string eigen_library_version() {
  return std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
         std::to_string(EIGEN_MINOR_VERSION);
}

}  // namespace armtune
