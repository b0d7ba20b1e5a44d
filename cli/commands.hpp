// The armtune command line: one file per command, each registering its sub-command here.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "armtune/config/config.hpp"

namespace armtune::cli {

// A sub-command's action returns the process exit code (0 ok; 2 bad input; others per command).
using Action = std::function<int()>;

// Each register_* adds one sub-command to `app` and stores its action in `actions` under the
// sub-command's name.
struct Registry {
  CLI::App* app;
  std::vector<std::pair<CLI::App*, Action>> actions;
  void add(CLI::App* sub, Action a) { actions.emplace_back(sub, std::move(a)); }
};

void register_dynamics(Registry& r);
void register_export_mjcf(Registry& r);
void register_simulate(Registry& r);
void register_evaluate(Registry& r);
void register_compare(Registry& r);
void register_tune(Registry& r);
void register_verify_bounds(Registry& r);
void register_sweep_boundary(Registry& r);
void register_study(Registry& r);
void register_sweep_weights(Registry& r);
void register_benchmark(Registry& r);

// Options every experiment command shares.
struct ExperimentArgs {
  std::string config;
  std::string controller;
  std::string plant;
  std::string params;
  std::string law;  // --law: the tuned law (tuning.law, and the controller unless --controller)
  std::vector<std::string> sets;
};
// Adds --config (required), --plant, --set and, when `with_controller`, --controller and
// --params.
void add_experiment_options(CLI::App* sub, ExperimentArgs& a, bool with_controller);

// Adds `--plant analytic|ode` (the plant kinds of plants/plant.hpp), stored in `plant`.
void add_plant_option(CLI::App* sub, std::string& plant);

// Adds `--lanes N`, an integer in [0, kMaxLanes] (-1 when absent: keep tuning.lanes).
void add_lanes_option(CLI::App* sub, long& lanes);

// Adds `--force`: replace the results of another run or command in --out (output_folder.hpp).
void add_force_option(CLI::App* sub, bool& force);

// Adds `--law <name>` (the law whose [[tuning.space.<law>]] is tuned), stored in `law`; the
// name is checked when the config is loaded (one line, exit 2).
void add_law_option(CLI::App* sub, std::string& law);

// Adds --runs, --budget, --seed-base and --threads of a command that runs K seeded tuning runs
// (study, sweep-weights, benchmark); `table`: its config table, named in the help.
void add_run_set_flags(CLI::App* sub, std::size_t& runs, std::size_t& budget, long& seed_base, long& threads,
                       const std::string& runs_help, const std::string& table);

// Adds the common `--set key=value` option (repeatable) to a sub-command.
void add_set_option(CLI::App* sub, std::vector<std::string>& sets);

}  // namespace armtune::cli
