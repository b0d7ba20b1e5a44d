// Figures with gnuplot: PNG (pngcairo, the default), SVG (svg) or PDF (pdfcairo), chosen once per
// process by `--plot-format`. Each figure's script is kept next to it (<name>.gp) so a user can
// restyle and re-run it; figures are written to a temporary name and renamed.
#pragma once

#include <string>
#include <vector>

namespace CLI {
class App;
}  // namespace CLI

namespace armtune::cli {

enum class PlotFormat { png, svg, pdf };
const char* plot_format_to_string(PlotFormat f);  // "png" | "svg" | "pdf": also the file extension
bool string_to_plot_format(const std::string& name, PlotFormat* f);
std::vector<std::string> plot_format_names();

// Adds `--plot-format png|svg|pdf` (default png) to a command that plots: the one line a command
// needs. The choice applies to every figure the process writes; an unknown format is a parse
// error (exit 2, one line, before any work).
void add_plot_format_option(CLI::App* sub);
// The format figures are written in (png unless --plot-format chose another).
PlotFormat plot_format();
void set_plot_format(PlotFormat f);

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

// A figure's canvas, the same in every format: pixels for PNG and SVG (PDF: the same size at 72
// per inch, so text keeps its proportion to the panels), the font and gnuplot's enhanced text mode.
struct Canvas {
  int width = 1400;
  int height = 1000;
  std::string font = "Sans,9";
  bool enhanced = true;
};

// Runs gnuplot on `script` (text, without a terminal: the canvas and the plot format give it)
// saved as `script_path`, rendering to `figure_path` with its extension replaced by the plot
// format's (so callers may keep passing "<base>.png"). Returns the file written. Throws
// std::runtime_error if gnuplot fails.
std::string run_gnuplot(const std::string& script_path, const std::string& script, const std::string& figure_path,
                        const Canvas& canvas = {});

}  // namespace armtune::cli
