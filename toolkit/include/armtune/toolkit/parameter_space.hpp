// The tuned parameter space (method.md §6.5): which controller parameters an optimiser moves, their
// bounds and scales, and the fixed values of the rest. The one place where the normalised box
// [0,1]^D of the optimisers maps to physical values:
//   linear: p = lo + x (hi − lo);   log: p = lo · (hi/lo)^x.
#pragma once

#include <string>
#include <vector>

#include "armtune/config/range.hpp"
#include "armtune/toolkit/laws.hpp"

namespace armtune {

struct ParameterDef {
  std::string name;   // a parameter of the law, e.g. "kp", "eta"
  int joint = -1;     // 0-based joint of a per-joint gain; -1 = every joint (or a scalar)
  double lower = 0.0, upper = 0.0;  // bounds (physical units)
  bool log_scale = false;
  bool tuned = true;   // false: held at `value`
  double value = 0.0;  // the fixed value (tuned = false)
  // e.g. "kp", "eta3" (1-based joint suffix).
  std::string label() const;
};

// How close (in the normalised coordinate, i.e. a fraction of the range in the entry's scale) a
// tuned value must be to a bound to be reported as on it: 0.1 % of the range, well below the
// spread of a converged swarm's best positions and above the rounding of to_normalised.
inline constexpr double kOnBoundTolerance = 1e-3;

class ParameterSpace {
 public:
  ParameterSpace() = default;
  // Validates names against `law` (n joints) and bounds against the parameter's allowed range;
  // throws std::invalid_argument naming the entry.
  ParameterSpace(Law law, int n, std::vector<ParameterDef> defs);

  std::size_t dimension() const { return tuned_.size(); }
  Law law() const { return law_; }
  const std::vector<ParameterDef>& definitions() const { return defs_; }
  // The tuned entries, in the order of the normalised coordinates.
  std::vector<const ParameterDef*> tuned() const;
  std::vector<std::string> labels() const;  // of the tuned entries

  // x: D normalised values in [0,1] (clamped) -> physical values (D).
  std::vector<double> to_physical(const double* x) const;
  // physical (D) -> normalised (D).
  std::vector<double> to_normalised(const std::vector<double>& physical) const;
  // The tuned entries whose normalised value at x lies within `tolerance` of 0 or 1 (an
  // optimum on a bound: the bound, not the cost, may have stopped it), as "eta5 = 3000 (upper
  // bound)", in coordinate order.
  std::vector<std::string> on_bound(const double* x, double tolerance = kOnBoundTolerance) const;
  // Writes the fixed values and the tuned values at x into `spec` (of law()).
  void apply(const double* x, ControllerSpec& spec) const;

 private:
  Law law_ = Law::rbf_iitsmc;
  int n_ = 0;
  std::vector<ParameterDef> defs_;
  std::vector<std::size_t> tuned_;  // indices into defs_
};


}  // namespace armtune
