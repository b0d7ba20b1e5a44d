// [study] and [sweep_weights] readers (method.md §8.4, §8.5). See study_config.hpp.
#include "armtune/analysis/readers/study_reader.hpp"

#include <algorithm>
#include <filesystem>
#include <limits>
#include <stdexcept>

#include "armtune/config/fields.hpp"
#include "armtune/config/overrides.hpp"
#include "armtune/optimisers/optimizer.hpp"
#include "armtune/toolkit/laws.hpp"

namespace armtune {
namespace {

const std::vector<std::pair<std::string, std::string>> kWeightAliases = {
    {"w_ss", "w_ss"}, {"w_tv", "w_tv"}, {"w_os", "w_os"}, {"w_ts", "w_ts"},
    {"w1", "w_ss"},   {"w2", "w_tv"},   {"w3", "w_os"},   {"w4", "w_ts"}};

// "what: " when `what` is given, so the config readers can let ConfigNode::fail name the key.
std::string prefix(const std::string& what) { return what.empty() ? std::string() : what + ": "; }

std::vector<std::string> weight_names() {
  std::vector<std::string> names;
  for (const auto& alias : kWeightAliases) names.push_back(alias.first);
  return names;
}

constexpr long kMaxRuns = 100000;

const FieldTable<StudyConfig>& study_fields() {
  using S = StudyConfig;
  static const FieldTable<S> table(
      "study", {names_field("optimizers", &S::optimizers, optimizer_names(), "optimisers compared, each K times"),
                integer_field("runs", &S::runs, 1, kMaxRuns, "K, seeded runs per optimiser"),
                integer_field("seed_base", &S::seed_base, 0, std::numeric_limits<long>::max(),
                              "run r uses splitmix64(seed_base XOR splitmix64(r)); absent: the config's seed")
                    .optional()});
  return table;
}

const FieldTable<SweepWeightsConfig>& sweep_weights_fields() {
  using W = SweepWeightsConfig;
  static const FieldTable<W> table(
      "sweep_weights",
      {names_field("weights", &W::weights, weight_names(), "cost weights raised and lowered (w1..w4 accepted)",
                   canonical_weight_name),
       number_field("perturb", &W::perturb, Range::open(0.0, 1.0), "relative change: w -> w (1 +- perturb)"),
       choice_field("optimizer", &W::optimizer, optimizer_names(), "the optimiser that re-tunes each case"),
       integer_field("runs", &W::runs, 1, kMaxRuns, "seeded runs per case"),
       integer_field("seed_base", &W::seed_base, 0, std::numeric_limits<long>::max(), "as study.seed_base")
           .optional()});
  return table;
}

const FieldTable<BenchmarkConfig>& benchmark_fields() {
  using B = BenchmarkConfig;
  static const FieldTable<B> table(
      "benchmark",
      {names_field("laws", &B::laws, law_names(), "laws compared, each K times at the same budget"),
       integer_field("runs", &B::runs, 1, kMaxRuns, "K, seeded tuning runs per law"),
       integer_field("seed_base", &B::seed_base, 0, std::numeric_limits<long>::max(),
                     "run r uses splitmix64(seed_base XOR splitmix64(r)), for every law; absent: the config's seed")
           .optional(),
       choice_field("optimizer", &B::optimizer, optimizer_names(),
                    "the optimiser of every run; absent: tuning.optimizer")
           .optional()});
  return table;
}

bool valid_scenario_name(const std::string& s) {
  if (s.empty() || s == kTrainingScenario) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' || c == '-')) return false;
  return true;
}

ValidationScenario read_validation(const ConfigNode& e) {
  ValidationScenario v;
  v.name = e.string("name");
  if (!valid_scenario_name(v.name))
    e.fail("name", "= \"" + v.name + "\": must be letters a-z, digits, '_' or '-', and not \"training\"");
  if (e.has("config")) {
    std::filesystem::path p(e.string("config"));
    if (p.is_relative()) p = std::filesystem::path(e.file()).parent_path() / p;
    v.config = p.lexically_normal().string();
    if (!std::filesystem::exists(v.config)) e.fail("config", "= \"" + v.config + "\": no such file");
  }
  if (e.has("set")) {
    v.set = e.strings("set");
    for (const std::string& a : v.set) {
      try {
        parse_assignment(a);
      } catch (const ConfigError& ex) {
        e.fail("set", ex.what());
      }
    }
  }
  if (v.config.empty() && v.set.empty())
    e.fail("name", "= \"" + v.name + "\": a validation scenario needs `config`, `set` or both");
  return v;
}

}  // namespace

void validate_law_list(const std::vector<std::string>& names, const std::string& what) {
  if (names.empty()) throw std::invalid_argument(prefix(what) + "needs at least one law");
  for (std::size_t i = 0; i < names.size(); ++i) {
    Law law = Law::rbf_iitsmc;
    if (!string_to_law(names[i], &law))
      throw std::invalid_argument(prefix(what) + "unknown law '" + names[i] + "': must be one of " + join(law_names()));
    if (std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) !=
        names.begin() + static_cast<long>(i))
      throw std::invalid_argument(prefix(what) + "law '" + names[i] + "' named twice");
  }
}

