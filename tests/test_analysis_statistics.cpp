// Summaries, Mann–Whitney U, Vargha–Delaney A12 and the t quantile (method.md §8.5–§8.6), against hand
// values, published table values and brute-force enumeration written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <vector>

#include "armtune/analysis/statistics.hpp"

namespace armtune {
namespace {

TEST(AnalysisStatistics, SummaryOfOneToTen) {
  std::vector<double> v = {7, 3, 10, 1, 5, 9, 2, 8, 4, 6};
  const Summary s = summarize(v);
  EXPECT_EQ(s.n, 10u);
  EXPECT_DOUBLE_EQ(s.best, 1.0);
  EXPECT_DOUBLE_EQ(s.worst, 10.0);
  EXPECT_DOUBLE_EQ(s.mean, 5.5);
  EXPECT_DOUBLE_EQ(s.median, 5.5);
  // R: quantile(1:10, c(.25,.75)) = 3.25, 7.75 (type 7).
  EXPECT_DOUBLE_EQ(s.q1, 3.25);
  EXPECT_DOUBLE_EQ(s.q3, 7.75);
  EXPECT_DOUBLE_EQ(s.iqr, 4.5);
  EXPECT_NEAR(s.std, std::sqrt(55.0 / 6.0), 1e-15);  // var = n(n+1)/12 = 110/12
}

TEST(AnalysisStatistics, SummaryEdgeCasesAndErrors) {
  const Summary one = summarize({4.0});
  EXPECT_DOUBLE_EQ(one.median, 4.0);
  EXPECT_DOUBLE_EQ(one.iqr, 0.0);
  EXPECT_TRUE(std::isnan(one.std));
  const Summary odd = summarize({3.0, 1.0, 2.0});  // type 7: q1 = 1.5, q3 = 2.5
  EXPECT_DOUBLE_EQ(odd.q1, 1.5);
  EXPECT_DOUBLE_EQ(odd.median, 2.0);
  EXPECT_DOUBLE_EQ(odd.q3, 2.5);
  EXPECT_DOUBLE_EQ(odd.std, 1.0);
  EXPECT_THROW(summarize({}), std::invalid_argument);
  EXPECT_THROW(summarize({1.0, std::numeric_limits<double>::quiet_NaN()}), std::invalid_argument);
  EXPECT_THROW(summarize({1.0, std::numeric_limits<double>::infinity()}), std::invalid_argument);
}

TEST(AnalysisStatistics, MannWhitneyDisjointTriples) {
  // All 20 = C(6,3) arrangements equally likely; U = 0 only for {1,2,3} → P = 1/20, p = 0.1.
  const MannWhitney r = mann_whitney_u({1, 2, 3}, {4, 5, 6});
  EXPECT_EQ(r.method, "exact");
  EXPECT_DOUBLE_EQ(r.u, 0.0);
  EXPECT_DOUBLE_EQ(r.u_b, 9.0);
  EXPECT_NEAR(r.p_value, 0.1, 1e-15);
  const MannWhitney s = mann_whitney_u({4, 5, 6}, {1, 2, 3});
  EXPECT_DOUBLE_EQ(s.u, 9.0);
  EXPECT_NEAR(s.p_value, 0.1, 1e-15);
  // Interleaved: {1,3,5} vs {2,4,6}: U = 0+1+2 = 3; P(U ≤ 3) = (1+1+2+3)/20 = 7/20 → p = 0.7.
  EXPECT_NEAR(mann_whitney_u({1, 3, 5}, {2, 4, 6}).p_value, 0.7, 1e-15);
}

// Brute force: every choice of which n1 of the N ranks belong to a.
double brute_force_p(int n1, int n2, double u_obs) {
  const int n = n1 + n2;
  std::vector<int> pick(n, 0);
  std::fill(pick.begin(), pick.begin() + n1, 1);
  std::sort(pick.begin(), pick.end());
  long long total = 0, low = 0, high = 0;
  do {
    // U of a: for each a-rank, the b-ranks below it.
    long long u = 0, bs_below = 0;
    for (int k = 0; k < n; ++k) {
      if (pick[k]) {
        u += bs_below;
      } else {
        ++bs_below;
      }
    }
    ++total;
    if (u <= u_obs) ++low;
    if (u >= u_obs) ++high;
  } while (std::next_permutation(pick.begin(), pick.end()));
  return std::min(1.0, 2.0 * std::min(low, high) / static_cast<double>(total));
}

TEST(AnalysisStatistics, MannWhitneyExactMatchesEnumeration) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (auto [n1, n2] : {std::pair{5, 7}, {6, 6}, {8, 4}, {3, 10}, {9, 9}}) {
    for (int rep = 0; rep < 4; ++rep) {
      std::vector<double> a(n1), b(n2);
      for (auto& x : a) x = g(rng) + 0.4 * rep;  // shift so small p-values appear too
      for (auto& x : b) x = g(rng);
      const MannWhitney r = mann_whitney_u(a, b);
      ASSERT_EQ(r.method, "exact");
      EXPECT_NEAR(r.p_value, brute_force_p(n1, n2, r.u), 1e-13) << n1 << "," << n2;
    }
  }
}

TEST(AnalysisStatistics, MannWhitneyExactApproachesNormalForLargeSamples) {
  // n1 = n2 = 50, no ties: the exact and the normal p agree to a few 1e-3.
  std::vector<double> a(50), b(50);
  for (int i = 0; i < 50; ++i) {
    a[i] = 2 * i + (i % 3 == 0 ? 11 : 0) + 0.5;
    b[i] = 2 * i;
  }
  const MannWhitney ex = mann_whitney_u(a, b);
  const MannWhitney no = mann_whitney_u(a, b, MannWhitneyMethod::normal);
  EXPECT_EQ(ex.method, "exact");
  EXPECT_EQ(no.method, "normal");
  EXPECT_DOUBLE_EQ(ex.u, no.u);
  EXPECT_GT(ex.p_value, 0.01);
  EXPECT_LT(ex.p_value, 0.9);
  EXPECT_NEAR(ex.p_value, no.p_value, 5e-3);
  // Beyond exact_max the automatic choice is normal.
  std::vector<double> c(51), d(51);
  for (int i = 0; i < 51; ++i) c[i] = i, d[i] = i + 0.5;
  EXPECT_EQ(mann_whitney_u(c, d).method, "normal");
  EXPECT_EQ(mann_whitney_u(c, d, MannWhitneyMethod::automatic, 60).method, "exact");
}

TEST(AnalysisStatistics, MannWhitneyNormalWithTiesHandComputed) {
  // a = {1,2,2,3}, b = {2,3,4,4,5}. Midranks: 1→1, 2→3, 3→5.5, 4→7.5, 5→9;
  // R_a = 1+3+3+5.5 = 12.5, U = 12.5 − 10 = 2.5. Ties t = 3, 2, 2: Σ(t³−t) = 36.
  // σ² = 20/12·(10 − 36/72) = 95/6; z = (|2.5 − 10| − 0.5)/σ = 7/√(95/6) = 1.7591864148;
  // p = erfc(z/√2) = 0.07854585095.
  const MannWhitney r = mann_whitney_u({1, 2, 2, 3}, {2, 3, 4, 4, 5});
  EXPECT_EQ(r.method, "normal");
  EXPECT_TRUE(r.ties);
  EXPECT_DOUBLE_EQ(r.u, 2.5);
  EXPECT_NEAR(r.z, -1.759186414825121, 1e-12);
  EXPECT_NEAR(r.p_value, 0.0785458509511907, 1e-12);
  EXPECT_THROW(mann_whitney_u({1, 2, 2, 3}, {2, 3}, MannWhitneyMethod::exact),
               std::invalid_argument);
  // All equal: no evidence.
  EXPECT_DOUBLE_EQ(mann_whitney_u({1, 1}, {1, 1, 1}).p_value, 1.0);
  EXPECT_THROW(mann_whitney_u({}, {1.0}), std::invalid_argument);
  EXPECT_THROW(mann_whitney_u({1.0}, {std::numeric_limits<double>::quiet_NaN()}),
               std::invalid_argument);
}

TEST(AnalysisStatistics, VarghaDelaneyA12) {
  EXPECT_DOUBLE_EQ(vargha_delaney_a12({1, 2, 3}, {1, 2, 3}), 0.5);
  EXPECT_DOUBLE_EQ(vargha_delaney_a12({1, 2, 3}, {4, 5, 6}), 0.0);
  EXPECT_DOUBLE_EQ(vargha_delaney_a12({7, 8}, {4, 5, 6}), 1.0);
  // Against the pairwise definition on integer data with many ties.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> u(0, 5);
  for (int rep = 0; rep < 20; ++rep) {
    std::vector<double> a(7 + rep % 5), b(4 + rep % 7);
    for (auto& x : a) x = u(rng);
    for (auto& x : b) x = u(rng);
    double score = 0;
    for (double x : a) {
      for (double y : b) score += x > y ? 1.0 : (x == y ? 0.5 : 0.0);
    }
    EXPECT_NEAR(vargha_delaney_a12(a, b), score / (a.size() * b.size()), 1e-15);
    EXPECT_NEAR(vargha_delaney_a12(a, b) + vargha_delaney_a12(b, a), 1.0, 1e-15);
  }
  EXPECT_THROW(vargha_delaney_a12({}, {1.0}), std::invalid_argument);
}

TEST(AnalysisStatistics, StudentTQuantileTableValues) {
  // Published two-sided 95 % critical values.
  EXPECT_NEAR(student_t_quantile(0.975, 5), 2.570582, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.228139, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.042272, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.995, 3), 5.840909, 1e-6);
  EXPECT_NEAR(student_t_quantile(0.025, 5), -2.570582, 1e-6);
  // Closed forms: ν = 1 (Cauchy) t = tan(π(p − ½)); ν = 2: t = (2p−1)/√(2p(1−p)).
  EXPECT_NEAR(student_t_quantile(0.975, 1), std::tan(M_PI * 0.475), 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 0.95 / std::sqrt(2 * 0.975 * 0.025), 1e-12);
  // ν → ∞: the normal, 1.959963985.
  EXPECT_NEAR(student_t_quantile(0.975, std::numeric_limits<double>::infinity()), 1.959963984540054,
              1e-12);
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-12);
  EXPECT_NEAR(student_t_quantile(0.975, 1e9), 1.959963984540054, 1e-8);
  // Continuity across the switch to the expansion at ν = 1e5.
  EXPECT_NEAR(student_t_quantile(0.975, 99999.0), student_t_quantile(0.975, 100001.0), 1e-9);
  EXPECT_GT(student_t_quantile(0.975, 1e5), 1.959963984540054);
  EXPECT_THROW(student_t_quantile(1.0, 5), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.5, 0.0), std::invalid_argument);
}

TEST(AnalysisStatistics, StudentTCdfClosedForms) {
  for (double t = -20; t <= 20; t += 0.37) {
    EXPECT_NEAR(student_t_cdf(t, 1), 0.5 + std::atan(t) / M_PI, 1e-13) << t;
    EXPECT_NEAR(student_t_cdf(t, 2), 0.5 + t / (2 * std::sqrt(2 + t * t)), 1e-13) << t;
    EXPECT_NEAR(student_t_cdf(t, 7) + student_t_cdf(-t, 7), 1.0, 1e-14);
    EXPECT_NEAR(student_t_quantile(student_t_cdf(t, 7), 7), t, 1e-9 * (1 + std::fabs(t)));
  }
  // I_x(a, 1) = x^a and I_x(1, b) = 1 − (1−x)^b.
  EXPECT_NEAR(regularized_incomplete_beta(3.5, 1.0, 0.3), std::pow(0.3, 3.5), 1e-15);
  EXPECT_NEAR(regularized_incomplete_beta(1.0, 2.5, 0.8), 1 - std::pow(0.2, 2.5), 1e-15);
  EXPECT_THROW(regularized_incomplete_beta(1.0, 2.0, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace armtune
