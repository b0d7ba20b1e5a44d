#include "load.hpp"

#include "armtune/analysis/readers/study_reader.hpp"
#include "armtune/config/document.hpp"
#include "armtune/config/format.hpp"
#include "armtune/optimisers/readers/ensemble_reader.hpp"
#include "armtune/optimisers/readers/tuning_reader.hpp"
#include "limits.hpp"

namespace armtune::cli {

Loaded load_config(const ExperimentArgs& args) {
  LoadOptions lo;
  lo.overrides = args.sets;
  lo.controller = args.controller;
  if (!args.law.empty()) {
    // --law is tuning.law (and the controller simulated, unless --controller says otherwise), as
    // overrides of the document so the recorded config is the one that ran.
    Law law = Law::rbf_iitsmc;
    if (!string_to_law(args.law, &law))
      throw ConfigError("--law " + args.law + ": must be one of " + join(law_names()));
    lo.overrides.push_back("tuning.law=\"" + args.law + "\"");
    if (lo.controller.empty()) lo.controller = args.law;
  }
  lo.plant = args.plant;
  lo.params_file = args.params;
  lo.check_unknown = false;
  Loaded l{load_experiment(args.config, lo), std::nullopt, std::nullopt, std::nullopt, std::nullopt, std::nullopt, {}};
  ConfigNode root = l.x.doc->root();
  if (root.has("tuning")) {
    l.tuning = read_tuning(root.child("tuning"), l.x.nominal.dof());
    if (!l.x.controllers.count(l.tuning->law))
      root.child("tuning").fail("law", std::string("needs a [controllers.") + law_to_string(l.tuning->law) + "] table");
    if (auto e = root.child("tuning").child_optional("ensemble"))
      l.ensemble = load_ensemble(l.x, read_ensemble(*e), args);
  }
  if (root.has("study")) l.study = read_study(root.child("study"), l.x.seed);
  if (root.has("sweep_weights")) l.sweep_weights = read_sweep_weights(root.child("sweep_weights"), l.x.seed);
  if (root.has("sweep_boundary")) l.sweep_boundary = read_sweep_boundary(root.child("sweep_boundary"));
  if (root.has("benchmark")) l.benchmark = read_benchmark(root.child("benchmark"), l.x.seed);
  l.x.doc->check_unknown();
  // Resource caps before any work: one recorded run (every command makes at least one: the
  // time series, a tuned θ's metrics, a sweep point) and the configured thread counts.
  check_recorded_runs(l.x, 1);
  if (l.tuning) check_threads(l.x, static_cast<long>(l.tuning->threads), "tuning.threads");
  if (l.sweep_boundary) check_threads(l.x, l.sweep_boundary->sweep.threads, "sweep_boundary.threads");
  return l;
}

}  // namespace armtune::cli
