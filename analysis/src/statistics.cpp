// Sample summaries, Mann–Whitney U, Vargha–Delaney A12, normal and Student t distribution
// functions (method.md §8.3, §8.5–§8.6). See statistics.hpp.
#include "armtune/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace armtune {
namespace {

void require_sample(const char* where, const char* name, const std::vector<double>& v) {
  if (v.empty()) {
    throw std::invalid_argument(std::string(where) + ": sample " + name + " is empty");
  }
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) {
      throw std::invalid_argument(std::string(where) + ": sample " + name + "[" +
                                  std::to_string(i) + "] is not finite");
    }
  }
}

// Midranks of a ∪ b: the rank sum of a and the tie term Σ(t³ − t).
struct Ranks {
  double rank_sum_a = 0.0;
  double tie_term = 0.0;
  bool ties = false;
};
Ranks rank_samples(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<std::pair<double, int>> all;
  all.reserve(a.size() + b.size());
  for (double x : a) all.emplace_back(x, 0);
  for (double x : b) all.emplace_back(x, 1);
  std::sort(all.begin(), all.end());
  Ranks r;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j + 1 < all.size() && all[j + 1].first == all[i].first) ++j;
    const double midrank = 0.5 * static_cast<double>(i + j) + 1.0;  // 1-based ranks i+1..j+1
    const double t = static_cast<double>(j - i + 1);
    if (t > 1.0) {
      r.ties = true;
      r.tie_term += t * t * t - t;
    }
    for (std::size_t k = i; k <= j; ++k) {
      if (all[k].second == 0) r.rank_sum_a += midrank;
    }
    i = j + 1;
  }
  return r;
}

// P(U ≤ u) under H0 for U = #{a_i > b_j}, no ties. Counts of arrangements by the recursion on
// the largest observation: f(i, j, u) = f(i−1, j, u−j) [it is an a, beating all j b's]
// + f(i, j−1, u) [it is a b]. Only additions, so no cancellation; counts stay below
// C(n1+n2, n1) ≤ 1e30 for n ≤ 100, well inside double's range.
double exact_u_cdf(std::size_t n1, std::size_t n2, long long u) {
  const std::size_t umax = n1 * n2;
  if (u < 0) return 0.0;
  if (static_cast<std::size_t>(u) >= umax) return 1.0;
  const std::size_t w = umax + 1;
  std::vector<double> f((n1 + 1) * w, 0.0);              // f[i·w + u] for the current j
  for (std::size_t i = 0; i <= n1; ++i) f[i * w] = 1.0;  // j = 0: one arrangement, U = 0
  for (std::size_t j = 1; j <= n2; ++j) {
    // In place: row i still holds f(i, j−1, ·); row i−1 already holds f(i−1, j, ·).
    for (std::size_t i = 1; i <= n1; ++i) {
      double* row = &f[i * w];
      const double* prev = &f[(i - 1) * w];
      const std::size_t top = i * j;  // U ≤ i·j
      for (std::size_t v = top + 1; v-- > j;) row[v] += prev[v - j];
    }
  }
  const double* dist = &f[n1 * w];
  double total = 0.0, below = 0.0;
  for (std::size_t v = 0; v <= umax; ++v) {
    total += dist[v];
    if (static_cast<long long>(v) <= u) below += dist[v];
  }
  return below / total;
}

// Upper tail of the standard normal, accurate far out.
double normal_upper(double z) { return 0.5 * std::erfc(z / std::sqrt(2.0)); }

// I_x(a, b) by the continued fraction, valid (fast) for x < (a+1)/(a+b+2); y = 1 − x given
// separately so that callers near x = 1 keep precision.
double ibeta_cf(double a, double b, double x, double y) {
  const double tiny = 1e-300, eps = 1e-16;
  const double log_front =
      std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log(y);
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double md = m;
    // Even term d_{2m} = m(b−m)x / ((a+2m−1)(a+2m)).
    double num = md * (b - md) * x / ((a + 2 * md - 1) * (a + 2 * md));
    d = 1.0 + num * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    h *= d * c;
    // Odd term d_{2m+1} = −(a+m)(a+b+m)x / ((a+2m)(a+2m+1)).
    num = -(a + md) * (a + b + md) * x / ((a + 2 * md) * (a + 2 * md + 1));
    d = 1.0 + num * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1.0 + num / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < eps) break;
  }
  return std::exp(log_front) * h / a;
}

double ibeta(double a, double b, double x, double y) {
  if (x <= 0.0) return 0.0;
  if (y <= 0.0) return 1.0;
  if (x < (a + 1.0) / (a + b + 2.0)) return ibeta_cf(a, b, x, y);
  return 1.0 - ibeta_cf(b, a, y, x);
}

// P(T > t) for t ≥ 0.
double t_upper(double t, double dof) {
  if (std::isinf(dof)) return normal_upper(t);
  const double t2 = t * t;
  // P(|T| > t) = I_{ν/(ν+t²)}(ν/2, ½).
  return 0.5 * ibeta(0.5 * dof, 0.5, dof / (dof + t2), t2 / (dof + t2));
}

