#include <iostream>
#include <limits>

#include "armtune/analysis/study_config.hpp"
#include "armtune/config/config.hpp"
#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/tuning_config.hpp"
#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/laws.hpp"
#include "armtune/toolkit/parallel.hpp"
#include "armtune/version.hpp"
#include "commands.hpp"
#include "flag_values.hpp"

namespace armtune::cli {
void add_set_option(CLI::App* sub, std::vector<std::string>& sets) {
  sub->add_option("--set", sets,
                  "Override a config value by its dotted path, e.g. --set scenario.horizon=4 "
                  "(repeatable; validated like the file)")
      ->type_name("KEY=VALUE");
}

void add_run_set_flags(CLI::App* sub, std::size_t& runs, std::size_t& budget, long& seed_base, long& threads,
                       const std::string& runs_help, const std::string& table) {
  add_integer_flag(sub, "--runs", runs, 1, kMaxStudyRuns, runs_help);
  add_integer_flag(sub, "--budget", budget, 1, kMaxEvaluations,
                   "Evaluations per run (default: tuning.budget; replaces the iteration cap)");
  add_integer_flag(sub, "--seed-base", seed_base, 0, std::numeric_limits<long>::max(),
                   "Seed base S (default: " + table + ".seed_base, else the config's seed)");
  add_integer_flag(sub, "--threads", threads, 0, static_cast<long>(kMaxThreads),
                   "Evaluation threads per run (default: tuning.threads; 0 = every core)");
}

void add_plant_option(CLI::App* sub, std::string& plant) {
  add_choice_flag(sub, "--plant", plant, plant_kind_names(),
                  "Plant: " + join(plant_kind_names(), " | ") + " (default: the config's plant.kind)");
}

void add_lanes_option(CLI::App* sub, long& lanes) {
  add_integer_flag(sub, "--lanes", lanes, 0, kMaxLanes,
                   "SIMD lanes per thread: 1 = scalar path, 0 = one vector of the widest target this CPU runs "
                   "(default: tuning.lanes; docs/lanes.md)");
}

void add_force_option(CLI::App* sub, bool& force) {
  sub->add_flag("--force", force, "Replace the results of another run or command in --out");
}

void add_law_option(CLI::App* sub, std::string& law) {
  add_choice_flag(sub, "--law", law, law_names(),
                  "Law to tune: " + join(law_names(), " | ") + " (default: tuning.law; its [[tuning.space.<law>]])");
}

void add_experiment_options(CLI::App* sub, ExperimentArgs& a, bool with_controller) {
  sub->add_option("--config", a.config, "Experiment config (TOML), e.g. configs/default.toml")->required();
  add_plant_option(sub, a.plant);
  if (with_controller) {
    add_choice_flag(sub, "--controller", a.controller, law_names(),
                    "Control law: " + join(law_names(), " | ") + " (default: the config's)");
    sub->add_option("--params", a.params, "TOML of parameter values for the law (as `armtune tune` writes)");
  }
  add_set_option(sub, a.sets);
}
}  // namespace armtune::cli

int main(int argc, char** argv) {
  using namespace armtune::cli;
  CLI::App app{"armtune: simulate, tune and analyse sliding-mode controllers of robot arms"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("armtune ") + armtune::kVersion + " (" + armtune::git_revision() + ")");
  // a bad option is one line like a bad config value (the house rule), without CLI11's help hint
  app.failure_message([](const CLI::App*, const CLI::Error& e) { return std::string("armtune: ") + e.what() + "\n"; });
  Registry reg{&app, {}};
  register_dynamics(reg);
  register_export_mjcf(reg);
  register_simulate(reg);
  register_evaluate(reg);
  register_compare(reg);
  register_tune(reg);
  register_verify_bounds(reg);
  register_sweep_boundary(reg);
  register_study(reg);
  register_sweep_weights(reg);
  register_benchmark(reg);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const armtune::ConfigError& e) {  // a flag's value (flag_values.hpp)
    std::cerr << "armtune: " << e.what() << "\n";
    return 2;
  }
  try {
    for (auto& [sub, action] : reg.actions)
      if (sub->parsed()) return action();
  } catch (const armtune::ConfigError& e) {
    std::cerr << "armtune: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "armtune: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "armtune: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
