#include "armtune/optimisers/readers/ensemble_reader.hpp"

#include <set>

#include "armtune/config/format.hpp"
#include "armtune/config/overrides.hpp"

namespace armtune {

namespace {
// Top-level sections a member may not override: they define the tuned problem, not a scenario.
const char* const kNameChars = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_.";
const char* const kProblemSections[] = {"tuning", "study", "sweep_weights", "sweep_boundary", "benchmark", "base"};

void check_assignment(const ConfigNode& member, std::size_t i, const std::string& text) {
  const std::string key = "set[" + std::to_string(i) + "]";
  Assignment a;
  try {
    a = parse_assignment(text);
  } catch (const ConfigError&) {
    member.fail(key, "= \"" + text + "\": must be \"dotted.key=value\", e.g. \"plant.kind=ode\"");
  }
  for (const char* s : kProblemSections)
    if (a.parts.front() == s)
      member.fail(key, "= \"" + text + "\": a member may not change [" + s +
                           "] (the tuned law, its space and the optimiser are the main config's)");
}
}  // namespace

EnsembleSpec read_ensemble(const ConfigNode& node) {
  EnsembleSpec spec;
  string_to_aggregate(node.string("aggregate", aggregate_names()), &spec.aggregate);
  const std::vector<ConfigNode> members = node.table_array("member");
  if (members.empty())
    node.fail("member", "missing: an ensemble needs at least one [[" + node.key_path("member") + "]]");
  std::set<std::string> names;
  for (const ConfigNode& m : members) {
    EnsembleMemberSpec s;
    s.where = m.path();
    s.name = m.string("name");
    if (s.name.empty() || s.name.find_first_not_of(kNameChars) != std::string::npos)
      m.fail("name", "= \"" + s.name + "\": must be a non-empty word of letters, digits, '-', '_' and '.'");
    if (!names.insert(s.name).second) m.fail("name", "= \"" + s.name + "\": another member has this name");
    s.config = m.string_or("config", "");
    if (m.has("set")) {
      s.sets = m.strings("set");
      for (std::size_t i = 0; i < s.sets.size(); ++i) check_assignment(m, i, s.sets[i]);
    }
    spec.members.push_back(std::move(s));
  }
  return spec;
}

}  // namespace armtune
