// Ceres fits of sensitivity curves (method.md §8.3). See curve_fit.hpp; the solve itself is
// curve_solver.hpp's.
#include "armtune/analysis/curve_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <utility>

#include "armtune/analysis/curve_solver.hpp"
#include "armtune/analysis/statistics.hpp"
#include "armtune/config/fields.hpp"

namespace armtune {

using detail::CurveProblem;
using detail::CurveSolution;
using detail::solve_curve;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool has_exponent(CurveModel m) { return m != CurveModel::loglinear; }
// Index of c in θ (power: 2, powerlaw: 1), or −1.
int exponent_index(CurveModel m) { return m == CurveModel::power ? 2 : (m == CurveModel::powerlaw ? 1 : -1); }

// Least squares of y on [1, z] (with_intercept) or [z]: returns (intercept, slope, SSR).
struct LinearFit {
  double a = 0.0, b = 0.0, ssr = std::numeric_limits<double>::infinity();
};
LinearFit linear_ls(const std::vector<double>& z, const std::vector<double>& y, bool with_intercept) {
  LinearFit f;
  const std::size_t n = z.size();
  if (with_intercept) {
    double zm = 0.0, ym = 0.0;
    for (std::size_t i = 0; i < n; ++i) zm += z[i], ym += y[i];
    zm /= n;
    ym /= n;
    double szz = 0.0, szy = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      szz += (z[i] - zm) * (z[i] - zm);
      szy += (z[i] - zm) * (y[i] - ym);
    }
    if (!(szz > 1e-300 * (1.0 + zm * zm)) || !std::isfinite(szz)) return f;
    f.b = szy / szz;
    f.a = ym - f.b * zm;
  } else {
    double szz = 0.0, szy = 0.0;
    for (std::size_t i = 0; i < n; ++i) szz += z[i] * z[i], szy += z[i] * y[i];
    if (!(szz > 0.0) || !std::isfinite(szz)) return f;
    f.b = szy / szz;
  }
  double ssr = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = y[i] - f.a - f.b * z[i];
    ssr += r * r;
  }
  f.ssr = std::isfinite(ssr) ? ssr : std::numeric_limits<double>::infinity();
  return f;
}

// Best (a, b) for a given exponent c; θ in model order.
std::pair<std::vector<double>, double> profile_at(CurveModel m, double c, const std::vector<double>& log_x,
                                                  const std::vector<double>& y) {
  std::vector<double> z(log_x.size());
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = std::exp(c * log_x[i]);
  const LinearFit f = linear_ls(z, y, m == CurveModel::power);
  if (m == CurveModel::power) return {{f.a, f.b, c}, f.ssr};
  return {{f.b, c}, f.ssr};
}

std::vector<double> automatic_start(CurveModel m, const FitSettings& s, const std::vector<double>& log_x,
                                    const std::vector<double>& y) {
  if (m == CurveModel::loglinear) {
    const LinearFit f = linear_ls(log_x, y, true);
    return {f.a, f.b};
  }
  if (s.fix_exponent) return profile_at(m, s.fixed_exponent, log_x, y).first;
  std::vector<double> best;
  double best_ssr = std::numeric_limits<double>::infinity();
  auto consider = [&](double c) {
    auto [theta, ssr] = profile_at(m, c, log_x, y);
    if (ssr < best_ssr) best_ssr = ssr, best = std::move(theta);
  };
  constexpr int kGrid = 201;
  for (int k = 0; k < kGrid; ++k) {
    consider(s.exponent_min + (s.exponent_max - s.exponent_min) * k / (kGrid - 1.0));
  }
  if (m == CurveModel::powerlaw) {
    const bool pos = std::all_of(y.begin(), y.end(), [](double v) { return v > 0.0; });
    const bool neg = std::all_of(y.begin(), y.end(), [](double v) { return v < 0.0; });
    if (pos || neg) {
      std::vector<double> ly(y.size());
      for (std::size_t i = 0; i < y.size(); ++i) ly[i] = std::log(std::fabs(y[i]));
      const LinearFit f = linear_ls(log_x, ly, true);  // ln|y| = ln|b| + c ln x
      if (std::isfinite(f.b)) consider(std::clamp(f.b, s.exponent_min, s.exponent_max));
    }
  }
  if (best.empty()) {  // every grid exponent degenerate (e.g. all x equal): a neutral start
    best = m == CurveModel::power ? std::vector<double>{0.0, 1.0, 1.0} : std::vector<double>{1.0, 1.0};
  }
  return best;
}

