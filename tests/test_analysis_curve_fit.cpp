// Ceres curve fits (method.md §8.3): recovery of known parameters, covariance against the ordinary
// least-squares closed form s²(XᵀX)⁻¹, confidence coverage, robust losses, input errors.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "armtune/analysis/curve_fit.hpp"
#include "armtune/analysis/statistics.hpp"

namespace armtune {
namespace {

std::vector<double> log_spaced(double lo, double hi, int n) {
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = lo * std::pow(hi / lo, i / (n - 1.0));
  return x;
}

std::vector<double> power_data(const std::vector<double>& x, double a, double b, double c,
                               double sigma, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> y;
  for (double xi : x) y.push_back(a + b * std::pow(xi, c) + (sigma > 0 ? noise(rng) : 0.0));
  return y;
}

TEST(AnalysisCurveFit, ModelNames) {
  EXPECT_EQ(curve_model_from_name("power"), CurveModel::power);
  EXPECT_EQ(curve_model_from_name("loglinear"), CurveModel::loglinear);
  EXPECT_EQ(curve_model_from_name("powerlaw"), CurveModel::powerlaw);
  EXPECT_EQ(curve_model_name(CurveModel::powerlaw), "powerlaw");
  try {
    curve_model_from_name("cubic");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("power, loglinear, powerlaw"), std::string::npos);
  }
  FitSettings s;
  s.model = "exp";
  EXPECT_THROW(fit_curve({1, 2, 3, 4}, {1, 2, 3, 4}, s), std::invalid_argument);
}

TEST(AnalysisCurveFit, ExactDataIsRecovered) {
  const auto x = log_spaced(0.1, 10.0, 25);
  {
    const FitResult f = fit_curve(x, power_data(x, 2.0, 3.0, -0.7, 0.0, 0));
    EXPECT_TRUE(f.converged) << f.report;
    EXPECT_NEAR(f.parameters[0], 2.0, 1e-8);
    EXPECT_NEAR(f.parameters[1], 3.0, 1e-8);
    EXPECT_NEAR(f.parameters[2], -0.7, 1e-8);
    EXPECT_NEAR(f.r_squared, 1.0, 1e-12);
  }
  {
    FitSettings s;
    s.model = "powerlaw";
    std::vector<double> y;
    for (double xi : x) y.push_back(0.5 * std::pow(xi, 1.3));
    const FitResult f = fit_curve(x, y, s);
    EXPECT_NEAR(f.parameters[0], 0.5, 1e-9);
    EXPECT_NEAR(f.parameters[1], 1.3, 1e-9);
  }
  {
    FitSettings s;
    s.model = "loglinear";
    std::vector<double> y;
    for (double xi : x) y.push_back(-1.0 + 0.25 * std::log(xi));
    const FitResult f = fit_curve(x, y, s);
    EXPECT_NEAR(f.parameters[0], -1.0, 1e-12);
    EXPECT_NEAR(f.parameters[1], 0.25, 1e-12);
  }
}

TEST(AnalysisCurveFit, NoisyPowerRecoveryWithinStatedConfidence) {
  // A sensitivity-curve-like case: steady MAE ~1e-4 rad against δ over two decades around 1e-2.
  const auto x = log_spaced(1e-3, 1e-1, 30);
  const double a = 5e-5, b = 2e-3, c = 0.8, sigma = 2e-6;
  const FitResult f = fit_curve(x, power_data(x, a, b, c, sigma, 42));
  ASSERT_TRUE(f.converged) << f.report;
  ASSERT_TRUE(f.covariance_ok);
  const double truth[3] = {a, b, c};
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::fabs(f.parameters[i] - truth[i]), 3 * f.standard_errors[i]) << f.names[i];
    EXPECT_GT(f.standard_errors[i], 0.0);
    std::printf("[ recovery ] %s = %.6g (true %.6g), |error|/se = %.2f\n", f.names[i].c_str(),
                f.parameters[i], truth[i],
                std::fabs(f.parameters[i] - truth[i]) / f.standard_errors[i]);
  }
  EXPECT_GT(f.r_squared, 0.99);
  EXPECT_EQ(f.dof, 27u);
  // s² estimates σ²: within a χ²₂₇ 99.9 % range (≈ 0.39 … 2.0 of σ²).
  EXPECT_GT(f.residual_variance, 0.39 * sigma * sigma);
  EXPECT_LT(f.residual_variance, 2.0 * sigma * sigma);
  // Residuals are y − ŷ.
  const auto y = power_data(x, a, b, c, sigma, 42);
  EXPECT_NEAR(f.residuals[7], y[7] - f.predict(x[7]), 1e-18);
}

