// Ceres least-squares fits of sensitivity curves (method.md §8.3):
// e.g. steady MAE or chattering amplitude y against a boundary-layer width x (δ or Φ).
//
// Models (selected by name):
//   "power"     y = a + b·x^c   parameters (a, b, c)   (default)
//   "loglinear" y = a + b·ln x  parameters (a, b)      (linear in its parameters)
//   "powerlaw"  y = b·x^c       parameters (b, c)      (no offset)
// All three need x > 0. The exponent c is kept in [exponent_min, exponent_max] (Ceres bounds),
// or held fixed.
//
// Uncertainty: the covariance is ceres::Covariance's (JᵀJ)⁻¹ at the solution (with a robust
// loss, of the loss-weighted Jacobian) times s² = 2·cost/(n − p), cost being Ceres's
// ½Σρ(r_i²); without a robust loss that is s² = SSR/(n − p), the usual residual variance.
// With a robust loss the standard errors are an approximation (no sandwich correction).
// Confidence bands use the delta method, ŷ(x) ± t_{(1+level)/2, n−p} √(g(x)ᵀ Σ g(x)),
// g = ∂ŷ/∂θ.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace armtune {

template <class S>
class FieldTable;

enum class CurveModel { power, loglinear, powerlaw };

// The models' one string table (curve_models.cpp): "power" | "loglinear" | "powerlaw".
std::vector<std::string> curve_model_names();
// A name of the table; anything else throws std::invalid_argument listing them.
CurveModel curve_model_from_name(const std::string& name);
std::string curve_model_name(CurveModel model);
// The robust losses FitSettings::loss may name: "none" | "huber" | "cauchy".
const std::vector<std::string>& robust_loss_names();
// Parameter names in order: power {a, b, c}, loglinear {a, b}, powerlaw {b, c}.
std::vector<std::string> curve_model_parameters(CurveModel model);
// ŷ(x) for the parameters in that order; x > 0.
double curve_model_value(CurveModel model, const std::vector<double>& theta, double x);
// ∂ŷ/∂θ at x (same order as theta).
std::vector<double> curve_model_gradient(CurveModel model, const std::vector<double>& theta, double x);

// The settings a sweep reads from its config ([sweep_boundary.fit]: model, loss, loss_scale,
// exponent_min, exponent_max, max_iterations) are described once in fit_fields(); every key is
// required there, so the initialisers are what a direct caller of fit_curve gets (they equal
// configs/paper.toml).
struct FitSettings {
  std::string model = "power";  // see above
  std::string loss = "none";    // "none" | "huber" | "cauchy"
  double loss_scale = 1.0;      // residual size (units of y) where the robust loss bends, > 0
  double exponent_min = -5.0;   // bounds on c (power, powerlaw), exponent_min < exponent_max
  double exponent_max = 5.0;
  bool fix_exponent = false;  // hold c at fixed_exponent (power, powerlaw only)
  double fixed_exponent = 1.0;
  // Starting point (size = number of model parameters), empty = automatic: a profile search
  // over c (a grid of 201 exponents in the bounds, linear least squares for a and b at each),
  // plus for powerlaw with one-signed y the log-log regression line; the best SSR wins.
  // loglinear starts at its closed-form least-squares solution.
  std::vector<double> initial;
  int max_iterations = 200;  // Ceres iterations, ≥ 1
};

// model, loss, loss_scale, exponent_min < exponent_max, max_iterations (include
// armtune/config/fields.hpp to use it); fit_curve checks these and the rest.
const FieldTable<FitSettings>& fit_fields();

// Pointwise confidence band of the fitted curve.
struct ConfidenceBand {
  std::vector<double> x;      // where (x > 0)
  std::vector<double> fit;    // ŷ(x)
  std::vector<double> lower;  // ŷ − t·se
  std::vector<double> upper;  // ŷ + t·se
  std::vector<double> se;     // √(gᵀ Σ g)
  double level = 0.95;
  double t_quantile = 0.0;  // t_{(1+level)/2, dof}
};

struct FitResult {
  CurveModel model = CurveModel::power;
  std::vector<std::string> names;       // parameter names (p)
  std::vector<double> parameters;       // θ̂ (p)
  std::vector<double> standard_errors;  // √diag Σ (p); 0 for a fixed parameter
  Eigen::MatrixXd covariance;           // Σ, p×p, already scaled by s² (zero rows if fixed)
  std::vector<bool> is_free;            // p, false for a fixed exponent
  std::size_t n = 0;                    // points
  std::size_t free_parameters = 0;      // p_free
  std::size_t dof = 0;                  // n − p_free
  double ssr = 0.0;                     // Σ r_i² (raw residuals)
  double residual_variance = 0.0;       // s² (see the header comment)
  double r_squared = 0.0;               // 1 − SSR/Σ(y − ȳ)²; NaN if all y are equal
  std::vector<double> residuals;        // y_i − ŷ(x_i) (n)
  bool converged = false;               // Ceres terminated with CONVERGENCE
  bool covariance_ok = false;           // ceres::Covariance succeeded (else Σ and se are NaN)
  bool exponent_at_bound = false;       // ĉ on exponent_min or exponent_max (se then unreliable)
  std::string report;                   // Ceres Summary::BriefReport()

  double predict(double x) const;  // ŷ(x), x > 0
  // Throws std::invalid_argument unless level in (0,1) and every x is finite and > 0.
  // Band entries are NaN when the covariance failed.
  ConfidenceBand confidence_band(const std::vector<double>& x, double level = 0.95) const;
};

// Fit y(x). x, y: n points each. Throws std::invalid_argument for: sizes differ, n ≤ p_free,
// non-finite values, x ≤ 0, unknown model or loss, loss_scale ≤ 0, bad exponent bounds,
// fix_exponent with loglinear, an initial guess of the wrong size or outside the bounds.
FitResult fit_curve(const std::vector<double>& x, const std::vector<double>& y,
                    const FitSettings& settings = {});

}  // namespace armtune
