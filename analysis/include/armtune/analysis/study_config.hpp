// The [study] and [sweep_weights] tables of an experiment config (SPEC §8 "Optimiser study",
// "Cost-weight sensitivity"): which optimisers, how many seeded runs, the seed base, and which
// cost weights are perturbed by how much. Every value validated on load like the rest of the
// config (a bad value names the file, the key and what is allowed).
#pragma once

#include <cstdint>
#include <string>
#include <vector>


namespace armtune {

// [study]: K independent runs per optimiser at one budget ([tuning].budget).
struct StudyConfig {
  std::vector<std::string> optimizers = {"aspso", "pso"};  // names of optimizer_names(), no repeats
  std::size_t runs = 30;        // K >= 1 (SPEC §8 default 30)
  std::uint64_t seed_base = 0;  // run r uses study_run_seed(seed_base, r) (study_summary.hpp)
};

// [sweep_weights]: the baseline weights, and each named weight raised and lowered by `perturb`.
struct SweepWeightsConfig {
  std::vector<std::string> weights = {"w_ss", "w_tv"};  // canonical names (canonical_weight_name)
  double perturb = 0.2;               // relative change, in (0, 1): w -> w (1 ± perturb)
  std::string optimizer = "aspso";    // the optimiser that re-tunes each case
  std::size_t runs = 1;               // seeded runs per case, >= 1
  std::uint64_t seed_base = 0;        // as StudyConfig::seed_base
};

// The cost weights by their config names w_ss, w_tv, w_os, w_ts; the paper's w1..w4 are accepted
// as the same four (w1 = w_ss, w2 = w_tv, w3 = w_os, w4 = w_ts). Returns the config name, or
// throws std::invalid_argument listing the accepted names.
std::string canonical_weight_name(const std::string& name);


// Splits "a, b,c" at commas, trimming blanks; empty items dropped.
std::vector<std::string> split_list(const std::string& text);
// Checks a list of optimiser names (known, no repeats, not empty); `what` names the source in
// the message (e.g. "--optimizers"; empty: no prefix). Throws std::invalid_argument.
void validate_optimizer_list(const std::vector<std::string>& names, const std::string& what);
// Canonicalises a list of weight names (no repeats); throws std::invalid_argument naming `what`.
std::vector<std::string> canonical_weight_list(const std::vector<std::string>& names, const std::string& what);

}  // namespace armtune
