#include "armtune/optimisers/optimizer.hpp"

#include <stdexcept>

#include "armtune/config/format.hpp"
#include "armtune/optimisers/aspso.hpp"
#include "armtune/optimisers/nlopt_optimizer.hpp"
#include "armtune/optimisers/pso.hpp"

namespace armtune {

const char* reached_stop(const StopCriteria& stop, const RunProgress& now, const RunClock& clock) {
  if (now.best <= stop.target_value) return "target";
  if (now.evaluations >= stop.max_evaluations) return "max_evaluations";
  if (now.iteration_complete && now.iterations >= stop.max_iterations) return "max_iterations";
  if (stop.stall_iterations > 0 && now.stalled >= stop.stall_iterations) return "stall";
  if (stop.wall_limited() && clock.seconds() >= stop.max_wall_seconds) return "wall_time";
  return nullptr;
}

std::vector<std::string> optimizer_names() {
  std::vector<std::string> names = {"aspso", "pso"};
  for (const std::string& a : nlopt_algorithm_names()) names.push_back("nlopt:" + a);
  return names;
}

std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const OptimizerSettings& settings) {
  if (name == "aspso") return std::make_unique<AspsoOptimizer>(settings.aspso);
  if (name == "pso") return std::make_unique<PsoOptimizer>(settings.pso);
  for (const std::string& known : optimizer_names()) {
    if (name == known && name.rfind("nlopt:", 0) == 0)
      return std::make_unique<NloptOptimizer>(name.substr(6), settings.nlopt);
  }
  throw std::invalid_argument("unknown optimiser \"" + name + "\" (allowed: " + join(optimizer_names()) + ")");
}

}  // namespace armtune
