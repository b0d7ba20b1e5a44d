// Shared fixtures of the armtune benchmarks (docs/benchmarks.md): the paper experiment loaded
// once per plant variant, a one-step `Stepper` interface that every simulator (armtune's plants,
// MuJoCo, raw ODE) is driven through, and the computed-torque loop used to compare them.
// Everything here is built once per process (function-local statics) and reused by every
// benchmark and repetition; none of it is thread-safe unless stated.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "armtune/plants/plant.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/experiment.hpp"

namespace armtune::bench {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Absolute path of configs/paper.toml (ARMTUNE_SOURCE_DIR baked in at build time).
std::string paper_config_path();

// The paper experiment (configs/paper.toml, rbf-iitsmc, UR3 true model = nominal × 1.2) with
// plant `kind` ("analytic" | "ode") and, for the analytic plant, `integrator`. horizon: s, 0 =
// the config's 20 s; a shorter horizon also moves metrics.t_ss to horizon / 2 (it must stay
// below the horizon). Loaded on first use, cached per combination; the reference stays valid
// for the life of the process. The environment variable ARMTUNE_BENCH_SET may add config
// overrides ("key=value;key=value", as the CLI's --set), e.g. "scenario.friction=false".
const Experiment& paper_experiment(const std::string& kind, Integrator integrator = Integrator::ode3,
                                   double horizon = 0.0);

// One simulator advanced by one step h at a time under a held joint torque, so that every
// engine runs the same loop. q: rad (n), dq: rad/s (n), tau: N·m (n), t: s.
class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double t) = 0;
  // One step h under tau (plus the engine's friction/disturbance, evaluated as armtune does).
  virtual void step(const Eigen::VectorXd& tau) = 0;
  virtual const Eigen::VectorXd& q() const = 0;   // after the last step, rad (n)
  virtual const Eigen::VectorXd& dq() const = 0;  // rad/s (n)
  virtual double step_size() const = 0;           // h, s
};

// An armtune Plant as a Stepper (advance(tau, h) per step). Takes ownership of the plant.
class PlantStepper final : public Stepper {
 public:
  // plant: built by make_plant; h: its internal step, s (one step per call).
  PlantStepper(std::unique_ptr<Plant> plant, double h);
  void reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double t) override;
  void step(const Eigen::VectorXd& tau) override;
  const Eigen::VectorXd& q() const override { return plant_->q(); }
  const Eigen::VectorXd& dq() const override { return plant_->dq(); }
  double step_size() const override { return h_; }
  Plant& plant() { return *plant_; }

 private:
  std::unique_ptr<Plant> plant_;
  double h_;
};

// An armtune plant of the paper's true UR3 with the paper's loads (friction, disturbance,
// impact): kind "analytic" (integrator ode3 | rk4) or "ode", step h = 1e-4 s.
std::unique_ptr<PlantStepper> make_paper_plant_stepper(const std::string& kind, Integrator integrator);

// The computed-torque loop of the peer comparison (method.md §3.2 computed-torque law of
// [controllers.computed-torque], nominal model, T_c = h): initial state q_d(0) + e(0), then per
// tick k: reference at t_k = k h, tau from the law, one step of `stepper`.
// ticks: number of steps; q_log: (ticks + 1) × n rows, row k = q at t_k (row 0 the initial
// state), written in place (must be pre-sized). tau_log: optional, ticks × n, the torque held
// over step k. Does not allocate once the controller is built (it is rebuilt per call).
void run_computed_torque(const Experiment& x, Stepper& stepper, long ticks, RowMatrix& q_log,
                         RowMatrix* tau_log = nullptr);

// max |a − b| over all entries of two equally sized matrices (a plain loop: Eigen's vectorised
// reductions trip GCC 12's -Wmaybe-uninitialized inside the AVX-512 intrinsics).
double max_abs_diff(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b);
double max_abs_diff_rows(const RowMatrix& a, const RowMatrix& b);

// A recorded computed-torque run (armtune analytic RK4, paper plant): the state at the start of
// every tick and the torque held over it, for replaying single plant steps along the paper's
// trajectory.
struct RecordedRun {
  long ticks = 0;
  double h = 0.0;
  RowMatrix q, dq, tau;  // q, dq: (ticks + 1) × n; tau: ticks × n
};

// The first `seconds` of the computed-torque run on armtune's analytic RK4 plant, recorded once.
const RecordedRun& recorded_ct_run(double seconds = 2.0);

// The full-horizon (20 s) computed-torque q trajectory on armtune's analytic RK4 plant: the
// reference the other engines are compared with (max |Δq|). (ticks + 1) × n.
const RowMatrix& rk4_ct_reference();

// Replays single steps along a RecordedRun: call `next()` once per benchmark iteration; every
// `window` steps the stepper is reset to the recorded state (bounding the open-loop drift, the
// reset cost is amortised over the window).
class StepReplay {
 public:
  StepReplay(Stepper& stepper, const RecordedRun& run, long window = 1000);
  void next();

 private:
  Stepper& stepper_;
  const RecordedRun& run_;
  long window_;
  long k_ = 0;  // recorded tick of the next step
  long in_window_ = 0;
  Eigen::VectorXd q_, dq_, tau_;
};

}  // namespace armtune::bench
