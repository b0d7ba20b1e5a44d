// Lane dynamics and plant kernels for the sse2 target (compiled with its flags, see CMakeLists.txt).
#define ARMTUNE_LANES_TARGET_SUFFIX sse2
#define ARMTUNE_LANES_TAG Sse2Tag
#define ARMTUNE_LANES_DYNAMICS_TABLE kDynamicsSse2
#define ARMTUNE_LANES_PLANT_TABLE kPlantSse2
#include "dynamics_instantiate.inc"
