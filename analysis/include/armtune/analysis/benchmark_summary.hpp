// The tables of `armtune benchmark` (method.md §8.7): one row per (law, run, scenario) of a tuned
// θ re-simulated on the training and validation scenarios (benchmark.csv), and per law and
// scenario the median and IQR of J and of the mean steady-state MAE, with a Mann–Whitney test and
// the Vargha–Delaney A12 of each law's J against a reference law (summary.csv, summary.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "armtune/analysis/statistics.hpp"
#include "armtune/analysis/study_summary.hpp"

namespace armtune {

// One re-simulation of one run's best θ on one scenario.
struct BenchmarkRow {
  std::string law;
  std::size_t run = 0;  // 1-based
  std::uint64_t seed = 0;
  std::string scenario;               // "training" or a validation scenario's name
  double J = kMissing;                // cost of the run (the penalty when diverged); finite
  double mae_ss_mean = kMissing;      // rad, mean over joints of the steady-state MAE (NaN: no metrics)
  double mae_ss_max = kMissing;       // rad, max over joints
  double chatter_pp_mean = kMissing;  // N·m, mean over joints of the chattering amplitude
  double max_tau_ratio = kMissing;    // max over joints of max |τ| / effort limit (0: no limits)
  std::string status;                 // "ok" | "diverged" | "truncated"
};

// benchmark.csv: law,run,seed,scenario,J,mae_ss_mean,mae_ss_max,chatter_pp_mean,max_tau_ratio,status
// in the rows' order; J with 17 significant digits (it round-trips), the metrics with 10; NaN empty.
std::string benchmark_csv_header();
std::string benchmark_csv_rows(const std::vector<BenchmarkRow>& rows);

// Per law and scenario.
struct BenchmarkSummaryRow {
  std::string law, scenario;
  std::size_t runs = 0, diverged = 0;  // rows, and rows whose status is "diverged"
  Summary J;                           // of the runs' J
  std::size_t mae_runs = 0;            // rows with a finite mae_ss_mean
  double mae_median = kMissing, mae_q1 = kMissing, mae_q3 = kMissing, mae_iqr = kMissing;
  // The law's J against the reference law's J on the same scenario (absent for the reference or
  // when it is not benchmarked): two-sided Mann–Whitney p ("exact" / "normal" as in the optimiser
  // study) and A12 = P(this J > reference J) + ½ P(=) (> 0.5: this law tends to cost MORE).
  bool compared = false;
  double mwu_p = kMissing;
  std::string mwu_method;
  double a12 = kMissing;
};

// One row per (law, scenario), laws in `laws` order and, within a law, scenarios in `scenarios`
// order. Throws std::invalid_argument when a (law, scenario) has no rows or a J is not finite.
std::vector<BenchmarkSummaryRow> summarize_benchmark(const std::vector<BenchmarkRow>& rows,
                                                     const std::vector<std::string>& laws,
                                                     const std::vector<std::string>& scenarios,
                                                     const std::string& reference = "rbf-iitsmc");

// summary.csv: law,scenario,runs,diverged,J_median,J_q1,J_q3,J_iqr,mae_ss_mean_median,
// mae_ss_mean_q1,mae_ss_mean_q3,mae_ss_mean_iqr,mwu_p,mwu_method,a12 (uncompared fields empty).
std::string benchmark_summary_csv(const std::vector<BenchmarkSummaryRow>& rows);
// summary.md: `context`, one table per scenario (median [q1, q3] of J and of mae_ss_mean, p, A12),
// `notes` (e.g. the runs whose optimum sits on a bound) and what the statistics mean.
std::string benchmark_summary_markdown(const std::vector<BenchmarkSummaryRow>& rows, const std::string& reference,
                                       const std::string& context, const std::string& notes);

}  // namespace armtune
