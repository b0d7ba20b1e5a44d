// Figures of `armtune study` (paper Fig. 14 and 15) and `armtune sweep-weights` (the Table 5
// trade-off). Data are written inline into each figure's gnuplot script (<name>.gp next to the
// PNG) so a user can restyle and re-run it alone.
#pragma once

#include <string>
#include <vector>

#include "armtune/analysis/study_summary.hpp"

namespace armtune::cli {

// One optimiser's part of a study figure.
struct StudySeries {
  std::string optimizer;
  std::vector<double> best_costs;  // one per run
  Band by_iteration;               // median / q1 / q3 of best-so-far per iteration
  Band by_evaluations;             // the same against the evaluation count
};

// out_dir/<name>.png (boxplot.png): one box per optimiser (or law) of the runs' best costs, each run's point overlaid
// (log y when the costs span more than a decade). `subtitle`: e.g. "5 runs, budget 200".
// `name`: the file's base name; `what`: the title before the subtitle.
std::string plot_study_boxplot(const std::string& out_dir, const std::vector<StudySeries>& series,
                               const std::string& subtitle, const std::string& name = "boxplot",
                               const std::string& what = "Best cost per run");
// out_dir/convergence.png: two panels, median best-so-far with a q1–q3 band per optimiser,
// against iterations and against evaluations (log y).
std::string plot_study_convergence(const std::string& out_dir, const std::vector<StudySeries>& series,
                                   const std::string& subtitle);
// out_dir/tradeoff.png: joint-1 MAE (x) against the largest chattering amplitude over the
// joints (y), one labelled point per case, log axes.
std::string plot_weight_tradeoff(const std::string& out_dir, const std::vector<WeightRow>& rows,
                                 const std::string& subtitle);

}  // namespace armtune::cli
