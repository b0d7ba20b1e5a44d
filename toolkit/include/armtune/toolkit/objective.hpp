// The one cost interface every optimiser uses (SPEC §6–7). An objective is defined on the
// normalised box [0,1]^D; the mapping to physical parameters lives with the objective
// (toolkit/parameter_space.hpp), never in an optimiser.
#pragma once

#include <cstddef>
#include <limits>

namespace armtune {

struct Evaluation {
  // The cost. When `truncated` is true the run stopped early because its partial cost already
  // exceeded the bound passed in: then `value` is a lower bound of the true cost and > bound,
  // so a caller that only compares against the bound can never be misled (SPEC §6).
  double value = std::numeric_limits<double>::infinity();
  bool truncated = false;
};

class Objective {
 public:
  virtual ~Objective() = default;
  // D, the number of tuned coordinates.
  virtual std::size_t dimension() const = 0;
  // Largest number of calls that may run concurrently; a caller runs at most this many workers.
  virtual std::size_t max_workers() const { return 1; }
  // Cost at x (normalised, D values in [0,1]). `bound`: the run may stop as soon as its cost
  // provably exceeds it (pass +inf for an exact value). `worker` in [0, max_workers()): calls
  // with different worker indices may run concurrently; the same x gives the same result for
  // any worker. Must be finite (a diverging run returns a documented finite penalty).
  virtual Evaluation evaluate(const double* x, double bound, std::size_t worker) const = 0;
};

}  // namespace armtune
