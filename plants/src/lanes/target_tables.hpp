// The kernel tables each per-target translation unit defines (constant-initialised objects, so
// that selecting a target runs no code built for it).
#pragma once

#include "armtune/plants/lanes/lane_views.hpp"

namespace armtune::lanes {

extern const DynamicsKernels kDynamicsSse2, kDynamicsAvx2, kDynamicsAvx512;
extern const PlantKernels kPlantSse2, kPlantAvx2, kPlantAvx512;

}  // namespace armtune::lanes
