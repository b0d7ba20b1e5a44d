#include "load.hpp"

#include "armtune/analysis/readers/study_reader.hpp"
#include "armtune/config/document.hpp"
#include "armtune/optimisers/readers/tuning_reader.hpp"

namespace armtune::cli {

Loaded load_config(const ExperimentArgs& args) {
  LoadOptions lo;
  lo.overrides = args.sets;
  lo.controller = args.controller;
  lo.plant = args.plant;
  lo.params_file = args.params;
  lo.check_unknown = false;
  Loaded l{load_experiment(args.config, lo), std::nullopt, std::nullopt, std::nullopt, std::nullopt};
  ConfigNode root = l.x.doc->root();
  if (root.has("tuning")) {
    l.tuning = read_tuning(root.child("tuning"), l.x.nominal.dof());
    if (!l.x.controllers.count(l.tuning->law))
      root.child("tuning").fail("law", std::string("needs a [controllers.") + law_to_string(l.tuning->law) + "] table");
  }
  if (root.has("study")) l.study = read_study(root.child("study"), l.x.seed);
  if (root.has("sweep_weights")) l.sweep_weights = read_sweep_weights(root.child("sweep_weights"), l.x.seed);
  if (root.has("sweep_boundary")) l.sweep_boundary = read_sweep_boundary(root.child("sweep_boundary"));
  l.x.doc->check_unknown();
  return l;
}

}  // namespace armtune::cli
