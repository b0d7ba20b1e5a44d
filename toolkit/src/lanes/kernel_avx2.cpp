// Closed-loop lane kernels for the avx2 target (compiled with its flags, see CMakeLists.txt).
#define ARMTUNE_LANES_TARGET_SUFFIX avx2
#define ARMTUNE_LANES_TAG Avx2Tag
#define ARMTUNE_LANES_LOOP_TABLE kLoopAvx2
#include "kernel_instantiate.inc"
