// The sample grid and the window helpers shared by compute_metrics and MetricsAccumulator
// (metrics.hpp; method.md §5.1). Private to toolkit/src.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <vector>

namespace armtune::metrics_detail {

// Half-open interval [a, b), s.
struct Interval {
  double a;
  double b;
};

inline double overlap(double a0, double a1, double b0, double b1) {
  return std::max(0.0, std::min(a1, b1) - std::max(a0, b0));
}

// Union of [t_i − before, t_i + after) over the first `count` sorted impact times, as disjoint
// sorted intervals, written into `out` (cleared first; no allocation once its capacity is count).
inline void window_union(const std::vector<double>& times, std::size_t count, double before, double after,
                         std::vector<Interval>& out) {
  out.clear();
  for (std::size_t i = 0; i < count; ++i) {
    const Interval w{times[i] - before, times[i] + after};
    if (!out.empty() && w.a <= out.back().b) {
      out.back().b = std::max(out.back().b, w.b);
    } else {
      out.push_back(w);
    }
  }
}

// The sample grid t_k = k·dt with the pointwise membership rule of metrics.hpp, unbounded: a run
// that is still going has no last sample yet.
struct Grid {
  double dt;
  double eps;

  double t(Eigen::Index k) const { return static_cast<double>(k) * dt; }
  // a <= t_k + ε
  bool at_or_after(Eigen::Index k, double a) const { return t(k) + eps >= a; }
  bool in(Eigen::Index k, double a, double b) const {
    const double tq = t(k) + eps;
    return tq >= a && tq < b;
  }
  // First k >= 0 with a <= t_k + ε (at most 2^52: beyond any run).
  Eigen::Index first_at_or_after(double a) const {
    constexpr double kLast = 4503599627370496.0;  // 2^52, exact as a double and as an index
    double guess = std::ceil((a - eps) / dt);
    guess = std::min(std::max(guess, 0.0), kLast);
    auto k = static_cast<Eigen::Index>(guess);
    const auto last = static_cast<Eigen::Index>(kLast);
    while (k > 0 && at_or_after(k - 1, a)) --k;
    while (k < last && !at_or_after(k, a)) ++k;
    return k;
  }
};

// Compensated (Neumaier) running sum: the sliding window of the moving average adds and removes
// ~10^5 samples, so a plain running sum would drift by more than the chattering it measures.
class CompensatedSum {
 public:
  void add(double x) {
    const double s = sum_ + x;
    if (std::abs(sum_) >= std::abs(x)) {
      comp_ += (sum_ - s) + x;
    } else {
      comp_ += (x - s) + sum_;
    }
    sum_ = s;
  }
  double value() const { return sum_ + comp_; }
  void clear() { sum_ = comp_ = 0.0; }

 private:
  double sum_ = 0.0;
  double comp_ = 0.0;
};

}  // namespace armtune::metrics_detail
