#include <iostream>

#include "armtune/config/config.hpp"
#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/laws.hpp"
#include "armtune/version.hpp"
#include "commands.hpp"

namespace armtune::cli {
void add_set_option(CLI::App* sub, std::vector<std::string>& sets) {
  sub->add_option("--set", sets,
                  "Override a config value by its dotted path, e.g. --set scenario.horizon=4 "
                  "(repeatable; validated like the file)")
      ->type_name("KEY=VALUE");
}

void add_plant_option(CLI::App* sub, std::string& plant) {
  sub->add_option("--plant", plant, "Plant: " + join(plant_kind_names(), " | ") + " (default: the config's plant.kind)")
      ->check(CLI::IsMember(plant_kind_names()));
}

void add_law_option(CLI::App* sub, std::string& law) {
  sub->add_option("--law", law,
                  "Law to tune: " + join(law_names(), " | ") + " (default: tuning.law; its [[tuning.space.<law>]])");
}

void add_experiment_options(CLI::App* sub, ExperimentArgs& a, bool with_controller) {
  sub->add_option("--config", a.config, "Experiment config (TOML), e.g. configs/default.toml")->required();
  add_plant_option(sub, a.plant);
  if (with_controller) {
    sub->add_option("--controller", a.controller,
                    "Control law: computed-torque | itsmc | st-itsmc | rbf-iitsmc (default: the config's)");
    sub->add_option("--params", a.params, "TOML of parameter values for the law (as `armtune tune` writes)");
  }
  add_set_option(sub, a.sets);
}
}  // namespace armtune::cli

int main(int argc, char** argv) {
  using namespace armtune::cli;
  CLI::App app{"armtune: simulate, tune and analyse sliding-mode controllers of robot arms"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("armtune ") + armtune::kVersion);
  Registry reg{&app, {}};
  register_dynamics(reg);
  register_export_mjcf(reg);
  register_simulate(reg);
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