TEST(AnalysisCurveFit, ConfidenceIntervalsCoverAtTheirLevel) {
  // 300 seeded data sets: the 95 % t-intervals of each parameter and of ŷ at one x must contain
  // the truth in ≈ 95 % of them (binomial 3σ range 0.912 … 0.988).
  const auto x = log_spaced(0.1, 10.0, 20);
  const double a = 1.0, b = 2.0, c = -0.5, sigma = 0.05;
  const int runs = 300;
  int hit[4] = {0, 0, 0, 0};
  for (int k = 0; k < runs; ++k) {
    const FitResult f = fit_curve(x, power_data(x, a, b, c, sigma, 1000 + k));
    ASSERT_TRUE(f.covariance_ok);
    const double t = student_t_quantile(0.975, static_cast<double>(f.dof));
    const double truth[3] = {a, b, c};
    for (int i = 0; i < 3; ++i) {
      hit[i] += std::fabs(f.parameters[i] - truth[i]) <= t * f.standard_errors[i];
    }
    const ConfidenceBand band = f.confidence_band({2.0});
    const double y_true = a + b * std::pow(2.0, c);
    hit[3] += band.lower[0] <= y_true && y_true <= band.upper[0];
  }
  const char* what[4] = {"a", "b", "c", "yhat(2)"};
  for (int i = 0; i < 4; ++i) {
    const double cover = static_cast<double>(hit[i]) / runs;
    std::printf("[ coverage ] %s: %.3f\n", what[i], cover);
    EXPECT_GT(cover, 0.912) << i;
    EXPECT_LT(cover, 0.988) << i;
  }
}

// OLS closed form for y on the columns of X: θ, s²(XᵀX)⁻¹.
void ols(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, Eigen::VectorXd* theta,
         Eigen::MatrixXd* cov) {
  const Eigen::MatrixXd xtx = X.transpose() * X;
  *theta = xtx.ldlt().solve(X.transpose() * y);
  const Eigen::VectorXd r = y - X * *theta;
  const double s2 = r.squaredNorm() / (X.rows() - X.cols());
  *cov = s2 * xtx.inverse();
}

TEST(AnalysisCurveFit, CovarianceMatchesOlsClosedForm) {
  const auto x = log_spaced(0.5, 20.0, 15);
  std::mt19937_64 rng(8);
  std::normal_distribution<double> noise(0.0, 0.1);
  // loglinear: linear in (a, b) with X = [1, ln x].
  {
    std::vector<double> y;
    Eigen::MatrixXd X(x.size(), 2);
    Eigen::VectorXd yv(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      y.push_back(3.0 - 0.4 * std::log(x[i]) + noise(rng));
      X(i, 0) = 1.0;
      X(i, 1) = std::log(x[i]);
      yv(i) = y.back();
    }
    FitSettings s;
    s.model = "loglinear";
    const FitResult f = fit_curve(x, y, s);
    Eigen::VectorXd theta;
    Eigen::MatrixXd cov;
    ols(X, yv, &theta, &cov);
    EXPECT_NEAR(f.parameters[0], theta(0), 1e-10);
    EXPECT_NEAR(f.parameters[1], theta(1), 1e-10);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_NEAR(f.covariance(i, j) / cov(i, j), 1.0, 1e-8) << i << j;
      }
    }
    // Band at x0: se² = x0ᵀ Σ x0 with x0 = [1, ln x0]; t from n − 2 = 13 dof.
    const ConfidenceBand band = f.confidence_band({3.0});
    Eigen::Vector2d g(1.0, std::log(3.0));
    EXPECT_NEAR(band.se[0], std::sqrt(g.dot(cov * g)), 1e-10);
    EXPECT_NEAR(band.t_quantile, 2.160369, 1e-6);  // t_{0.975,13}
    EXPECT_NEAR(band.upper[0] - band.fit[0], 2.160369 * band.se[0], 1e-6 * band.se[0]);
  }
  // power with c fixed at 1: y = a + b·x, X = [1, x]; c has no variance.
  {
    std::vector<double> y;
    Eigen::MatrixXd X(x.size(), 2);
    Eigen::VectorXd yv(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      y.push_back(1.5 + 0.2 * x[i] + noise(rng));
      X(i, 0) = 1.0;
      X(i, 1) = x[i];
      yv(i) = y.back();
    }
    FitSettings s;
    s.fix_exponent = true;
    s.fixed_exponent = 1.0;
    const FitResult f = fit_curve(x, y, s);
    Eigen::VectorXd theta;
    Eigen::MatrixXd cov;
    ols(X, yv, &theta, &cov);
    EXPECT_EQ(f.free_parameters, 2u);
    EXPECT_EQ(f.dof, x.size() - 2);
    EXPECT_DOUBLE_EQ(f.parameters[2], 1.0);
    EXPECT_NEAR(f.parameters[0], theta(0), 1e-10);
    EXPECT_NEAR(f.parameters[1], theta(1), 1e-10);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) EXPECT_NEAR(f.covariance(i, j) / cov(i, j), 1.0, 1e-8);
    }
    EXPECT_EQ(f.standard_errors[2], 0.0);
    EXPECT_EQ(f.covariance(2, 2), 0.0);
    EXPECT_FALSE(f.is_free[2]);
  }
}

