#include "armtune/optimisers/swarm_core.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "armtune/optimisers/batch_evaluator.hpp"
#include "armtune/optimisers/run_control.hpp"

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

namespace {

// The loop of swarm_core.hpp with its state in one SwarmCheckpoint, so that a checkpoint is a
// copy of it and a resumed run continues from the very bits it stopped at (method.md §7.7).
class SwarmLoop {
 public:
  SwarmLoop(const Objective& objective, const StopCriteria& stop, const IterationCallback& cb,
            const SwarmSettings& config, const SwarmPlanner& planner, const DeMutation& mutation,
            const RunControl* control)
      : stop_(stop),
        cb_(cb),
        config_(config),
        planner_(planner),
        mutation_(mutation),
        control_(control ? *control : kNoControl),
        n_(config.swarm_size),
        d_(objective.dimension()),
        clock_(control_.resume && !control_.resume_log.empty() ? control_.resume_log.back().wall_seconds : 0.0),
        evaluator_(objective, config.threads),
        bounds_(n_, kInf),
        results_(n_),
        order_(n_),
        mutate_flag_(n_, 0) {
    planned_ = std::max<std::size_t>(
        1, std::min(stop.max_iterations, stop.max_evaluations > n_ ? (stop.max_evaluations - n_ + n_ - 1) / n_ : 0));
    mutate_count_ = std::clamp<std::size_t>(
        static_cast<std::size_t>(std::lround(mutation.mutate_fraction * static_cast<double>(n_))), 1, n_);
  }

  // Iteration 0 from `seed`, or the state of control->resume; then iterations until a stop.
  OptimizationResult run(std::uint64_t seed) {
    if (control_.resume) {
      restore(*control_.resume);
    } else {
      start(seed);
    }
    const char* reason = boundary();
    while (reason == nullptr) {
      iterate();
      reason = boundary();
    }
    OptimizationResult result;
    result.log = std::move(log_);
    const auto g = s_.pbest_x.begin() + static_cast<std::ptrdiff_t>(s_.gbest * d_);
    result.best_x.assign(g, g + static_cast<std::ptrdiff_t>(d_));
    result.best_value = s_.gbest_f;
    result.evaluations = s_.evaluations;
    result.iterations = s_.iteration;
    result.stop_reason = reason;
    result.wall_seconds = clock_.seconds();
    return result;
  }

 private:
  static inline const RunControl kNoControl{};
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  void start(std::uint64_t seed) {
    rng_.seed(seed);
    s_.x.resize(n_ * d_);
    s_.v.resize(n_ * d_);
    s_.pbest_x.assign(n_ * d_, 0.0);
    s_.pbest_f.assign(n_, kInf);
    for (double& xi : s_.x) xi = uniform01(rng_);
    for (double& vi : s_.v) vi = (uniform01(rng_) - 0.5) * config_.velocity_clamp;
    // Iteration 0: the initial population, evaluated exactly.
    const std::size_t first = std::min(n_, stop_.max_evaluations);
    evaluator_.evaluate(s_.x.data(), bounds_.data(), first, results_.data());
    s_.evaluations += first;
    update_best(first);
    s_.d_max = swarm_diversity(s_.x.data(), n_, d_);
    finish_record(make_record(0, s_.d_max > 0.0 ? 1.0 : 0.0));
  }

  void restore(const SwarmCheckpoint& c) {
    if (c.x.size() != n_ * d_ || c.v.size() != n_ * d_ || c.pbest_x.size() != n_ * d_ || c.pbest_f.size() != n_ ||
        c.gbest >= n_ || control_.resume_log.size() != c.iteration + 1)
      throw std::invalid_argument("swarm checkpoint: its sizes do not match this swarm (" + std::to_string(n_) +
                                  " particles of dimension " + std::to_string(d_) + ")");
    s_ = c;
    std::istringstream in(c.rng);
    in >> rng_;
    if (!in) throw std::invalid_argument("swarm checkpoint: unreadable random generator state");
    log_ = control_.resume_log;
  }

  // The end of an iteration: stop criteria, then an interrupt request, then the checkpoint.
  const char* boundary() {
    const char* reason = reached_stop(stop_, {s_.gbest_f, s_.evaluations, s_.iteration, true, s_.no_improve}, clock_);
    if (reason == nullptr && control_.stop_requested && control_.stop_requested()) reason = kInterruptedReason;
    if (control_.checkpoint) {
      std::ostringstream out;
      out << rng_;
      s_.rng = out.str();
      control_.checkpoint(s_, log_, reason);
    }
    return reason;
  }

  bool update_best(std::size_t count) {
    for (std::size_t i = 0; i < count; ++i) {
      const Evaluation& e = results_[i];
      if (!e.truncated && e.value < s_.pbest_f[i]) {
        s_.pbest_f[i] = e.value;
        std::copy_n(&s_.x[i * d_], d_, &s_.pbest_x[i * d_]);
      }
    }
    bool improved = false;
    for (std::size_t i = 0; i < n_; ++i) {
      if (s_.pbest_f[i] < s_.gbest_f) {
        s_.gbest_f = s_.pbest_f[i];
        s_.gbest = i;
        improved = true;
      }
    }
    return improved;
  }

  IterationRecord make_record(std::size_t iteration, double d_hat) const {
    IterationRecord rec;
    rec.iteration = iteration;
    rec.evaluations = s_.evaluations;
    rec.best = s_.gbest_f;
    double sum = 0.0;
    std::size_t finite = 0;
    for (double f : s_.pbest_f) {
      if (f < kInf) {
        sum += f;
        ++finite;
      }
    }
    rec.mean = finite > 0 ? sum / static_cast<double>(finite) : kInf;
    rec.diversity = d_hat;
    return rec;
  }

