// Statistics of the optimiser study (method.md §8.5–§8.6) and the distribution
// functions the curve fits need (Student t quantiles for confidence bands).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace armtune {

// Five-number-plus summary of a sample (e.g. the best costs of K seeded runs).
// Quantiles are R's type 7 (linear interpolation between order statistics: with the sorted
// sample x_0..x_{n−1}, Q(p) = x_⌊h⌋ + (h − ⌊h⌋)(x_⌊h⌋+1 − x_⌊h⌋), h = (n − 1)p), which is also
// numpy's and Excel's default.
struct Summary {
  std::size_t n = 0;
  double best = 0.0;    // minimum (costs are minimised)
  double q1 = 0.0;      // 25 % quantile
  double median = 0.0;  // 50 % quantile
  double mean = 0.0;
  double std = 0.0;    // sample standard deviation (n − 1); NaN when n = 1
  double q3 = 0.0;     // 75 % quantile
  double iqr = 0.0;    // q3 − q1
  double worst = 0.0;  // maximum
};
// Throws std::invalid_argument for an empty sample or a non-finite value.
Summary summarize(std::vector<double> values);
// Type-7 quantile of an ascending-sorted, non-empty sample, p in [0, 1].
double quantile_type7(const std::vector<double>& sorted, double p);

// Mann–Whitney U (Wilcoxon rank-sum) test, two-sided.
enum class MannWhitneyMethod {
  automatic,  // exact when there are no ties and n1, n2 ≤ exact_max, else normal
  exact,      // the exact null distribution of U; throws std::invalid_argument if ties
  normal      // normal approximation with tie and continuity corrections
};
struct MannWhitney {
  std::size_t n1 = 0, n2 = 0;
  // U of the first sample: #{(i,j): a_i > b_j} + ½ #{(i,j): a_i = b_j}; u_b = n1·n2 − u.
  double u = 0.0;
  double u_b = 0.0;
  // Two-sided p-value. exact: min(1, 2·P(U ≤ min(u, u_b))) under H0 (the null distribution
  // is symmetric). normal: erfc(|z|/√2) with z below.
  double p_value = 1.0;
  // normal: (U − n1n2/2 ∓ ½)/σ (continuity correction towards the mean, 0 if within ½),
  // σ² = n1n2/12·((N+1) − Σ(t³−t)/(N(N−1))) over tie groups of size t; exact: NaN.
  double z = 0.0;
  bool ties = false;   // any value shared by two observations (within or across samples)
  std::string method;  // "exact" or "normal"
};
// Throws std::invalid_argument if a sample is empty or holds a non-finite value.
// exact_max: the largest n1 and n2 for which `automatic` uses the exact distribution (≥ 1;
// the exact computation costs about n1²·n2² additions).
MannWhitney mann_whitney_u(const std::vector<double>& a, const std::vector<double>& b,
                           MannWhitneyMethod method = MannWhitneyMethod::automatic,
                           std::size_t exact_max = 50);

// Vargha–Delaney A12 = P(A > B) + ½ P(A = B) for one draw from each sample (= U_a/(n1·n2)).
// In the optimiser study a = an optimiser's best costs, b = ASPSO's: costs are minimised, so
// A12 > 0.5 means the optimiser tends to end with HIGHER (worse) cost than ASPSO, A12 < 0.5
// that it tends to beat ASPSO, 0.5 no tendency. Same errors as mann_whitney_u.
double vargha_delaney_a12(const std::vector<double>& a, const std::vector<double>& b);

// Standard normal CDF and quantile (p in (0,1); throws std::invalid_argument otherwise).
double normal_cdf(double z);
double normal_quantile(double p);
// Regularised incomplete beta I_x(a, b), a, b > 0, x in [0, 1] (continued fraction).
double regularized_incomplete_beta(double a, double b, double x);
// Student t with `dof` > 0 degrees of freedom (may be +inf: the normal). CDF and quantile
// (p in (0,1)). Throw std::invalid_argument for bad arguments.
double student_t_cdf(double t, double dof);
double student_t_quantile(double p, double dof);

}  // namespace armtune
