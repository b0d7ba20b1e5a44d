// make_plant (SPEC §1): the plant kinds behind the one Plant interface.
#include "armtune/plants/plant.hpp"

#include <stdexcept>

#include "armtune/plants/analytic_plant.hpp"
#include "armtune/plants/ode_plant.hpp"

namespace armtune {

std::unique_ptr<Plant> make_plant(const ArmModel& true_model, const PlantLoads& loads,
                                  const PlantSettings& settings) {
  if (settings.kind == "analytic")
    return make_analytic_plant(true_model, loads, settings.integrator, settings.step);
  if (settings.kind == "ode") return std::make_unique<OdePlant>(true_model, loads, settings.step);
  throw std::invalid_argument("make_plant: unknown plant kind \"" + settings.kind +
                              "\"; allowed kinds: \"analytic\", \"ode\"");
}

}  // namespace armtune
