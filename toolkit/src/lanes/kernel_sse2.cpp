// Closed-loop lane kernels for the sse2 target (compiled with its flags, see CMakeLists.txt).
#define ARMTUNE_LANES_TARGET_SUFFIX sse2
#define ARMTUNE_LANES_TAG Sse2Tag
#define ARMTUNE_LANES_LOOP_TABLE kLoopSse2
#include "kernel_instantiate.inc"
