// Readers of the [study] and [sweep_weights] tables of an experiment config. Each table's keys
// are described once (study_reader.cpp): key, member, allowed values, meaning.
#pragma once

#include <cstdint>

#include "armtune/analysis/study_config.hpp"
#include "armtune/config/node.hpp"

namespace armtune {

// Reads [study] (optimizers, runs, seed_base) from `node`. Every key is required except
// seed_base, which defaults to `default_seed` (the config's `seed`). `optimizers` is an array
// of names or one comma-separated string. Throws ConfigError naming file, key, value and what
// is allowed.
StudyConfig read_study(const ConfigNode& node, std::uint64_t default_seed);
// Reads [sweep_weights] (weights, perturb, optimizer, runs, seed_base); as read_study.
SweepWeightsConfig read_sweep_weights(const ConfigNode& node, std::uint64_t default_seed);
// Reads [benchmark] (laws, runs, seed_base, optimizer, [[benchmark.validation]] with name, config,
// set); `config` is resolved against the directory of the config file. As read_study.
BenchmarkConfig read_benchmark(const ConfigNode& node, std::uint64_t default_seed);

}  // namespace armtune