// Smallest-width bisection for a decreasing tail(x) = q, x ≥ 0.
template <class F>
double solve_upper(F&& tail, double q) {
  double lo = 0.0, hi = 1.0;
  while (tail(hi) > q && hi < 1e300) {
    lo = hi;
    hi *= 2.0;
  }
  for (int it = 0; it < 2000 && hi - lo > 4 * std::numeric_limits<double>::epsilon() * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (tail(mid) > q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double quantile_type7(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("quantile_type7: empty sample");
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("quantile_type7: p must be in [0, 1]");
  const double h = (static_cast<double>(sorted.size()) - 1.0) * p;
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

Summary summarize(std::vector<double> values) {
  require_sample("summarize", "values", values);
  std::sort(values.begin(), values.end());
  Summary s;
  s.n = values.size();
  s.best = values.front();
  s.worst = values.back();
  s.q1 = quantile_type7(values, 0.25);
  s.median = quantile_type7(values, 0.5);
  s.q3 = quantile_type7(values, 0.75);
  s.iqr = s.q3 - s.q1;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) {
    s.std = std::numeric_limits<double>::quiet_NaN();
  } else {
    double ss = 0.0;  // two-pass: no cancellation
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.std = std::sqrt(ss / static_cast<double>(s.n - 1));
  }
  return s;
}

MannWhitney mann_whitney_u(const std::vector<double>& a, const std::vector<double>& b,
                           MannWhitneyMethod method, std::size_t exact_max) {
  require_sample("mann_whitney_u", "a", a);
  require_sample("mann_whitney_u", "b", b);
  if (exact_max < 1) throw std::invalid_argument("mann_whitney_u: exact_max must be >= 1");
  MannWhitney r;
  r.n1 = a.size();
  r.n2 = b.size();
  const double n1 = static_cast<double>(r.n1), n2 = static_cast<double>(r.n2);
  const Ranks ranks = rank_samples(a, b);
  r.ties = ranks.ties;
  r.u = ranks.rank_sum_a - n1 * (n1 + 1.0) / 2.0;
  r.u_b = n1 * n2 - r.u;

  bool exact = false;
  switch (method) {
    case MannWhitneyMethod::automatic:
      exact = !r.ties && r.n1 <= exact_max && r.n2 <= exact_max;
      break;
    case MannWhitneyMethod::exact:
      if (r.ties) {
        throw std::invalid_argument(
            "mann_whitney_u: the exact method needs samples without ties; use normal");
      }
      exact = true;
      break;
    case MannWhitneyMethod::normal:
      exact = false;
      break;
  }
  if (exact) {
    r.method = "exact";
    r.z = std::numeric_limits<double>::quiet_NaN();
    const long long umin = std::llround(std::min(r.u, r.u_b));
    r.p_value = std::min(1.0, 2.0 * exact_u_cdf(r.n1, r.n2, umin));
    return r;
  }
  r.method = "normal";
  const double n = n1 + n2, mean = n1 * n2 / 2.0;
  const double var = n1 * n2 / 12.0 * ((n + 1.0) - ranks.tie_term / (n * (n - 1.0)));
  if (!(var > 0.0)) {  // every observation equal: no evidence either way
    r.z = 0.0;
    r.p_value = 1.0;
    return r;
  }
  const double dev = std::max(std::fabs(r.u - mean) - 0.5, 0.0);
  r.z = std::copysign(dev / std::sqrt(var), r.u - mean);
  r.p_value = std::min(1.0, std::erfc(std::fabs(r.z) / std::sqrt(2.0)));
  return r;
}

double vargha_delaney_a12(const std::vector<double>& a, const std::vector<double>& b) {
  require_sample("vargha_delaney_a12", "a", a);
  require_sample("vargha_delaney_a12", "b", b);
  const double n1 = static_cast<double>(a.size()), n2 = static_cast<double>(b.size());
  const Ranks r = rank_samples(a, b);
  return (r.rank_sum_a - n1 * (n1 + 1.0) / 2.0) / (n1 * n2);
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

double normal_quantile(double p) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("normal_quantile: p must be in (0, 1)");
  if (p == 0.5) return 0.0;
  if (p > 0.5) return solve_upper(normal_upper, 1.0 - p);
  return -solve_upper(normal_upper, p);
}

double regularized_incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0 && b > 0.0 && std::isfinite(a) && std::isfinite(b))) {
    throw std::invalid_argument("regularized_incomplete_beta: a and b must be finite and > 0");
  }
  if (!(x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument("regularized_incomplete_beta: x must be in [0, 1]");
  }
  return ibeta(a, b, x, 1.0 - x);
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("student_t_cdf: dof must be > 0");
  if (std::isnan(t)) throw std::invalid_argument("student_t_cdf: t is NaN");
  return t >= 0.0 ? 1.0 - t_upper(t, dof) : t_upper(-t, dof);
}

double student_t_quantile(double p, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("student_t_quantile: dof must be > 0");
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("student_t_quantile: p must be in (0, 1)");
  }
  if (p == 0.5) return 0.0;
  const double q = p > 0.5 ? 1.0 - p : p;  // upper-tail probability of |t|
  double t;
  if (dof > 1e5) {
    // Cornish–Fisher expansion in 1/ν about the normal quantile (Abramowitz & Stegun
    // 26.7.5); the next term is O(ν⁻⁴), below 1e-19 here.
    const double z = solve_upper(normal_upper, q), z2 = z * z;
    const double g1 = (z2 + 1.0) * z / 4.0;
    const double g2 = ((5.0 * z2 + 16.0) * z2 + 3.0) * z / 96.0;
    const double g3 = (((3.0 * z2 + 19.0) * z2 + 17.0) * z2 - 15.0) * z / 384.0;
    t = z + (g1 + (g2 + g3 / dof) / dof) / dof;
    if (std::isinf(dof)) t = z;
  } else {
    t = solve_upper([dof](double x) { return t_upper(x, dof); }, q);
  }
  return p > 0.5 ? t : -t;
}

}  // namespace armtune
