// One experiment config (configs/*.toml): the arm, the plant, the scenario, every controller's
// parameters, metrics, cost and output settings — loaded and validated together (method.md §4–6).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/metrics.hpp"
#include "armtune/toolkit/scenario.hpp"

namespace armtune {

class ConfigDoc;  // armtune/config/document.hpp

// [limits]: resource caps, checked before any work (docs/configuration.md, "Resource limits").
struct Limits {
  std::size_t max_threads = 1;  // cap on every thread count (flags and config keys; 0 = every core, capped)
  double memory_mb = 0.0;       // cap on a command's estimated memory, MB (1e6 bytes)
};

struct Experiment {
  std::shared_ptr<ConfigDoc> doc;
  std::string config_path;
  std::string arm_path;
  ArmModel nominal;     // what the controller knows
  ArmModel true_model;  // the plant: nominal perturbed by the scenario
  PlantSettings plant;
  Scenario scenario;
  Law controller = Law::rbf_iitsmc;           // the selected law
  std::map<Law, ControllerSpec> controllers;  // every law present in [controllers]
  MetricsSettings metrics;
  CostSettings cost;
  int decimation = 1;
  std::uint64_t seed = 0;
  Limits limits;

  const ControllerSpec& selected() const { return controllers.at(controller); }
  ClosedLoop make_loop() const;
};

}  // namespace armtune
