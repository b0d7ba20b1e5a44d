// Shared helpers of the lane-kernel tests (test_toolkit_lanes_*.cpp): loading a config, running
// the scalar ClosedLoop and a LaneBatch on the same specs, and comparing their results.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/lanes/lane_batch.hpp"
#include "armtune/toolkit/laws.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"

namespace armtune::test {

inline std::string config_path(const std::string& name) { return std::string(ARMTUNE_SOURCE_DIR) + "/configs/" + name; }

// configs/<name> on the analytic plant with a short horizon (steady state from half of it) and
// the overrides; the [tuning] table is not checked here (another module reads it).
inline Experiment load_short(const std::string& name, double horizon, const std::vector<std::string>& sets = {},
                             const std::string& controller = "") {
  LoadOptions lo;
  lo.plant = "analytic";
  lo.controller = controller;
  lo.check_unknown = false;
  lo.overrides = {"scenario.horizon=" + std::to_string(horizon), "metrics.t_ss=" + std::to_string(0.5 * horizon)};
  lo.overrides.insert(lo.overrides.end(), sets.begin(), sets.end());
  return load_experiment(config_path(name), lo);
}

inline RunResult scalar_run(const Experiment& x, const ControllerSpec& spec,
                            double bound = std::numeric_limits<double>::infinity()) {
  ClosedLoop loop(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost);
  RunOptions options;
  options.bound = bound;
  return loop.run(spec, options);
}

inline std::vector<RunResult> lane_runs(const Experiment& x, const std::vector<ControllerSpec>& specs,
                                        const std::vector<double>& bounds = {}, const lanes::LaneOptions& options = {},
                                        bool refill = true) {
  lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, specs.front(), options);
  return lanes::run_all(batch, specs, bounds, refill);
}

// x moved onto `arm` (n links): perturbed by constant mass and inertia factors, a sum-of-sines
// reference, initial errors and a disturbance of the paper's kind sized for n joints, and every
// law's per-joint gains set to their first value on all n joints.
inline Experiment on_arm(Experiment x, const ArmModel& arm, double mass_factor, double inertia_factor) {
  const int n = arm.dof();
  x.nominal = arm;
  Perturbation p;
  p.mass_factor = Eigen::VectorXd::Constant(n, mass_factor);
  p.inertia_factor = Eigen::VectorXd::Constant(n, inertia_factor);
  x.true_model = perturbed(x.nominal, p);
  Scenario& s = x.scenario;
  SineComponent c{Eigen::VectorXd::Constant(n, 0.3), Eigen::VectorXd::LinSpaced(n, 1.0, 3.0),
                  Eigen::VectorXd::LinSpaced(n, 0.0, 0.5)};
  s.reference = Reference(Eigen::VectorXd::LinSpaced(n, -0.2, 0.2), {c});
  s.initial_error = Eigen::VectorXd::LinSpaced(n, 0.03, -0.02);
  s.initial_rate_error = Eigen::VectorXd::Zero(n);
  s.loads.disturbance.amplitude = Eigen::VectorXd::Constant(n, 0.5);
  s.loads.disturbance.omega = Eigen::VectorXd::Constant(n, 3.0);
  s.loads.disturbance.phase = Eigen::VectorXd::Zero(n);
  for (auto& [law, spec] : x.controllers) {
    const std::vector<ParameterInfo>& table = law_parameters(law);
    for (std::size_t i = 0; i < table.size(); ++i)
      if (Eigen::VectorXd* v = parameter_slot(spec, i).vector) *v = Eigen::VectorXd::Constant(n, (*v)[0]);
  }
  return x;
}

