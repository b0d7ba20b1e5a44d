// [study] and [sweep_weights] readers (SPEC §8). See study_config.hpp.
#include "armtune/analysis/readers/study_reader.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "armtune/optimisers/optimizer.hpp"

namespace armtune {
namespace {

const std::vector<std::pair<std::string, std::string>> kWeightAliases = {
    {"w_ss", "w_ss"}, {"w_tv", "w_tv"}, {"w_os", "w_os"}, {"w_ts", "w_ts"},
    {"w1", "w_ss"},   {"w2", "w_tv"},   {"w3", "w_os"},   {"w4", "w_ts"}};

// "what: " when `what` is given, so the config readers can let ConfigNode::fail name the key.
std::string prefix(const std::string& what) { return what.empty() ? std::string() : what + ": "; }

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A list of strings at `key` of `node`: a TOML array of strings or one comma-separated string.
// ConfigNode reads numbers and single strings only, so the array is taken from the document's
// JSON form at the node's path; the key is marked as read.
std::vector<std::string> string_list(const ConfigNode& node, const ConfigDoc& doc, const std::string& key) {
  node.mark_used(key);
  nlohmann::json j = nlohmann::json::parse(doc.to_json());
  std::string path = node.path();
  for (std::size_t start = 0; !path.empty() && start <= path.size();) {
    const std::size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    j = j.at(part);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  const nlohmann::json& v = j.at(key);
  if (v.is_string()) return split_list(v.get<std::string>());
  if (!v.is_array()) node.fail(key, "must be an array of strings or a comma-separated string");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) node.fail(key, "element " + std::to_string(i) + " must be a string");
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

std::uint64_t read_seed(const ConfigNode& node, std::uint64_t fallback) {
  if (!node.has("seed_base")) return fallback;
  return static_cast<std::uint64_t>(node.integer("seed_base", 0, std::numeric_limits<long>::max()));
}

}  // namespace

std::string canonical_weight_name(const std::string& name) {
  for (const auto& [alias, canonical] : kWeightAliases)
    if (alias == name) return canonical;
  throw std::invalid_argument("unknown cost weight '" + name +
                              "': must be one of w_ss (w1), w_tv (w2), w_os (w3), w_ts (w4)");
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t comma = text.find(',', start);
    if (comma == std::string::npos) comma = text.size();
    std::string item = text.substr(start, comma - start);
    const std::size_t a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    if (a != std::string::npos) out.push_back(item.substr(a, b - a + 1));
    start = comma + 1;
  }
  return out;
}

void validate_optimizer_list(const std::vector<std::string>& names, const std::string& what) {
  if (names.empty()) throw std::invalid_argument(prefix(what) + "needs at least one optimiser");
  const std::vector<std::string> known = optimizer_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (std::find(known.begin(), known.end(), names[i]) == known.end())
      throw std::invalid_argument(prefix(what) + "unknown optimiser '" + names[i] + "': must be one of " + join(known));
    if (std::find(names.begin(), names.begin() + static_cast<long>(i), names[i]) != names.begin() + static_cast<long>(i))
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

StudyConfig read_study(const ConfigNode& node, const ConfigDoc& doc, std::uint64_t default_seed) {
  StudyConfig s;
  if (node.has("optimizers")) {
    s.optimizers = string_list(node, doc, "optimizers");
    try {
      validate_optimizer_list(s.optimizers, "");
    } catch (const std::invalid_argument& e) {
      node.fail("optimizers", e.what());
    }
  }
  s.runs = static_cast<std::size_t>(node.integer_or("runs", static_cast<long>(s.runs), 1, 100000));
  s.seed_base = read_seed(node, default_seed);
  return s;
}

SweepWeightsConfig read_sweep_weights(const ConfigNode& node, const ConfigDoc& doc, std::uint64_t default_seed) {
  SweepWeightsConfig s;
  if (node.has("weights")) {
    try {
      s.weights = canonical_weight_list(string_list(node, doc, "weights"), "");
    } catch (const std::invalid_argument& e) {
      node.fail("weights", e.what());
    }
  }
  s.perturb = node.number_or("perturb", s.perturb, Range::open(0.0, 1.0));
  s.optimizer = node.string_or("optimizer", s.optimizer, optimizer_names());
  s.runs = static_cast<std::size_t>(node.integer_or("runs", static_cast<long>(s.runs), 1, 100000));
  s.seed_base = read_seed(node, default_seed);
  return s;
}

}  // namespace armtune