void validate(const std::vector<double>& x, const std::vector<double>& y, const FitSettings& s, CurveModel m,
              std::size_t p_free) {
  if (x.size() != y.size()) {
    throw std::invalid_argument("fit_curve: x and y differ in size (" + std::to_string(x.size()) + " vs " +
                                std::to_string(y.size()) + ")");
  }
  if (x.size() <= p_free) {
    throw std::invalid_argument("fit_curve: need more points than free parameters (n = " + std::to_string(x.size()) +
                                ", p = " + std::to_string(p_free) + ")");
  }
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      throw std::invalid_argument("fit_curve: point " + std::to_string(i) + " is not finite");
    }
    if (!(x[i] > 0.0)) {
      throw std::invalid_argument("fit_curve: model '" + curve_model_name(m) + "' needs x > 0, x[" + std::to_string(i) +
                                  "] = " + std::to_string(x[i]));
    }
  }
  fit_fields().validate(s);  // model, loss, loss_scale, exponent bounds, max_iterations
  if (s.fix_exponent && !has_exponent(m)) {
    throw std::invalid_argument("FitSettings.fix_exponent: model 'loglinear' has no exponent");
  }
  if (s.fix_exponent && !std::isfinite(s.fixed_exponent)) {
    throw std::invalid_argument("FitSettings.fixed_exponent must be finite");
  }
  const std::size_t p = curve_model_parameters(m).size();
  if (!s.initial.empty()) {
    if (s.initial.size() != p) {
      throw std::invalid_argument("FitSettings.initial must have " + std::to_string(p) + " values for model '" +
                                  curve_model_name(m) + "'");
    }
    for (double v : s.initial) {
      if (!std::isfinite(v)) throw std::invalid_argument("FitSettings.initial is not finite");
    }
    const int ic = exponent_index(m);
    if (ic >= 0 && !s.fix_exponent && (s.initial[ic] < s.exponent_min || s.initial[ic] > s.exponent_max)) {
      throw std::invalid_argument("FitSettings.initial: exponent outside [exponent_min, exponent_max]");
    }
  }
}

}  // namespace

double FitResult::predict(double x) const { return curve_model_value(model, parameters, x); }

ConfidenceBand FitResult::confidence_band(const std::vector<double>& x, double level) const {
  if (!(level > 0.0 && level < 1.0)) {
    throw std::invalid_argument("confidence_band: level must be in (0, 1)");
  }
  for (double v : x) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument("confidence_band: every x must be finite and > 0");
    }
  }
  ConfidenceBand band;
  band.level = level;
  band.x = x;
  band.t_quantile = student_t_quantile(0.5 * (1.0 + level), static_cast<double>(dof));
  const std::size_t p = parameters.size();
  for (double xi : x) {
    const double f = predict(xi);
    double var = 0.0;
    if (covariance_ok) {
      const std::vector<double> g = curve_model_gradient(model, parameters, xi);
      for (std::size_t i = 0; i < p; ++i) {
        for (std::size_t j = 0; j < p; ++j) var += g[i] * covariance(i, j) * g[j];
      }
    }
    const double se = covariance_ok ? std::sqrt(std::max(var, 0.0)) : kNaN;
    band.fit.push_back(f);
    band.se.push_back(se);
    band.lower.push_back(f - band.t_quantile * se);
    band.upper.push_back(f + band.t_quantile * se);
  }
  return band;
}

