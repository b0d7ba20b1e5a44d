#include "ensemble.hpp"

#include <nlohmann/json.hpp>

#include "armtune/config/document.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"

namespace armtune::cli {

namespace {

// Sections of a member's document that belong to the main config's problem or to other commands:
// read there, ignored here (a member's own copy, e.g. inherited through `base`, is not used).
const char* const kOtherSections[] = {"tuning", "study", "sweep_weights", "sweep_boundary", "benchmark"};

// The first key (dotted) where the controller tables of two configs differ, or "" when equal.
std::string first_controller_difference(const ConfigDoc& main, const ConfigDoc& member) {
  const nlohmann::json a = nlohmann::json::parse(main.to_json()), b = nlohmann::json::parse(member.to_json());
  for (const char* key : {"controller", "controllers"}) {
    const nlohmann::json x = a.value(key, nlohmann::json()), y = b.value(key, nlohmann::json());
    if (x == y) continue;
    const nlohmann::json patch = nlohmann::json::diff(x, y);
    std::string path = patch.empty() ? std::string() : patch.front().value("path", std::string());
    for (char& c : path)
      if (c == '/') c = '.';
    return key + path;
  }
  return "";
}

Experiment load_member(const Experiment& main, const EnsembleMemberSpec& m, const ExperimentArgs& args) {
  LoadOptions lo;
  lo.overrides = args.sets;
  // --plant is an override of every member like --set, so a member's own `set` still wins
  if (!args.plant.empty()) lo.overrides.push_back("plant.kind=\"" + args.plant + "\"");
  lo.overrides.insert(lo.overrides.end(), m.sets.begin(), m.sets.end());
  lo.controller = args.controller;
  lo.params_file = args.params;
  lo.check_unknown = false;
  const std::string path = m.config.empty() ? main.config_path : main.doc->resolve_key(m.where + ".config");
  Experiment x = load_experiment(path, lo);
  for (const char* s : kOtherSections) x.doc->mark_subtree(s);
  x.doc->check_unknown();
  return x;
}

}  // namespace

std::vector<const Experiment*> Ensemble::experiments(const Experiment& main) const {
  if (!configured()) return {&main};
  std::vector<const Experiment*> out;
  for (const auto& m : members) out.push_back(m.get());
  return out;
}

const Experiment& Ensemble::member(std::size_t k, const Experiment& main) const {
  return configured() ? *members.at(k) : main;
}

nlohmann::json ensemble_settings(const Ensemble& e) {
  nlohmann::json members = nlohmann::json::array();
  for (std::size_t k = 0; k < e.members.size(); ++k)
    members.push_back({{"name", e.names[k]}, {"config", nlohmann::json::parse(e.members[k]->doc->to_json())}});
  return {{"aggregate", aggregate_to_string(e.aggregate)}, {"members", members}};
}

Ensemble load_ensemble(const Experiment& main, const EnsembleSpec& spec, const ExperimentArgs& args) {
  Ensemble e;
  e.aggregate = spec.aggregate;
  for (const EnsembleMemberSpec& m : spec.members) {
    const std::string who = main.doc->file() + ": " + m.where + " \"" + m.name + "\": ";
    std::unique_ptr<Experiment> x;
    try {
      x = std::make_unique<Experiment>(load_member(main, m, args));
    } catch (const ConfigError& err) {
      throw ConfigError(who + err.what());
    }
    if (x->nominal.dof() != main.nominal.dof())
      throw ConfigError(who + "its arm has " + std::to_string(x->nominal.dof()) + " joints, the main config's " +
                        std::to_string(main.nominal.dof()));
    const std::string diff = first_controller_difference(*main.doc, *x->doc);
    if (!diff.empty())
      throw ConfigError(who + diff +
                        " differs from the main config's (every member runs the tuned law with the main config's "
                        "controller tables)");
    e.names.push_back(m.name);
    e.members.push_back(std::move(x));
  }
  return e;
}

}  // namespace armtune::cli
