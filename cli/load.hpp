// Loading a config for a command: the experiment (toolkit) plus the sections read by the
// modules above it ([tuning] …), then the unknown-key check over the whole file — so every
// command validates every value of the file it is given, not only the ones it uses.
#pragma once

#include <optional>

#include "armtune/analysis/readers/sweep_reader.hpp"
#include "armtune/analysis/study_config.hpp"
#include "armtune/optimisers/tuning_config.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"
#include "commands.hpp"

namespace armtune::cli {

struct Loaded {
  Experiment x;
  std::optional<TuningConfig> tuning;                 // when the file has a [tuning] table
  std::optional<StudyConfig> study;                   // when the file has a [study] table
  std::optional<SweepWeightsConfig> sweep_weights;    // when the file has a [sweep_weights] table
  std::optional<SweepBoundaryConfig> sweep_boundary;  // when the file has a [sweep_boundary] table
  std::optional<BenchmarkConfig> benchmark;           // when the file has a [benchmark] table
};

// `params_file`, `controller`: as LoadOptions (empty = the config's).
Loaded load_config(const ExperimentArgs& args);

}  // namespace armtune::cli