  void finish_record(IterationRecord rec) {
    rec.wall_seconds = clock_.seconds();
    log_.push_back(rec);
    if (cb_) cb_(log_.back());
  }

  // Marks the worst particles (by pbest cost) that move in this iteration for the DE move.
  std::size_t choose_mutants(std::size_t active) {
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    // Worst first: higher pbest cost, ties broken towards the higher index.
    std::sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) {
      return s_.pbest_f[a] != s_.pbest_f[b] ? s_.pbest_f[a] > s_.pbest_f[b] : a > b;
    });
    std::size_t mutated = 0;
    for (std::size_t k = 0; k < mutate_count_; ++k) {
      if (order_[k] < active) {
        mutate_flag_[order_[k]] = 1;
        ++mutated;
      }
    }
    snapshot_ = s_.x;
    s_.stall = 0;
    return mutated;
  }

  // DE/rand/1 on particle i from the positions before this move (snapshot_).
  void mutate(std::size_t i) {
    // Uniform over the swarm, redrawn until distinct from i and the earlier picks.
    auto draw_other = [&](std::size_t e1, std::size_t e2, std::size_t e3) {
      std::size_t r;
      do {
        r = uniform_index(rng_, n_);
      } while (r == e1 || r == e2 || r == e3);
      return r;
    };
    const std::size_t r1 = draw_other(i, i, i);
    const std::size_t r2 = draw_other(i, r1, r1);
    const std::size_t r3 = draw_other(i, r1, r2);
    const double* a = &snapshot_[r1 * d_];
    const double* b = &snapshot_[r2 * d_];
    const double* c = &snapshot_[r3 * d_];
    double* xi = &s_.x[i * d_];
    double* vi = &s_.v[i * d_];
    for (std::size_t k = 0; k < d_; ++k) {
      xi[k] = a[k] + mutation_.de_F * (b[k] - c[k]);
      vi[k] = 0.0;
      handle_bounds(xi[k], vi[k], config_.bound_handling);
    }
  }

  // The velocity update of particle i towards its pbest and gbest g.
  void fly(std::size_t i, const SwarmMove& move, const double* g) {
    const double vmax = config_.velocity_clamp;
    double* xi = &s_.x[i * d_];
    double* vi = &s_.v[i * d_];
    const double* p = &s_.pbest_x[i * d_];
    for (std::size_t k = 0; k < d_; ++k) {
      const double r1 = uniform01(rng_);
      const double r2 = uniform01(rng_);
      double vk = move.w * vi[k] + move.c1 * r1 * (p[k] - xi[k]) + move.c2 * r2 * (g[k] - xi[k]);
      vk = std::clamp(vk, -vmax, vmax);
      xi[k] += vk;
      handle_bounds(xi[k], vk, config_.bound_handling);
      vi[k] = vk;
    }
  }

  // One iteration t >= 1, steps 1–6 of swarm_core.hpp.
  void iterate() {
    ++s_.iteration;
    const double div = swarm_diversity(s_.x.data(), n_, d_);
    s_.d_max = std::max(s_.d_max, div);
    const double d_hat = s_.d_max > 0.0 ? div / s_.d_max : 0.0;
    const SwarmMove move = planner_(SwarmStatus{s_.iteration, planned_, d_hat, s_.stall});
    const std::size_t active = std::min(n_, stop_.max_evaluations - s_.evaluations);

    std::fill(mutate_flag_.begin(), mutate_flag_.end(), 0);
    const std::size_t mutated = move.mutate && n_ >= 4 ? choose_mutants(active) : 0;
    // gbest is that of step 0 (synchronous): pbest_x does not change while the particles move
    const double* g = &s_.pbest_x[s_.gbest * d_];
    for (std::size_t i = 0; i < active; ++i) {
      if (mutate_flag_[i]) {
        mutate(i);
      } else {
        fly(i, move, g);
      }
    }

    for (std::size_t i = 0; i < active; ++i) bounds_[i] = config_.early_termination ? s_.pbest_f[i] : kInf;
    evaluator_.evaluate(s_.x.data(), bounds_.data(), active, results_.data());
    s_.evaluations += active;
    if (update_best(active)) {
      s_.stall = 0;
      s_.no_improve = 0;
    } else {
      ++s_.stall;
      ++s_.no_improve;
    }

    IterationRecord rec = make_record(s_.iteration, d_hat);
    rec.state = move.state;
    rec.w = move.w;
    rec.c1 = move.c1;
    rec.c2 = move.c2;
    rec.mutated = mutated;
    finish_record(rec);
  }

  const StopCriteria& stop_;
  const IterationCallback& cb_;
  const SwarmSettings& config_;
  const SwarmPlanner& planner_;
  const DeMutation& mutation_;
  const RunControl& control_;
  const std::size_t n_, d_;
  const RunClock clock_;
  BatchEvaluator evaluator_;
  std::size_t planned_ = 1, mutate_count_ = 1;
  SwarmCheckpoint s_;
  std::mt19937_64 rng_;
  std::vector<IterationRecord> log_;
  std::vector<double> bounds_, snapshot_;
  std::vector<Evaluation> results_;
  std::vector<std::size_t> order_;
  std::vector<char> mutate_flag_;
};

}  // namespace

OptimizationResult run_swarm(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                             const IterationCallback& cb, const SwarmSettings& config, const SwarmPlanner& planner,
                             const DeMutation& mutation, const RunControl* control) {
  stop.validate();
  if (objective.dimension() == 0) throw std::invalid_argument("objective dimension must be >= 1");
  if (config.swarm_size == 0) throw std::invalid_argument("swarm_size must be >= 1");
  return SwarmLoop(objective, stop, cb, config, planner, mutation, control).run(seed);
}

}  // namespace armtune
