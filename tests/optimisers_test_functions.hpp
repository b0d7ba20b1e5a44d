// Reference problems for the optimiser tests (method.md §7): classic test functions mapped from the
// normalised box [0,1]^D to their usual domains, with known minima (0 at the optimum).
#pragma once

#include <atomic>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "armtune/toolkit/objective.hpp"

namespace armtune::testing {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kE = 2.71828182845904523536;

enum class TestFunction { sphere, rosenbrock, rastrigin, ackley };

inline const char* to_string(TestFunction f) {
  switch (f) {
    case TestFunction::sphere:
      return "sphere";
    case TestFunction::rosenbrock:
      return "rosenbrock";
    case TestFunction::rastrigin:
      return "rastrigin";
    case TestFunction::ackley:
      return "ackley";
  }
  return "?";
}

// Usual domains: sphere and Rastrigin [−5.12, 5.12], Rosenbrock [−5, 10], Ackley
// [−32.768, 32.768]; the optimum z* = 0 (Rosenbrock z* = 1) sits at `shift` + z* in physical
// units, so shift = 0 is the textbook function (optimum at the box centre for three of them).
class MappedFunction : public Objective {
 public:
  MappedFunction(TestFunction f, std::size_t dimension, std::size_t workers = 1, double shift = 0.0)
      : f_(f), d_(dimension), workers_(workers), shift_(shift) {
    switch (f) {
      case TestFunction::sphere:
      case TestFunction::rastrigin:
        lo_ = -5.12, hi_ = 5.12;
        break;
      case TestFunction::rosenbrock:
        lo_ = -5.0, hi_ = 10.0;
        break;
      case TestFunction::ackley:
        lo_ = -32.768, hi_ = 32.768;
        break;
    }
  }
  std::size_t dimension() const override { return d_; }
  std::size_t max_workers() const override { return workers_; }

  // Sphere, Rosenbrock and Rastrigin are sums of non-negative terms: they are accumulated one
  // term at a time and stop once the partial sum exceeds `bound` (returning it, truncated) —
  // an honest bound (method.md §6.3). Ackley is not such a sum and ignores the bound.
  Evaluation evaluate(const double* x, double bound, std::size_t worker) const override {
    calls_.fetch_add(1, std::memory_order_relaxed);
    if (worker >= workers_) worker_error_ = true;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      workers_seen_.insert(worker);
    }
    std::vector<double> z(d_);
    for (std::size_t k = 0; k < d_; ++k) {
      if (!(x[k] >= 0.0 && x[k] <= 1.0)) out_of_box_ = true;
      z[k] = lo_ + (hi_ - lo_) * x[k] - shift_;
    }
    Evaluation e;
    if (f_ == TestFunction::ackley) {
      double s2 = 0.0, sc = 0.0;
      for (double zk : z) {
        s2 += zk * zk;
        sc += std::cos(2.0 * kPi * zk);
      }
      const double n = static_cast<double>(d_);
      e.value = -20.0 * std::exp(-0.2 * std::sqrt(s2 / n)) - std::exp(sc / n) + 20.0 + kE;
      terms_.fetch_add(d_, std::memory_order_relaxed);
      return e;
    }
    const std::size_t count = f_ == TestFunction::rosenbrock ? d_ - 1 : d_;
    double sum = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      sum += term(z, k);
      terms_.fetch_add(1, std::memory_order_relaxed);
      if (sum > bound) {
        e.value = sum;
        e.truncated = true;
        return e;
      }
    }
    e.value = sum;
    return e;
  }

  std::size_t calls() const { return calls_.load(); }
  std::size_t terms() const { return terms_.load(); }
  bool out_of_box() const { return out_of_box_.load(); }
  bool worker_error() const { return worker_error_.load(); }
  std::set<std::size_t> workers_seen() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return workers_seen_;
  }

 private:
  double term(const std::vector<double>& z, std::size_t k) const {
    switch (f_) {
      case TestFunction::sphere:
        return z[k] * z[k];
      case TestFunction::rastrigin:
        return 10.0 + z[k] * z[k] - 10.0 * std::cos(2.0 * kPi * z[k]);
      case TestFunction::rosenbrock: {
        const double a = z[k + 1] - z[k] * z[k], b = 1.0 - z[k];
        return 100.0 * a * a + b * b;
      }
      case TestFunction::ackley:
        break;
    }
    return 0.0;
  }

  TestFunction f_;
  std::size_t d_, workers_;
  double shift_, lo_ = 0.0, hi_ = 1.0;
  mutable std::atomic<std::size_t> calls_{0}, terms_{0};
  mutable std::atomic<bool> out_of_box_{false}, worker_error_{false};
  mutable std::mutex mutex_;
  mutable std::set<std::size_t> workers_seen_;
};

// Any cost given as a function of the normalised point (for constructed landscapes).
class LambdaObjective : public Objective {
 public:
  LambdaObjective(std::size_t dimension, std::function<double(const double*)> f, std::size_t workers = 1)
      : d_(dimension), workers_(workers), f_(std::move(f)) {}
  std::size_t dimension() const override { return d_; }
  std::size_t max_workers() const override { return workers_; }
  Evaluation evaluate(const double* x, double, std::size_t) const override {
    calls_.fetch_add(1, std::memory_order_relaxed);
    return {f_(x), false};
  }
  std::size_t calls() const { return calls_.load(); }

 private:
  std::size_t d_, workers_;
  std::function<double(const double*)> f_;
  mutable std::atomic<std::size_t> calls_{0};
};

}  // namespace armtune::testing
