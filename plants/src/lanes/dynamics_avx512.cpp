// Lane dynamics and plant kernels for the avx512 target (compiled with its flags, see CMakeLists.txt).
#define ARMTUNE_LANES_TARGET_SUFFIX avx512
#define ARMTUNE_LANES_TAG Avx512Tag
#define ARMTUNE_LANES_DYNAMICS_TABLE kDynamicsAvx512
#define ARMTUNE_LANES_PLANT_TABLE kPlantAvx512
#include "dynamics_instantiate.inc"