TEST(AnalysisCurveFit, RobustLossDownweightsAnOutlier) {
  const auto x = log_spaced(0.1, 10.0, 30);
  std::mt19937_64 rng(77);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> y;
  for (double xi : x) y.push_back(1.0 + 2.0 * std::log(xi) + noise(rng));
  y[20] += 5.0;  // one gross outlier
  FitSettings s;
  s.model = "loglinear";
  const FitResult plain = fit_curve(x, y, s);
  for (const char* loss : {"huber", "cauchy"}) {
    s.loss = loss;
    s.loss_scale = 0.03;
    const FitResult robust = fit_curve(x, y, s);
    ASSERT_TRUE(robust.converged) << robust.report;
    const double err_plain = std::hypot(plain.parameters[0] - 1.0, plain.parameters[1] - 2.0);
    const double err_robust = std::hypot(robust.parameters[0] - 1.0, robust.parameters[1] - 2.0);
    std::printf("[ robust ] %s: parameter error %.3g (plain %.3g)\n", loss, err_robust, err_plain);
    EXPECT_LT(err_robust, 0.1 * err_plain) << loss;
    EXPECT_NEAR(robust.residuals[20], 5.0, 0.1) << loss;  // the outlier stays an outlier
    EXPECT_LT(std::fabs(robust.parameters[1] - 2.0), 3 * robust.standard_errors[1] + 1e-3);
  }
  s.loss = "l1";
  EXPECT_THROW(fit_curve(x, y, s), std::invalid_argument);
  s.loss = "huber";
  s.loss_scale = 0.0;
  EXPECT_THROW(fit_curve(x, y, s), std::invalid_argument);
}

TEST(AnalysisCurveFit, ExponentStaysInItsBounds) {
  const auto x = log_spaced(0.1, 10.0, 20);
  FitSettings s;
  s.exponent_min = -0.5;
  s.exponent_max = 0.5;
  const FitResult f = fit_curve(x, power_data(x, 0.0, 1.0, 2.0, 0.0, 0), s);  // true c = 2
  EXPECT_LE(f.parameters[2], 0.5 + 1e-12);
  EXPECT_TRUE(f.exponent_at_bound);
}

TEST(AnalysisCurveFit, BadInputsThrow) {
  const std::vector<double> x = {1, 2, 3, 4, 5}, y = {1, 2, 3, 4, 5};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fit_curve(x, {1, 2, 3}), std::invalid_argument);          // sizes
  EXPECT_THROW(fit_curve({1, 2, 3}, {1, 2, 3}), std::invalid_argument);  // n = p = 3
  FitSettings ll;
  ll.model = "loglinear";
  EXPECT_THROW(fit_curve({1, 2}, {1, 2}, ll), std::invalid_argument);  // n = p = 2
  EXPECT_NO_THROW(fit_curve({1, 2, 3}, {1, 2, 4}, ll));
  EXPECT_THROW(fit_curve({1, 2, nan, 4, 5}, y), std::invalid_argument);
  EXPECT_THROW(fit_curve(x, {1, 2, std::numeric_limits<double>::infinity(), 4, 5}),
               std::invalid_argument);
  EXPECT_THROW(fit_curve({0, 2, 3, 4, 5}, y), std::invalid_argument);  // x ≤ 0
  EXPECT_THROW(fit_curve({1, -2, 3, 4, 5}, y, ll), std::invalid_argument);
  ll.fix_exponent = true;
  EXPECT_THROW(fit_curve(x, y, ll), std::invalid_argument);
  FitSettings s;
  s.initial = {1.0, 2.0};
  EXPECT_THROW(fit_curve(x, y, s), std::invalid_argument);
  s.initial = {0.0, 1.0, 9.0};  // c outside [−5, 5]
  EXPECT_THROW(fit_curve(x, y, s), std::invalid_argument);
  s.initial.clear();
  s.exponent_min = 1.0;
  s.exponent_max = 1.0;
  EXPECT_THROW(fit_curve(x, y, s), std::invalid_argument);
  const FitResult f = fit_curve(x, y);
  EXPECT_THROW(f.confidence_band({-1.0}), std::invalid_argument);
  EXPECT_THROW(f.confidence_band({1.0}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace armtune
