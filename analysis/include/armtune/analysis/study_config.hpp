// The [study] and [sweep_weights] tables of an experiment config (method.md §8.4, §8.5): which optimisers, how many
// seeded runs, the seed base, and which cost weights are perturbed by how much. Every value validated on load like the
// rest of the config (a bad value names the file, the key and what is allowed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armtune/config/format.hpp"  // split_list, for names given as one string

namespace armtune {

// [study]: K independent runs per optimiser at one budget ([tuning].budget). Filled by
// read_study (every key but seed_base required; the values are in configs/study-*.toml).
struct StudyConfig {
  std::vector<std::string> optimizers;  // names of optimizer_names(), distinct, at least one
  std::size_t runs = 0;                 // K, in [1, 100000] (the paper: 30)
  std::uint64_t seed_base = 0;          // run r uses study_run_seed(seed_base, r) (study_summary.hpp)
};

// [sweep_weights]: the baseline weights, and each named weight raised and lowered by `perturb`.
// Filled by read_sweep_weights, like StudyConfig.
struct SweepWeightsConfig {
  std::vector<std::string> weights;  // canonical names (canonical_weight_name), distinct
  double perturb = 0.0;              // relative change, in (0, 1): w -> w (1 ± perturb)
  std::string optimizer;             // the optimiser that re-tunes each case
  std::size_t runs = 0;              // seeded runs per case, in [1, 100000]
  std::uint64_t seed_base = 0;       // as StudyConfig::seed_base
};

// One held-out validation scenario of [benchmark] ([[benchmark.validation]]): a config file and/or
// `--set`-style overrides. Every tuned θ is re-simulated on it (method.md §8.7).
struct ValidationScenario {
  std::string name;              // a row label of benchmark.csv: [a-z0-9_-]+, distinct, not "training"
  std::string config;            // resolved path; empty: the benchmark's own config (with its --set)
  std::vector<std::string> set;  // "dotted.key=value" overrides applied over `config`
};

// [benchmark]: K seeded tuning runs per law at one budget and optimiser, each run's best θ
// re-simulated on the training scenario and on every validation scenario. Filled by
// read_benchmark (laws, runs and validation required; values in configs/benchmark-*.toml).
struct BenchmarkConfig {
  std::vector<std::string> laws;  // law names (laws.hpp), distinct, at least one
  std::size_t runs = 0;           // K, in [1, 100000]
  std::uint64_t seed_base = 0;    // run r uses study_run_seed(seed_base, r), the same for every law
  std::string optimizer;          // empty: tuning.optimizer
  std::vector<ValidationScenario> validation;
};

// The name of the training scenario's rows in benchmark.csv.
inline constexpr const char* kTrainingScenario = "training";

// Checks a list of law names (known, no repeats, not empty); `what` names the source in the
// message (e.g. "--laws"). Throws std::invalid_argument.
void validate_law_list(const std::vector<std::string>& names, const std::string& what);

// The cost weights by their config names w_ss, w_tv, w_os, w_ts; the paper's w1..w4 are accepted
// as the same four (w1 = w_ss, w2 = w_tv, w3 = w_os, w4 = w_ts). Returns the config name, or
// throws std::invalid_argument listing the accepted names.
std::string canonical_weight_name(const std::string& name);


// Checks a list of optimiser names (known, no repeats, not empty); `what` names the source in
// the message (e.g. "--optimizers"; empty: no prefix). Throws std::invalid_argument.
void validate_optimizer_list(const std::vector<std::string>& names, const std::string& what);
// Canonicalises a list of weight names (no repeats); throws std::invalid_argument naming `what`.
std::vector<std::string> canonical_weight_list(const std::vector<std::string>& names, const std::string& what);

}  // namespace armtune
