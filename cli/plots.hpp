// Figures with gnuplot (pngcairo). Each figure's script is kept next to it (<name>.gp) so a
// user can restyle and re-run it; PNGs are written to a temporary name and renamed.
#pragma once

#include <string>
#include <vector>

namespace armtune::cli {

// One scheme's recorded run: its label and the directory holding its timeseries.csv.
struct SchemeRun {
  std::string label;
  std::string dir;
};

// Fig. 5/6/8 style figures of one or more runs over the same scenario, written to out_dir:
// tracking.png (q and q_ref per joint, with a zoom inset around `zoom_time`), errors.png,
// torques.png. Returns the files written. Throws std::runtime_error if gnuplot fails.
std::vector<std::string> plot_runs(const std::string& out_dir, const std::vector<SchemeRun>& runs, int n,
                                   double horizon, double zoom_time, const std::string& prefix = "");

// Convenience for one run in `dir`: zooms on the first impact (or the middle of the run).
std::vector<std::string> plot_run(const std::string& dir, const std::string& label, int n,
                                  const std::vector<double>& impacts, double horizon = 0.0);

// Fig. 7: bars of steady-state MAE per joint and scheme from compare.csv in out_dir
// (columns scheme,joint,mae_ss,...). Returns the file written.
std::string plot_mae_bars(const std::string& out_dir, const std::string& prefix = "");

// Runs gnuplot on `script` (text) saved as `script_path`, rendering to `png_path`.
void run_gnuplot(const std::string& script_path, const std::string& script, const std::string& png_path);

}  // namespace armtune::cli
