// detail::solve_curve (curve_solver.hpp) on Ceres: the library's definition, and, with the entry
// point below, the module armtune_curve_fit.so the armtune binary opens (cli/curve_solver_module.cpp).
// This file defines nothing else, so a program that brings its own solve_curve never links it.
#include <ceres/ceres.h>

#include <cstddef>
#include <utility>

#include "armtune/analysis/curve_solver.hpp"

namespace armtune::detail {
namespace {

// Residuals r = y − ŷ(x) with ln x precomputed; one parameter block per parameter so a fixed
// exponent is simply a constant block and the bounds apply per parameter.
struct PowerResidual {
  double log_x, y;
  template <class T>
  bool operator()(const T* a, const T* b, const T* c, T* r) const {
    using std::exp;
    r[0] = T(y) - (a[0] + b[0] * exp(c[0] * log_x));
    return true;
  }
};
struct LogLinearResidual {
  double log_x, y;
  template <class T>
  bool operator()(const T* a, const T* b, T* r) const {
    r[0] = T(y) - (a[0] + b[0] * log_x);
    return true;
  }
};
struct PowerLawResidual {
  double log_x, y;
  template <class T>
  bool operator()(const T* b, const T* c, T* r) const {
    using std::exp;
    r[0] = T(y) - b[0] * exp(c[0] * log_x);
    return true;
  }
};

}  // namespace

void solve_curve(CurveProblem& pr, CurveSolution& out) {
  const std::size_t p = pr.theta.size(), n = pr.log_x.size();
  const int ic = pr.exponent_index;
  ceres::Problem problem;
  ceres::LossFunction* loss = nullptr;  // owned by the problem (deleted once)
  if (pr.loss == "huber") loss = new ceres::HuberLoss(pr.loss_scale);
  if (pr.loss == "cauchy") loss = new ceres::CauchyLoss(pr.loss_scale);
  std::vector<double*> blocks;
  for (std::size_t i = 0; i < p; ++i) blocks.push_back(&pr.theta[i]);
  for (std::size_t i = 0; i < n; ++i) {
    switch (pr.model) {
      case CurveModel::power:
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PowerResidual, 1, 1, 1, 1>(new PowerResidual{pr.log_x[i], pr.y[i]}), loss,
            blocks[0], blocks[1], blocks[2]);
        break;
      case CurveModel::loglinear:
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<LogLinearResidual, 1, 1, 1>(new LogLinearResidual{pr.log_x[i], pr.y[i]}),
            loss, blocks[0], blocks[1]);
        break;
      case CurveModel::powerlaw:
        problem.AddResidualBlock(
            new ceres::AutoDiffCostFunction<PowerLawResidual, 1, 1, 1>(new PowerLawResidual{pr.log_x[i], pr.y[i]}),
            loss, blocks[0], blocks[1]);
        break;
    }
  }
  if (ic >= 0) {
    if (pr.fix_exponent) {
      problem.SetParameterBlockConstant(blocks[ic]);
    } else {
      problem.SetParameterLowerBound(blocks[ic], 0, pr.exponent_min);
      problem.SetParameterUpperBound(blocks[ic], 0, pr.exponent_max);
    }
  }

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = pr.max_iterations;
  options.function_tolerance = 1e-15;
  options.parameter_tolerance = 1e-14;
  options.gradient_tolerance = 1e-30;  // relative criteria above decide; this one is absolute
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.report = summary.BriefReport();
  out.final_cost = summary.final_cost;

  const auto is_free = [&](std::size_t i) { return !(pr.fix_exponent && static_cast<int>(i) == ic); };
  ceres::Covariance::Options copt;
  copt.algorithm_type = ceres::DENSE_SVD;
  copt.num_threads = 1;
  ceres::Covariance cov(copt);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = i; j < p; ++j)
      if (is_free(i) && is_free(j)) pairs.emplace_back(blocks[i], blocks[j]);
  out.covariance_ok = cov.Compute(pairs, &problem);
  out.covariance.assign(p * p, 0.0);
  if (!out.covariance_ok) return;
  for (std::size_t i = 0; i < p; ++i)
    for (std::size_t j = i; j < p; ++j)
      if (is_free(i) && is_free(j)) {
        double v = 0.0;
        cov.GetCovarianceBlock(blocks[i], blocks[j], &v);
        out.covariance[i * p + j] = out.covariance[j * p + i] = v;
      }
}

}  // namespace armtune::detail

// The module's entry point (dlsym name "armtune_solve_curve"), compiled into armtune_curve_fit.so
// only (ARMTUNE_CURVE_FIT_MODULE).
#ifdef ARMTUNE_CURVE_FIT_MODULE
extern "C" __attribute__((visibility("default"))) void armtune_solve_curve(armtune::detail::CurveProblem& problem,
                                                                           armtune::detail::CurveSolution& solution) {
  armtune::detail::solve_curve(problem, solution);
}
#endif
