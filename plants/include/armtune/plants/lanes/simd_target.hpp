// The SIMD targets the lane kernels are compiled for, and the one this CPU runs (method.md §4.1:
// lane-batched closed loops). Every target is built into every binary (per-target translation
// units compiled with their own instruction-set flags) and chosen at run time from CPUID and the
// operating system's saved vector state, so a portable build uses AVX-512 where the CPU has it
// and still runs on a baseline x86-64 CPU.
//
// Every target computes the same bits: the kernels use no fused multiply-add (they are compiled
// with -ffp-contract=off and use xsimd's non-FMA architectures), and every vector function is
// evaluated element by element with the same operation sequence on every target (see simd_math.hpp).
#pragma once

#include <string>
#include <vector>

namespace armtune::lanes {

enum class SimdTarget {
  sse2,    // 2 doubles per vector (every x86-64 CPU)
  avx2,    // 4 doubles per vector
  avx512,  // 8 doubles per vector (AVX-512 F, CD, DQ, BW)
};

// "sse2" | "avx2" | "avx512": the string recorded with results.
const char* simd_target_name(SimdTarget target);
// Throws std::invalid_argument naming the allowed names.
SimdTarget parse_simd_target(const std::string& name);
// Doubles per vector: 2, 4, 8.
int simd_target_width(SimdTarget target);
// Whether this CPU and operating system can run the target.
bool simd_target_supported(SimdTarget target);
// The widest supported target.
SimdTarget best_simd_target();
// Every supported target, narrowest first.
std::vector<SimdTarget> supported_simd_targets();
// Throws std::invalid_argument naming the target unless this CPU can run it.
void require_simd_target(SimdTarget target);

// The one of three per-target objects (e.g. kernel tables) that belongs to `target`, after
// require_simd_target(target).
template <class T>
const T& for_target(SimdTarget target, const T& sse2, const T& avx2, const T& avx512) {
  require_simd_target(target);
  return target == SimdTarget::sse2 ? sse2 : (target == SimdTarget::avx2 ? avx2 : avx512);
}

}  // namespace armtune::lanes