std::string canonical_weight_name(const std::string& name) {
  for (const auto& [alias, canonical] : kWeightAliases)
    if (alias == name) return canonical;
  throw std::invalid_argument("unknown cost weight '" + name +
                              "': must be one of w_ss (w1), w_tv (w2), w_os (w3), w_ts (w4)");
}

void validate_optimizer_list(const std::vector<std::string>& names, const std::string& what) {
  if (names.empty()) throw std::invalid_argument(prefix(what) + "needs at least one optimiser");
  const std::vector<std::string> known = optimizer_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(known.begin(), known.end(), names[i]) == known.end())
      throw std::invalid_argument(prefix(what) + "unknown optimiser '" + names[i] + "': must be one of " + join(known));
    if (std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) !=
        names.begin() + static_cast<long>(i))
      throw std::invalid_argument(prefix(what) + "optimiser '" + names[i] + "' named twice");
  }
}

std::vector<std::string> canonical_weight_list(const std::vector<std::string>& names, const std::string& what) {
  std::vector<std::string> out;
  for (const std::string& n : names) {
    std::string c;
    try {
      c = canonical_weight_name(n);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(prefix(what) + e.what());
    }
    if (std::find(out.begin(), out.end(), c) != out.end())
      throw std::invalid_argument(prefix(what) + "weight '" + c + "' named twice");
    out.push_back(c);
  }
  return out;
}

StudyConfig read_study(const ConfigNode& node, std::uint64_t default_seed) {
  StudyConfig s;
  s.seed_base = default_seed;
  study_fields().read(node, s);
  return s;
}

SweepWeightsConfig read_sweep_weights(const ConfigNode& node, std::uint64_t default_seed) {
  SweepWeightsConfig s;
  s.seed_base = default_seed;
  sweep_weights_fields().read(node, s);
  return s;
}

BenchmarkConfig read_benchmark(const ConfigNode& node, std::uint64_t default_seed) {
  BenchmarkConfig b;
  b.seed_base = default_seed;
  benchmark_fields().read(node, b);
  try {
    validate_law_list(b.laws, "");
  } catch (const std::invalid_argument& e) {
    node.fail("laws", e.what());
  }
  const std::vector<ConfigNode> entries = node.table_array("validation");
  for (const ConfigNode& e : entries) {
    b.validation.push_back(read_validation(e));
    for (std::size_t k = 0; k + 1 < b.validation.size(); ++k)
      if (b.validation[k].name == b.validation.back().name)
        e.fail("name", "= \"" + b.validation.back().name + "\": named twice");
  }
  return b;
}

}  // namespace armtune
