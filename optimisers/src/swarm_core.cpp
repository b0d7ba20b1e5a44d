#include "armtune/optimisers/swarm_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "armtune/optimisers/batch_evaluator.hpp"

namespace armtune {

double swarm_diversity(const double* positions, std::size_t n, std::size_t d) {
  if (n == 0) return 0.0;
  double total = 0.0;
  for (std::size_t k = 0; k < d; ++k) {
    double mean = 0.0;
    for (std::size_t i = 0; i < n; ++i) mean += positions[i * d + k];
    mean /= static_cast<double>(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double dev = positions[i * d + k] - mean;
      total += dev * dev;
    }
  }
  return total / static_cast<double>(n);
}

void handle_bounds(double& x, double& v, BoundHandling handling) {
  if (x >= 0.0 && x <= 1.0) return;
  if (handling == BoundHandling::clamp || !std::isfinite(x)) {
    x = std::clamp(x, 0.0, 1.0);
    v = 0.0;
    return;
  }
  // Mirror at the violated face until inside; a step is at most ~1.5 box widths (a DE move),
  // so this loops once or twice.
  while (x < 0.0 || x > 1.0) {
    x = x < 0.0 ? -x : 2.0 - x;
    v = -v;
  }
}

double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

std::size_t uniform_index(std::mt19937_64& rng, std::size_t n) {
  // Rejection keeps the draw unbiased: accept only below the largest multiple of n.
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % range;
  for (;;) {
    const std::uint64_t r = rng();
    if (r < limit) return static_cast<std::size_t>(r % range);
  }
}

OptimizationResult run_swarm(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                             const IterationCallback& cb, const SwarmSettings& config, const SwarmPlanner& planner,
                             const DeMutation& mutation) {
  stop.validate();
  const RunClock clock;
  const std::size_t n = config.swarm_size;
  const std::size_t d = objective.dimension();
  if (d == 0) throw std::invalid_argument("objective dimension must be >= 1");
  if (n == 0) throw std::invalid_argument("swarm_size must be >= 1");
  const double inf = std::numeric_limits<double>::infinity();
  const double vmax = config.velocity_clamp;

  std::mt19937_64 rng(seed);
  BatchEvaluator evaluator(objective, config.threads);

  std::vector<double> x(n * d), v(n * d), pbest_x(n * d), snapshot(n * d);
  std::vector<double> pbest_f(n, inf), bounds(n, inf);
  std::vector<Evaluation> results(n);
  std::vector<std::size_t> order(n);
  std::vector<char> mutate_flag(n, 0);

  for (double& xi : x) xi = uniform01(rng);
  for (double& vi : v) vi = (uniform01(rng) - 0.5) * vmax;

  OptimizationResult result;
  std::size_t evaluations = 0;
  std::size_t gbest = 0;
  double gbest_f = inf;

  auto update_best = [&](std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      const Evaluation& e = results[i];
      if (!e.truncated && e.value < pbest_f[i]) {
        pbest_f[i] = e.value;
        std::copy_n(&x[i * d], d, &pbest_x[i * d]);
      }
    }
    bool improved = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (pbest_f[i] < gbest_f) {
        gbest_f = pbest_f[i];
        gbest = i;
        improved = true;
      }
    }
    return improved;
  };

  auto make_record = [&](std::size_t iteration, double d_hat) {
    IterationRecord rec;
    rec.iteration = iteration;
    rec.evaluations = evaluations;
    rec.best = gbest_f;
    double sum = 0.0;
    std::size_t finite = 0;
    for (double f : pbest_f) {
      if (f < inf) {
        sum += f;
        ++finite;
      }
    }
    rec.mean = finite > 0 ? sum / static_cast<double>(finite) : inf;
    rec.diversity = d_hat;
    return rec;
  };

  auto finish_record = [&](IterationRecord rec) {
    rec.wall_seconds = clock.seconds();
    result.log.push_back(rec);
    if (cb) cb(result.log.back());
  };

  // Iteration 0: the initial population, evaluated exactly.
  const std::size_t first = std::min(n, stop.max_evaluations);
  evaluator.evaluate(x.data(), bounds.data(), first, results.data());
  evaluations += first;
  update_best(first);
  double d_max = swarm_diversity(x.data(), n, d);
  finish_record(make_record(0, d_max > 0.0 ? 1.0 : 0.0));

  const std::size_t planned = std::max<std::size_t>(
      1, std::min(stop.max_iterations, stop.max_evaluations > n ? (stop.max_evaluations - n + n - 1) / n : 0));
  const std::size_t mutate_count = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::lround(mutation.mutate_fraction * static_cast<double>(n))), 1, n);

  std::size_t stall = 0;       // c, reset by the DE move
  std::size_t no_improve = 0;  // for the stall_iterations criterion, never reset by DE
  std::size_t iteration = 0;
  auto stop_reason = [&] { return reached_stop(stop, {gbest_f, evaluations, iteration, true, no_improve}, clock); };

  const char* reason = stop_reason();
  while (reason == nullptr) {
    ++iteration;
    const double div = swarm_diversity(x.data(), n, d);
    d_max = std::max(d_max, div);
    const double d_hat = d_max > 0.0 ? div / d_max : 0.0;
    const SwarmMove move = planner(SwarmStatus{iteration, planned, d_hat, stall});
    const std::size_t active = std::min(n, stop.max_evaluations - evaluations);

    std::fill(mutate_flag.begin(), mutate_flag.end(), 0);
    std::size_t mutated = 0;
    if (move.mutate && n >= 4) {
      std::iota(order.begin(), order.end(), std::size_t{0});
      // Worst first: higher pbest cost, ties broken towards the higher index.
      std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return pbest_f[a] != pbest_f[b] ? pbest_f[a] > pbest_f[b] : a > b;
      });
      for (std::size_t k = 0; k < mutate_count; ++k) {
        if (order[k] < active) {
          mutate_flag[order[k]] = 1;
          ++mutated;
        }
      }
      snapshot = x;
      stall = 0;
    }

    const double* g = &pbest_x[gbest * d];
    for (std::size_t i = 0; i < active; ++i) {
      double* xi = &x[i * d];
      double* vi = &v[i * d];
      if (mutate_flag[i]) {
        // Uniform over the swarm, redrawn until distinct from i and the earlier picks.
        auto draw_other = [&](std::size_t e1, std::size_t e2, std::size_t e3) {
          std::size_t r;
          do {
            r = uniform_index(rng, n);
          } while (r == e1 || r == e2 || r == e3);
          return r;
        };
        const std::size_t r1 = draw_other(i, i, i);
        const std::size_t r2 = draw_other(i, r1, r1);
        const std::size_t r3 = draw_other(i, r1, r2);
        const double* a = &snapshot[r1 * d];
        const double* b = &snapshot[r2 * d];
        const double* c = &snapshot[r3 * d];
        for (std::size_t k = 0; k < d; ++k) {
          xi[k] = a[k] + mutation.de_F * (b[k] - c[k]);
          vi[k] = 0.0;
          handle_bounds(xi[k], vi[k], config.bound_handling);
        }
        continue;
      }
      const double* p = &pbest_x[i * d];
      for (std::size_t k = 0; k < d; ++k) {
        const double r1 = uniform01(rng);
        const double r2 = uniform01(rng);
        double vk = move.w * vi[k] + move.c1 * r1 * (p[k] - xi[k]) + move.c2 * r2 * (g[k] - xi[k]);
        vk = std::clamp(vk, -vmax, vmax);
        xi[k] += vk;
        handle_bounds(xi[k], vk, config.bound_handling);
        vi[k] = vk;
      }
    }

    for (std::size_t i = 0; i < active; ++i) bounds[i] = config.early_termination ? pbest_f[i] : inf;
    evaluator.evaluate(x.data(), bounds.data(), active, results.data());
    evaluations += active;
    if (update_best(active)) {
      stall = 0;
      no_improve = 0;
    } else {
      ++stall;
      ++no_improve;
    }

    IterationRecord rec = make_record(iteration, d_hat);
    rec.state = move.state;
    rec.w = move.w;
    rec.c1 = move.c1;
    rec.c2 = move.c2;
    rec.mutated = mutated;
    finish_record(rec);
    reason = stop_reason();
  }

  result.best_x.assign(pbest_x.begin() + static_cast<std::ptrdiff_t>(gbest * d),
                       pbest_x.begin() + static_cast<std::ptrdiff_t>((gbest + 1) * d));
  result.best_value = gbest_f;
  result.evaluations = evaluations;
  result.iterations = iteration;
  result.stop_reason = reason;
  result.wall_seconds = clock.seconds();
  return result;
}

}  // namespace armtune
