// Readers of the [study] and [sweep_weights] tables of an experiment config.
#pragma once

#include <cstdint>

#include "armtune/analysis/study_config.hpp"
#include "armtune/config/document.hpp"

namespace armtune {

// Reads [study] (optimizers, runs, seed_base) from `node`; `doc` is the document the node
// belongs to (string arrays are read from it); `default_seed`: seed_base when absent (the
// config's `seed`). `optimizers` is an array of names or one comma-separated string. Throws
// ConfigError naming file, key and allowed values.
StudyConfig read_study(const ConfigNode& node, const ConfigDoc& doc, std::uint64_t default_seed);
// Reads [sweep_weights] (weights, perturb, optimizer, runs, seed_base); as read_study.
SweepWeightsConfig read_sweep_weights(const ConfigNode& node, const ConfigDoc& doc, std::uint64_t default_seed);

}  // namespace armtune
