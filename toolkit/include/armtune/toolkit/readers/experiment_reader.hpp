// Loading an experiment config (configs/*.toml) with full validation, and parameter files
// (best_params.toml) written over a law's table.
#pragma once

#include <string>
#include <vector>

#include "armtune/config/document.hpp"
#include "armtune/toolkit/experiment.hpp"

namespace armtune {

struct LoadOptions {
  std::vector<std::string> overrides;  // --set key=value
  std::string controller;              // --controller (empty: the config's `controller`)
  std::string plant;                   // --plant (empty: the config's plant.kind)
  std::string params_file;             // --params: TOML of parameter values for the law
  bool check_unknown = true;           // false when another module reads more sections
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
