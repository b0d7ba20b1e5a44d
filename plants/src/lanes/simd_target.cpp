// Run-time selection of the lane kernels' SIMD target (simd_target.hpp).
#include "armtune/plants/lanes/simd_target.hpp"

#include <stdexcept>
#include <string>

namespace armtune::lanes {

const char* simd_target_name(SimdTarget target) {
  switch (target) {
    case SimdTarget::sse2:
      return "sse2";
    case SimdTarget::avx2:
      return "avx2";
    case SimdTarget::avx512:
      return "avx512";
  }
  return "unknown";
}

SimdTarget parse_simd_target(const std::string& name) {
  for (SimdTarget t : {SimdTarget::sse2, SimdTarget::avx2, SimdTarget::avx512})
    if (name == simd_target_name(t)) return t;
  throw std::invalid_argument("SIMD target \"" + name + "\" is unknown: allowed sse2, avx2, avx512");
}

int simd_target_width(SimdTarget target) {
  switch (target) {
    case SimdTarget::sse2:
      return 2;
    case SimdTarget::avx2:
      return 4;
    case SimdTarget::avx512:
      return 8;
  }
  return 0;
}

// libgcc's __builtin_cpu_supports reports an AVX feature only when the operating system also
// saves its register state (XGETBV), which CPUID alone does not say (a hypervisor may hide it).
bool simd_target_supported(SimdTarget target) {
  __builtin_cpu_init();
  switch (target) {
    case SimdTarget::sse2:
      return true;  // part of x86-64
    case SimdTarget::avx2:
      return __builtin_cpu_supports("avx2");
    case SimdTarget::avx512:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512cd") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw");
  }
  return false;
}

std::vector<SimdTarget> supported_simd_targets() {
  std::vector<SimdTarget> out;
  for (SimdTarget t : {SimdTarget::sse2, SimdTarget::avx2, SimdTarget::avx512})
    if (simd_target_supported(t)) out.push_back(t);
  return out;
}

void require_simd_target(SimdTarget target) {
  if (!simd_target_supported(target))
    throw std::invalid_argument(std::string("SIMD target ") + simd_target_name(target) +
                                " is not supported by this CPU");
}

SimdTarget best_simd_target() { return supported_simd_targets().back(); }

}  // namespace armtune::lanes
