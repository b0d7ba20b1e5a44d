// The closed-loop kernel tables each kernel_<target>.cpp defines (constant-initialised).
#pragma once

#include "armtune/toolkit/lanes/loop_views.hpp"

namespace armtune::lanes {

extern const LoopKernels kLoopSse2, kLoopAvx2, kLoopAvx512;

}  // namespace armtune::lanes
