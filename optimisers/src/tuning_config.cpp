#include "armtune/optimisers/tuning_config.hpp"

#include <algorithm>
#include <limits>

#include "armtune/config/error.hpp"
#include "armtune/config/format.hpp"
#include "armtune/toolkit/parallel.hpp"

namespace armtune {

void override_tuning(TuningConfig& t, const std::string& optimizer, std::size_t budget, long threads) {
  if (!optimizer.empty()) {
    const std::vector<std::string> names = optimizer_names();
    if (std::find(names.begin(), names.end(), optimizer) == names.end())
      throw ConfigError("--optimizer " + optimizer + ": must be one of " + join(names));
    t.optimizer = optimizer;
  }
  if (budget > 0) {
    // An explicit budget is the stopping rule: the config's iteration cap no longer applies.
    t.stop.max_evaluations = budget;
    t.stop.max_iterations = std::numeric_limits<std::size_t>::max();
  }
  if (threads < 0 || threads > static_cast<long>(kMaxThreads))
    throw ConfigError("--threads = " + std::to_string(threads) + ": must be in [0, " + std::to_string(kMaxThreads) +
                      "] (0 = every core)");
  if (threads > 0) t.threads = static_cast<std::size_t>(threads);
}

int lanes_with_flag(int configured, long flag) {
  if (flag == -1) return configured;
  if (flag < 0 || flag > kMaxLanes)
    throw ConfigError("--lanes = " + std::to_string(flag) + ": must be in [0, " + std::to_string(kMaxLanes) +
                      "] (1 = scalar path, 0 = one vector of the widest SIMD target)");
  return static_cast<int>(flag);
}

void override_lanes(TuningConfig& t, long lanes) { t.lanes = lanes_with_flag(t.lanes, lanes); }

}  // namespace armtune
