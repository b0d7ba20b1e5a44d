#include "armtune/optimisers/tuning_config.hpp"

#include <algorithm>
#include <limits>

#include "armtune/config/error.hpp"

namespace armtune {

void override_tuning(TuningConfig& t, const std::string& optimizer, std::size_t budget, long threads) {
  if (!optimizer.empty()) {
    const std::vector<std::string> names = optimizer_names();
    if (std::find(names.begin(), names.end(), optimizer) == names.end()) {
      std::string allowed;
      for (const auto& s : names) allowed += (allowed.empty() ? "" : ", ") + s;
      throw ConfigError("--optimizer " + optimizer + ": must be one of " + allowed);
    }
    t.optimizer = optimizer;
  }
  if (budget > 0) {
    // An explicit budget is the stopping rule: the config's iteration cap no longer applies.
    t.stop.max_evaluations = budget;
    t.stop.max_iterations = std::numeric_limits<std::size_t>::max();
  }
  if (threads < 0) throw ConfigError("--threads must be >= 0 (0 = every core)");
  if (threads > 0) t.threads = static_cast<std::size_t>(threads);
}

}  // namespace armtune
