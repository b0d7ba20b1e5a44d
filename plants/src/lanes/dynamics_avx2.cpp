// Lane dynamics and plant kernels for the avx2 target (compiled with its flags, see CMakeLists.txt).
#define ARMTUNE_LANES_TARGET_SUFFIX avx2
#define ARMTUNE_LANES_TAG Avx2Tag
#define ARMTUNE_LANES_DYNAMICS_TABLE kDynamicsAvx2
#define ARMTUNE_LANES_PLANT_TABLE kPlantAvx2
#include "dynamics_instantiate.inc"
