// Closed-loop lane kernels for the avx512 target (compiled with its flags, see CMakeLists.txt).
#define ARMTUNE_LANES_TARGET_SUFFIX avx512
#define ARMTUNE_LANES_TAG Avx512Tag
#define ARMTUNE_LANES_LOOP_TABLE kLoopAvx512
#include "kernel_instantiate.inc"
