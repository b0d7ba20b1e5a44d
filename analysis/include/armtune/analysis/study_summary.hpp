// The tables of the optimiser study and of the cost-weight sweep (method.md §8.4–§8.5): per-optimiser
// summaries of the best costs with rank tests against a reference optimiser (the paper's
// Table 4), per-case MAE / chattering of re-tuned parameters (Table 5), the median-and-IQR
// bands of convergence curves (Fig. 14), and the seeds of the runs.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "armtune/analysis/statistics.hpp"

namespace armtune {

// --- Seeds -------------------------------------------------------------------------------------
// SplitMix64 finaliser of x + 0x9e3779b97f4a7c15 (Steele, Lea & Flood 2014): the first output of
// a SplitMix64 generator seeded with x (splitmix64(0) = 0xe220a8397b1dcdaf).
std::uint64_t splitmix64(std::uint64_t x);
// Seed of run r (1-based) of a study: splitmix64(seed_base XOR splitmix64(r)). It depends on
// (seed_base, r) only — not on the optimiser, the case or the thread count — so every optimiser
// sees the same seeds (common random numbers) and a study can grow by more runs.
std::uint64_t study_run_seed(std::uint64_t seed_base, std::size_t run);

// --- Optimiser study ---------------------------------------------------------------------------
inline constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();

// Table cells of the study and benchmark tables: CSV "%.10g" ("" for NaN); markdown `fmt` ("–"
// for NaN or ±inf, e.g. a ratio to a zero spread).
std::string csv_cell(double v);
std::string md_cell(double v, const char* fmt = "%.4g");

// One finished run of an optimiser.
struct StudyRun {
  double best_cost = kMissing;     // best J found (finite)
  double mae1 = kMissing;          // joint-1 steady-state MAE of the best θ re-simulated, rad (NaN: none)
  double evaluations = 0.0;        // cost evaluations made
};
struct StudySample {
  std::string optimizer;
  std::vector<StudyRun> runs;  // >= 1
};

struct StudyRow {
  std::string optimizer;
  Summary cost;                    // of the runs' best costs
  double mae1_mean = kMissing;     // over the runs with a finite mae1; NaN if none
  double mae1_std = kMissing;      // sample std (n − 1); NaN if fewer than 2
  double evaluations_mean = 0.0;
  // Against the reference optimiser's best costs (absent for the reference itself or when the
  // reference is not in the study): Mann–Whitney U two-sided p (method "exact" without ties and
  // with both samples <= 50, else "normal" with tie and continuity corrections), and
  // A12 = P(this cost > reference cost) + ½ P(=): > 0.5 means this optimiser tends to end WORSE
  // (higher cost) than the reference.
  bool compared = false;
  double p_value = kMissing;
  std::string p_method;
  double a12 = kMissing;
};

// One row per sample, in order. Throws std::invalid_argument for an empty sample or a
// non-finite best cost.
std::vector<StudyRow> summarize_study(const std::vector<StudySample>& samples, const std::string& reference = "aspso");

// summary.csv: optimizer,runs,best,median,mean,std,q1,q3,iqr,worst,mae1_mean,mae1_std,
// evaluations_mean,p_value,p_method,a12 — numbers with 10 significant digits, NaN and the fields
// of an uncompared row empty. Deterministic: the same rows give the same bytes. No timing field:
// a resumed study (or one spread over shards or MPI ranks) gives the same bytes as one
// uninterrupted process; each run's wall time stays in its record.json.
std::string study_summary_csv(const std::vector<StudyRow>& rows);
// summary.md: `context` (free text, e.g. config and budget) then the full table, a Table-4-like
// table (mean ± std, best, Joint-1 MAE) and the reference's cost relative to each optimiser,
// with what p and A12 mean.
std::string study_summary_markdown(const std::vector<StudyRow>& rows, const std::string& reference,
                                   const std::string& context);

// --- Convergence bands -------------------------------------------------------------------------
// A best-so-far curve: y at ascending x (iteration or evaluations), read as a step function
// (y holds from its x until the next one, and after the last).
struct StepCurve {
  std::vector<double> x, y;
};
struct Band {
  std::vector<double> x, median, q1, q3;  // type-7 quantiles across curves at each x
};
// The grid is the sorted union of the curves' x from the largest first x on (where every curve
// is defined); at each grid point each curve contributes its last y with x_k <= the point.
// Throws std::invalid_argument for no curves, an empty or non-ascending curve, or size mismatch.
Band step_curve_band(const std::vector<StepCurve>& curves);

// --- Cost-weight sweep -------------------------------------------------------------------------
// Weights in the order w_ss, w_tv, w_os, w_ts (the paper's w1..w4).
using WeightVector = std::array<double, 4>;
inline const std::array<const char*, 4> kWeightNames = {"w_ss", "w_tv", "w_os", "w_ts"};

struct WeightRun {
  double best_cost = kMissing;
  std::vector<double> mae_ss;      // per joint, rad (re-simulated best θ)
  std::vector<double> chatter_pp;  // per joint, N·m
};
struct WeightCase {
  std::string name;    // "baseline", "w_ss_up", "w_ss_down", …
  std::string weight;  // the weight changed ("" for the baseline)
  double factor = 1.0; // 1, 1 + perturb or 1 − perturb
  WeightVector weights{};
  std::vector<WeightRun> runs;  // >= 1, all with the same joint count
};
struct WeightRow {
  std::string name, weight;
  double factor = 1.0;
  WeightVector weights{};
  std::size_t runs = 0;
  double best_cost_mean = kMissing;
  double mae1_mean = kMissing, mae1_std = kMissing;        // joint 1, rad
  double chatter_max_mean = kMissing, chatter_max_std = kMissing;  // max over joints, N·m
  std::vector<double> mae_mean, chatter_mean;              // per joint, means over runs
};
// Means (and sample stds, NaN for one run) over each case's runs. Throws std::invalid_argument
// for a case without runs or with inconsistent joint counts.
std::vector<WeightRow> summarize_weight_sweep(const std::vector<WeightCase>& cases);
// weights.csv: case,weight,factor,w_ss,w_tv,w_os,w_ts,runs,best_J_mean,mae1_mean,mae1_std,
// chatter_max_mean,chatter_max_std,mae_j1..mae_jn,chatter_j1..chatter_jn.
std::string weight_sweep_csv(const std::vector<WeightRow>& rows);
// weights.md: a Table-5-like table with the change of each case relative to the first row
// (the baseline), after `context`.
std::string weight_sweep_markdown(const std::vector<WeightRow>& rows, const std::string& context);

}  // namespace armtune
