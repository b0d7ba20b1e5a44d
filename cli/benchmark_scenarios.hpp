// The scenarios of `armtune benchmark` (method.md §8.7): the training scenario and the held-out
// validation scenarios of [[benchmark.validation]], each loaded (and so validated) once per law
// before any run starts, and the re-simulation of one run's tuned parameters on all of them.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armtune/analysis/benchmark_summary.hpp"
#include "armtune/analysis/study_config.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/parameter_space.hpp"
#include "commands.hpp"

namespace armtune::cli {

struct BenchmarkScenario {
  std::string name;  // "training" or the validation scenario's name
  Experiment x;      // its experiment, with the law under test selected
};

// Loads the training scenario (`train`: the benchmark's --config, --plant, --set; its law is
// ignored) and every validation scenario of `b` for `law`. A validation scenario without
// `config` is the benchmark's config with the same --set and --plant, then its own `set`; one
// with `config` is that file with its `set` only. The law's untuned parameters are each
// scenario's own [controllers.<law>]. Throws ConfigError for any bad value.
std::vector<BenchmarkScenario> load_benchmark_scenarios(const ExperimentArgs& train, const BenchmarkConfig& b,
                                                        const std::string& law);

// What of the scenarios decides the validation rows (for the benchmark's settings fingerprint):
// per validation scenario its name, its overrides and its config as loaded (without the tables
// of the tuning commands and the law selection), so that editing a scenario file is noticed.
nlohmann::json scenarios_settings(const std::vector<BenchmarkScenario>& scenarios, const BenchmarkConfig& b);

// Re-simulates one run on every scenario: the spec is each scenario's [controllers.<law>] with the
// entries of `space` taken from `tuned` (the run's best_params.toml as loaded). A run that
// diverges is a row with its status and penalty J. One row per scenario, in order.
// lanes: as tuning.lanes; J then comes from the lane kernel (the bits the tuner saw, docs/lanes.md).
std::vector<BenchmarkRow> resimulate_run(const std::vector<BenchmarkScenario>& scenarios, const ParameterSpace& space,
                                         const ControllerSpec& tuned, std::size_t run, std::uint64_t seed,
                                         const std::string& progress_label, int lanes = 1);

// validation.csv of a run directory: benchmark_csv_header() and the run's rows; and read back
// (the same rows; the numbers round-trip their text).
std::string validation_csv(const std::vector<BenchmarkRow>& rows);
std::vector<BenchmarkRow> read_validation_csv(const std::string& path);

}  // namespace armtune::cli