FitResult fit_curve(const std::vector<double>& x, const std::vector<double>& y, const FitSettings& s) {
  const CurveModel m = curve_model_from_name(s.model);
  const std::vector<std::string> names = curve_model_parameters(m);
  const std::size_t p = names.size();
  const std::size_t p_free = p - (s.fix_exponent ? 1 : 0);
  validate(x, y, s, m, p_free);
  const std::size_t n = x.size();

  // Work with y / y_scale so that Ceres's absolute tolerances and the covariance's rank test
  // see O(1) numbers whatever the unit of y (steady MAE is ~1e-4 rad). The parameters that
  // multiply y (all but c) scale back by y_scale.
  double y_scale = 0.0;
  for (double v : y) y_scale = std::max(y_scale, std::fabs(v));
  if (y_scale == 0.0) y_scale = 1.0;
  std::vector<double> log_x(n), ys(n);
  for (std::size_t i = 0; i < n; ++i) {
    log_x[i] = std::log(x[i]);
    ys[i] = y[i] / y_scale;
  }
  const int ic = exponent_index(m);
  std::vector<double> theta;
  if (s.initial.empty()) {
    theta = automatic_start(m, s, log_x, ys);
  } else {
    theta = s.initial;
    for (std::size_t i = 0; i < p; ++i) {
      if (static_cast<int>(i) != ic) theta[i] /= y_scale;
    }
  }
  if (s.fix_exponent) theta[ic] = s.fixed_exponent;

  CurveProblem problem;
  problem.model = m;
  problem.log_x = std::move(log_x);
  problem.y = std::move(ys);
  problem.theta = std::move(theta);
  problem.exponent_index = ic;
  problem.fix_exponent = s.fix_exponent;
  problem.exponent_min = s.exponent_min;
  problem.exponent_max = s.exponent_max;
  problem.loss = s.loss;
  problem.loss_scale = s.loss_scale / y_scale;
  problem.max_iterations = s.max_iterations;
  CurveSolution solution;
  solve_curve(problem, solution);
  const std::vector<double>& th = problem.theta;

  FitResult r;
  r.model = m;
  r.names = names;
  r.n = n;
  r.free_parameters = p_free;
  r.dof = n - p_free;
  r.converged = solution.converged;
  r.report = solution.report;
  r.is_free.assign(p, true);
  if (s.fix_exponent) r.is_free[ic] = false;

  // Back to the units of y.
  std::vector<double> unscale(p, y_scale);
  if (ic >= 0) unscale[ic] = 1.0;
  r.parameters.resize(p);
  for (std::size_t i = 0; i < p; ++i) r.parameters[i] = th[i] * unscale[i];
  if (ic >= 0 && !s.fix_exponent) {
    const double tol = 1e-9 * (1.0 + std::fabs(th[ic]));
    r.exponent_at_bound = std::fabs(th[ic] - s.exponent_min) <= tol || std::fabs(th[ic] - s.exponent_max) <= tol;
  }

  r.residuals.resize(n);
  double ymean = 0.0;
  for (double v : y) ymean += v;
  ymean /= n;
  double sst = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    r.residuals[i] = y[i] - r.predict(x[i]);
    r.ssr += r.residuals[i] * r.residuals[i];
    sst += (y[i] - ymean) * (y[i] - ymean);
  }
  r.r_squared = sst > 0.0 ? 1.0 - r.ssr / sst : kNaN;
  // s² in internal units from Ceres's final cost ½Σρ(r²) (= ½ SSR without a robust loss).
  const double s2_internal = 2.0 * solution.final_cost / static_cast<double>(r.dof);
  r.residual_variance = s2_internal * y_scale * y_scale;

  r.covariance = Eigen::MatrixXd::Zero(p, p);
  r.standard_errors.assign(p, 0.0);
  r.covariance_ok = solution.covariance_ok;
  for (std::size_t i = 0; i < p; ++i) {
    for (std::size_t j = i; j < p; ++j) {
      double v = 0.0;
      if (!r.covariance_ok)
        v = kNaN;
      else if (r.is_free[i] && r.is_free[j])
        v = solution.covariance[i * p + j] * (s2_internal * unscale[i] * unscale[j]);
      r.covariance(i, j) = r.covariance(j, i) = v;
    }
    r.standard_errors[i] = r.covariance_ok ? std::sqrt(std::max(r.covariance(i, i), 0.0)) : kNaN;
  }
  return r;
}

}  // namespace armtune