// Relative agreement of two cost values (absolute below 1).
inline double rel_diff(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// The batched run against the scalar one: the same status, reason, ticks and t_stop, and J and
// every cost term within `tol` relative.
inline void expect_agrees(const RunResult& lane, const RunResult& scalar, double tol = 1e-9) {
  EXPECT_EQ(lane.status, scalar.status);
  EXPECT_EQ(lane.reason, scalar.reason);
  EXPECT_EQ(lane.ticks, scalar.ticks);
  EXPECT_EQ(lane.t_stop, scalar.t_stop);
  EXPECT_LE(rel_diff(lane.J, scalar.J), tol) << "J " << lane.J << " vs " << scalar.J;
  EXPECT_LE(rel_diff(lane.cost.J, scalar.cost.J), tol) << "cost.J";
  EXPECT_LE(rel_diff(lane.cost.J_ss, scalar.cost.J_ss), tol) << "J_ss";
  EXPECT_LE(rel_diff(lane.cost.J_tv, scalar.cost.J_tv), tol) << "J_tv";
  EXPECT_LE(rel_diff(lane.cost.J_os, scalar.cost.J_os), tol) << "J_os";
  EXPECT_LE(rel_diff(lane.cost.J_ts, scalar.cost.J_ts), tol) << "J_ts";
}

// Whether the batched run agrees with the scalar one to `tol` in every respect expect_agrees checks.
inline bool agrees(const RunResult& lane, const RunResult& scalar, double tol = 1e-9) {
  return lane.status == scalar.status && lane.reason == scalar.reason && lane.ticks == scalar.ticks &&
         rel_diff(lane.J, scalar.J) <= tol && rel_diff(lane.cost.J, scalar.cost.J) <= tol &&
         rel_diff(lane.cost.J_ss, scalar.cost.J_ss) <= tol && rel_diff(lane.cost.J_tv, scalar.cost.J_tv) <= tol &&
         rel_diff(lane.cost.J_os, scalar.cost.J_os) <= tol && rel_diff(lane.cost.J_ts, scalar.cost.J_ts) <= tol;
}

// The scenario's own conditioning for `spec`: the largest relative change of the scalar path's J
// or cost.J when one entry of the initial state q(0) = q_d(0) + e(0) moves by one ulp either way
// (an ulp of e(0) alone is often below q(0)'s resolution and would change nothing).
inline double scalar_spread(const Experiment& x, const ControllerSpec& spec,
                            double bound = std::numeric_limits<double>::infinity()) {
  const RunResult r = scalar_run(x, spec, bound);
  const Eigen::Index n = x.scenario.initial_error.size();
  Eigen::VectorXd qd(n), dqd(n), ddqd(n);
  x.scenario.reference.evaluate(0.0, qd, dqd, ddqd);
  double spread = 0.0;
  for (Eigen::Index i = 0; i < n; ++i)
    for (double dir : {-1.0, 1.0}) {
      Experiment y = x;
      const double q0 = std::abs(qd[i]) + std::abs(x.scenario.initial_error[i]);
      y.scenario.initial_error[i] += dir * (std::nextafter(q0, 1e300) - q0);
      const RunResult p = scalar_run(y, spec, bound);
      spread = std::max({spread, rel_diff(p.J, r.J), rel_diff(p.cost.J, r.cost.J)});
    }
  return spread;
}

// Agreement to 1e-9 (expect_agrees), or, where the loop is chaotic — one ulp of e(0) moves the
// scalar path's own J by more than 1e-10 —, the same status with J and cost.J within 10× that
// spread (no two implementations that round differently can do better). Returns whether the
// case was well conditioned.
inline bool expect_agrees_within_conditioning(const Experiment& x, const ControllerSpec& spec, const RunResult& lane,
                                              const RunResult& scalar,
                                              double bound = std::numeric_limits<double>::infinity()) {
  if (agrees(lane, scalar)) return true;
  const double spread = scalar_spread(x, spec, bound);
  EXPECT_GT(spread, 1e-10) << "a well-conditioned case must agree to 1e-9: J " << lane.J << " vs " << scalar.J;
  EXPECT_EQ(lane.status, scalar.status);
  EXPECT_LE(rel_diff(lane.J, scalar.J), 10.0 * spread);
  EXPECT_LE(rel_diff(lane.cost.J, scalar.cost.J), 10.0 * spread);
  return false;
}

// Two results of the lane kernel carry the same bits.
inline void expect_identical(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(a.ticks, b.ticks);
  const double av[] = {a.J, a.cost.J, a.cost.J_ss, a.cost.J_tv, a.cost.J_os, a.cost.J_ts};
  const double bv[] = {b.J, b.cost.J, b.cost.J_ss, b.cost.J_tv, b.cost.J_os, b.cost.J_ts};
  EXPECT_EQ(std::memcmp(av, bv, sizeof av), 0) << "J " << a.J << " vs " << b.J;
}

}  // namespace armtune::test
