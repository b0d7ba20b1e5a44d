#include "armtune/optimisers/optimizer.hpp"

#include <cmath>
#include <stdexcept>

#include "armtune/config/format.hpp"
#include "armtune/optimisers/aspso.hpp"
#include "armtune/optimisers/nlopt_optimizer.hpp"
#include "armtune/optimisers/pso.hpp"

namespace armtune {

void StopCriteria::validate() const {
  if (max_evaluations < 1) throw std::invalid_argument("stop.max_evaluations must be >= 1");
  if (std::isnan(target_value)) throw std::invalid_argument("stop.target_value must not be NaN");
  if (!(max_wall_seconds >= 0.0))
    throw std::invalid_argument("stop.max_wall_seconds must be >= 0 (0 or inf = off)");
}

std::vector<std::string> optimizer_names() {
  return {"aspso",          "pso",           "nlopt:GN_DIRECT_L", "nlopt:GN_CRS2_LM",
          "nlopt:GN_ISRES", "nlopt:GN_ESCH", "nlopt:GN_MLSL_LDS"};
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name,
                                          const OptimizerSettings& settings) {
  if (name == "aspso") return std::make_unique<AspsoOptimizer>(settings.aspso);
  if (name == "pso") return std::make_unique<PsoOptimizer>(settings.pso);
  for (const std::string& known : optimizer_names()) {
    if (name == known && name.rfind("nlopt:", 0) == 0)
      return std::make_unique<NloptOptimizer>(name.substr(6), settings.nlopt);
  }
  throw std::invalid_argument("unknown optimiser \"" + name + "\" (allowed: " + join(optimizer_names()) + ")");
}

}  // namespace armtune
