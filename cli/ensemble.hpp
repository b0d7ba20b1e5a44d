// The members of a robust-tuning cost ([tuning.ensemble], method.md §6.6) built as experiments:
// member k is its config (the main one when it names none) loaded with the command line's --set
// and --plant, then its own `set`, validated like any config before any work. Every member must
// carry the main config's controller tables (`controller`, [controllers.*]): the ensemble tunes
// one law with one set of fixed gains, only the scenario and the plant differ.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armtune/optimisers/readers/ensemble_reader.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "commands.hpp"

namespace armtune::cli {

struct Ensemble {
  EnsembleAggregate aggregate = EnsembleAggregate::mean;
  std::vector<std::string> names;                    // member names, in member order
  std::vector<std::unique_ptr<Experiment>> members;  // empty: no [tuning.ensemble] (the experiment alone)

  bool configured() const { return !members.empty(); }
  std::size_t size() const { return configured() ? members.size() : 1; }
  // The members' experiments for TuningCost; `main` alone when none is configured.
  std::vector<const Experiment*> experiments(const Experiment& main) const;
  // Member k (0-based) of size(); `main` when none is configured.
  const Experiment& member(std::size_t k, const Experiment& main) const;
};

// Builds the members of `spec` for the main experiment `main` loaded from args. Throws ConfigError
// "<main file>: <member table> \"<name>\": ..." for a member that fails to load, has another number
// of joints, or whose controller tables differ from the main config's (naming the first key).
Ensemble load_ensemble(const Experiment& main, const EnsembleSpec& spec, const ExperimentArgs& args);

// What decides the ensemble's costs, for a study's settings fingerprint: the aggregate and each
// member's name and config as loaded ({"aggregate", "members": [{"name", "config"}]}).
nlohmann::json ensemble_settings(const Ensemble& e);

}  // namespace armtune::cli
