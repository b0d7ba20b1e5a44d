// W closed loops side by side in SIMD lanes (method.md §4.1): ClosedLoop::run of the analytic plant
// for W parameter sets at once, each lane with its own θ — its own plant state, law states,
// fractional filters, RBF weights, cost accumulator and clock. A lane stops on its own
// (divergence, state bounds, the ceiling, its early-termination bound, the horizon) with
// ClosedLoop's status, reason, t_stop, penalty and truncation rule, and its result is frozen; a
// stopped lane can be refilled with a new θ at once, so early stops do not idle the vector.
//
// Exactness: a lane's J and cost terms do not depend on the lane it ran in, on the other lanes'
// θ, on the lane count, the thread count or the SIMD target (sse2, avx2 and avx512 compute the
// same bits: plants/lanes/simd_math.hpp). They agree with ClosedLoop (the scalar path, lanes = 1)
// to rounding (the vector math differs from the C library by an ulp), not bit for bit.
//
// Usage (one LaneBatch per thread):
//   LaneBatch batch(nominal, true_model, scenario, plant, metrics, cost, prototype_spec);
//   for (int l = 0; l < batch.lanes(); ++l) batch.load(l, spec[next++], bound);
//   while (batch.busy_lanes() > 0)
//     for (int l : batch.advance()) {              // lanes whose run ended
//       result[owner[l]] = batch.take(l);          // RunResult (no metrics, no trace)
//       if (next < count) batch.load(l, spec[next++], bound);   // refill
//     }
// or run_all() below. The ODE plant and the Grünwald–Letnikov integral stay on the scalar path.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "armtune/plants/arm_model.hpp"
#include "armtune/plants/lanes/simd_target.hpp"
#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/metrics.hpp"
#include "armtune/toolkit/scenario.hpp"

namespace armtune::lanes {

struct LaneOptions {
  int lanes = 0;               // lanes of the batch; 0 = one vector of the target; rounded up to whole vectors
  std::string target;          // "" = the widest this CPU runs, else "sse2" | "avx2" | "avx512"
  int bound_check_ticks = 64;  // as RunOptions::bound_check_ticks
  // Every lane streams its run's metrics (method.md §5, MetricsAccumulator) and take() returns
  // them: the metrics ClosedLoop::run records, at the lanes' throughput (armtune evaluate).
  bool metrics = false;
};

class LaneBatch {
 public:
  // The scenario, plant (kind "analytic"), metrics and cost as for ClosedLoop; `prototype` fixes
  // the law and its shape (RBF nodes, fractional method, order, hold) every loaded spec must
  // share. Throws std::invalid_argument (bad settings, the ODE plant, Grünwald–Letnikov, a
  // target this CPU cannot run).
  LaneBatch(const ArmModel& nominal, const ArmModel& true_model, const Scenario& scenario, const PlantSettings& plant,
            const MetricsSettings& metrics, const CostSettings& cost, const ControllerSpec& prototype,
            const LaneOptions& options = {});
  ~LaneBatch();
  LaneBatch(const LaneBatch&) = delete;
  LaneBatch& operator=(const LaneBatch&) = delete;

  int lanes() const;
  SimdTarget target() const { return target_; }
  const char* target_name() const { return simd_target_name(target_); }  // for record.json
  long ticks() const;                                                    // control ticks of the full horizon

  // Starts `spec` in an idle lane at t = 0; its run ends early (truncated) once its cost's lower
  // bound passes `bound`. Throws std::invalid_argument for a busy lane or a spec that is invalid
  // or of another shape.
  void load(int lane, const ControllerSpec& spec, double bound = std::numeric_limits<double>::infinity());
  // Loaded and running, or ended with its result not taken yet.
  bool busy(int lane) const;
  int busy_lanes() const;
  // Runs every vector with a running lane until one of its lanes ends; returns the lanes whose
  // result is ready (empty when no lane runs). Does not allocate.
  const std::vector<int>& advance();
  // The result of an ended lane (status, reason, t_stop, ticks, J, cost; the metrics with
  // LaneOptions::metrics; no trace); the lane becomes idle. Throws std::logic_error when it has
  // none.
  RunResult take(int lane);

  // One run of `spec` in lane 0 with its signals recorded as ClosedLoop::run records them
  // (RunOptions::record: options.decimation, options.full_rate and options.progress as there; the
  // metrics stream): what `armtune simulate` writes, with the J a tuning run computed for the
  // same θ (no bound). Needs an idle batch (throws std::logic_error otherwise).
  RunResult run_recorded(const ControllerSpec& spec, const RunOptions& options);

  // Lane-ticks simulated (every lane of every vector that ran) and those of running lanes: the
  // idle fraction is 1 − busy/simulated.
  long lane_ticks() const { return lane_ticks_; }
  long busy_lane_ticks() const { return busy_lane_ticks_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  SimdTarget target_;
  long lane_ticks_ = 0, busy_lane_ticks_ = 0;
};

// Why a LaneBatch cannot simulate this plant and law, "" when it can: the ODE plant and the
// Grünwald–Letnikov integral run on the scalar path only.
std::string lanes_unsupported(const PlantSettings& plant, const ControllerSpec& spec);

// Every spec (with its bound; bounds empty = none) through the batch; results in the order of
// specs. refill: a lane that ends takes the next spec at once; otherwise the next wave of lanes
// starts only when every lane of the batch has ended (the idle baseline).
std::vector<RunResult> run_all(LaneBatch& batch, const std::vector<ControllerSpec>& specs,
                               const std::vector<double>& bounds = {}, bool refill = true);

}  // namespace armtune::lanes
