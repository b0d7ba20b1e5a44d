// Loading an experiment config (configs/*.toml) with full validation (a --params file is
// written over the law's table first: params_file.hpp).
#pragma once

#include <string>
#include <vector>

#include "armtune/config/document.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/readers/params_file.hpp"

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

}  // namespace armtune
