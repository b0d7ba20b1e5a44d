// Figures of `armtune sweep-boundary` (the paper's Figs. 9–10): joint 1 alone and every joint
// in a grid, measured points with each fitted curve and its 95 % band on a log x axis, MAE on
// the left axis and chattering on the right. Data are written inline into each figure's gnuplot
// script (<name>.gp next to the PNG).
#pragma once

#include <string>
#include <vector>

#include "armtune/analysis/boundary_sweep.hpp"

namespace armtune::cli {

// Writes out/sweep_<param>.png and out/sweep_<param>_joints.png (with their .gp scripts);
// returns the PNG files. model: the fit model's name, for titles.
std::vector<std::string> plot_sweep(const std::string& out, const BoundarySweep& sw,
                                    const std::vector<SweepCurveFit>& fits, const std::string& model);

}  // namespace armtune::cli
