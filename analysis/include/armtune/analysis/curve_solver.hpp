// The Ceres half of fit_curve (curve_fit.cpp, method.md §8.3), on plain data: the least-squares
// solve of a curve model and the covariance at its solution, in the scaled units fit_curve
// works in. curve_solver_ceres.cpp defines it for the library (tests, other programs); the
// armtune binary instead defines it by opening the same code built as the module
// armtune_curve_fit.so (cli/curve_solver_module.cpp), so that only a command that fits curves
// loads Ceres's shared libraries (glog, SuiteSparse, LAPACK: about 9 ms of every process).
#pragma once

#include <string>
#include <vector>

#include "armtune/analysis/curve_fit.hpp"

namespace armtune::detail {

struct CurveProblem {
  CurveModel model = CurveModel::power;
  std::vector<double> log_x, y;  // ln x and y / y_scale, n each
  std::vector<double> theta;     // p: the start, and on return the solution
  int exponent_index = -1;       // c in theta, or -1 (loglinear)
  bool fix_exponent = false;     // c held at its start
  double exponent_min = 0.0, exponent_max = 0.0;
  std::string loss = "none";  // "none" | "huber" | "cauchy"
  double loss_scale = 1.0;    // in units of y / y_scale
  int max_iterations = 1;
};

struct CurveSolution {
  bool converged = false;   // Ceres ended with CONVERGENCE
  std::string report;       // Summary::BriefReport()
  double final_cost = 0.0;  // ½ Σ ρ(r²)
  bool covariance_ok = false;
  std::vector<double> covariance;  // p × p (row-major) of the free parameters, 0 elsewhere
};

// Solves `problem` (its theta in place) into `solution`.
void solve_curve(CurveProblem& problem, CurveSolution& solution);

}  // namespace armtune::detail
