// One experiment config (configs/*.toml): the arm, the plant, the scenario, every controller's
// parameters, metrics, cost and output settings — loaded and validated together (SPEC §5–6).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/config_reader.hpp"
#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/metrics.hpp"
#include "armtune/toolkit/scenario.hpp"

namespace armtune {

struct LoadOptions {
  std::vector<std::string> overrides;  // --set key=value
  std::string controller;              // --controller (empty: the config's `controller`)
  std::string plant;                   // --plant (empty: the config's plant.kind)
  std::string params_file;             // --params: TOML of parameter values for the law
  bool check_unknown = true;           // false when another module reads more sections
};

struct Experiment {
  std::shared_ptr<ConfigDoc> doc;
  std::string config_path;
  std::string arm_path;
  ArmModel nominal;     // what the controller knows
  ArmModel true_model;  // the plant: nominal perturbed by the scenario
  PlantSettings plant;
  Scenario scenario;
  std::string controller;                          // the selected law
  std::map<std::string, ControllerSpec> controllers;  // every law present in [controllers]
  MetricsSettings metrics;
  CostSettings cost;
  int decimation = 1;
  std::uint64_t seed = 0;

  const ControllerSpec& selected() const { return controllers.at(controller); }
  ClosedLoop make_loop() const;
};

// Loads and validates `path`. Throws ConfigError (file, key, allowed range) on the first bad
// value. With options.check_unknown, unknown keys are rejected too; otherwise call
// experiment.doc->check_unknown() after the other sections were read.
Experiment load_experiment(const std::string& path, const LoadOptions& options = {});

// Writes the values of a parameter file (flat TOML: name = value or [n values], an optional
// `law` and an optional [meta] table of provenance) over [controllers.<law>] before the
// experiment is read. Names and values are checked against the law (errors name the params
// file); n: the arm's joints.
void apply_params_file(ConfigDoc& doc, const std::string& params_file, const std::string& law, int n);

}  // namespace armtune
