// make_plant (method.md §1.10–1.11): the plant kinds behind the one Plant interface.
#include "armtune/plants/plant.hpp"

#include <stdexcept>

#include "armtune/config/enum_names.hpp"
#include "armtune/plants/analytic_plant.hpp"
#include "armtune/plants/ode_plant.hpp"

namespace armtune {

namespace {
constexpr EnumName<PlantKind> kPlantKinds[] = {{PlantKind::analytic, "analytic"}, {PlantKind::ode, "ode"}};
}  // namespace

const char* plant_kind_to_string(PlantKind kind) { return enum_to_string(kPlantKinds, kind); }

bool string_to_plant_kind(const std::string& name, PlantKind* kind) { return string_to_enum(kPlantKinds, name, kind); }

std::vector<std::string> plant_kind_names() { return enum_names(kPlantKinds); }

std::unique_ptr<Plant> make_plant(const ArmModel& true_model, const PlantLoads& loads, const PlantSettings& settings) {
  switch (settings.kind) {
    case PlantKind::analytic:
      return make_analytic_plant(true_model, loads, settings.integrator, settings.step);
    case PlantKind::ode:
      return std::make_unique<OdePlant>(true_model, loads, settings.step);
  }
  throw std::invalid_argument("make_plant: unknown plant kind");
}

}  // namespace armtune
