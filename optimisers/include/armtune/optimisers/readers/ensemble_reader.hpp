// Reader of [tuning.ensemble] (method.md §6.6): the members of a robust-tuning cost and how their
// J combine. Each member is an experiment: the main config, or another experiment file, with
// `set` overrides in the syntax of --set. Building the members' experiments needs the command
// line (its --set and --plant apply to every member first), so it is the CLI's (cli/ensemble.cpp).
#pragma once

#include <string>
#include <vector>

#include "armtune/config/node.hpp"
#include "armtune/toolkit/tuning_cost.hpp"

namespace armtune {

struct EnsembleMemberSpec {
  std::string name;               // unique within the ensemble, for records and messages
  std::string where;              // its table, e.g. "tuning.ensemble.member[1]", for messages
  std::string config;             // `config` as written (empty: the main config); resolve with where + ".config"
  std::vector<std::string> sets;  // "dotted.key=value", applied after the command line's overrides
};

struct EnsembleSpec {
  EnsembleAggregate aggregate = EnsembleAggregate::mean;
  std::vector<EnsembleMemberSpec> members;  // >= 1
};

// Reads the [tuning.ensemble] table `node`: aggregate = "mean" | "max" (required) and one or more
// [[tuning.ensemble.member]] {name (required), config (optional), set (optional array of
// "key=value")}. A member's `set` may not touch the sections that describe the tuning problem or
// another command ([tuning], [study], [sweep_weights], [sweep_boundary], [benchmark]): the tuned
// law, its space and the optimiser are the main config's. Throws ConfigError naming the key.
EnsembleSpec read_ensemble(const ConfigNode& node);

}  // namespace armtune
