// Issues 2 and 7: one plant step and a whole 20 s computed-torque run of the paper's true UR3 in
// every simulator — armtune's analytic plant (ode3, RK4) and ODE plant, a minimal raw-ODE model
// (raw_ode_arm.hpp) and, when built with it, MuJoCo (RK4 and Euler, MJCF from armtune/plants/exporters/mjcf_writer.hpp).
// All engines get the same held torques and armtune's friction/disturbance/impact as joint
// torques. The 20 s runs report max |Δq| against armtune's analytic RK4 run of the same loop.
//
// plant_step/<engine>: one step h = 1e-4 s along the paper's computed-torque trajectory
//   (torques replayed from a recorded armtune RK4 run; the state is reset to the recorded one
//   every 1000 steps, so the open-loop drift stays bounded and the reset cost is amortised).
// ct_20s/<engine>: the computed-torque loop of bench_support.hpp for 20 s (200 000 steps),
//   controller included (its own cost is controller/computed_torque_tick).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "armtune/plants/dynamics.hpp"
#include "bench_support.hpp"
#include "raw_ode_arm.hpp"
#ifdef ARMTUNE_BENCH_HAVE_MUJOCO
#include "mujoco_stepper.hpp"
#endif

namespace armtune::bench {
namespace {

const char* const kEngines[] = {
#ifdef ARMTUNE_BENCH_HAVE_MUJOCO
    "mujoco_rk4", "mujoco_euler",
#endif
    "raw_ode", "armtune_ode", "armtune_analytic_ode3", "armtune_analytic_rk4"};

std::unique_ptr<Stepper> make_engine(const std::string& engine) {
  if (engine == "armtune_analytic_ode3") return make_paper_plant_stepper("analytic", Integrator::ode3);
  if (engine == "armtune_analytic_rk4") return make_paper_plant_stepper("analytic", Integrator::rk4);
  if (engine == "armtune_ode") return make_paper_plant_stepper("ode", Integrator::ode3);
  const Experiment& x = paper_experiment("analytic", Integrator::rk4);
  if (engine == "raw_ode") return std::make_unique<RawOdeArm>(x.true_model, x.scenario.loads, x.plant.step);
#ifdef ARMTUNE_BENCH_HAVE_MUJOCO
  if (engine == "mujoco_rk4")
    return std::make_unique<MujocoStepper>(x.true_model, x.scenario.loads, x.plant.step, MjcfIntegrator::rk4);
  if (engine == "mujoco_euler")
    return std::make_unique<MujocoStepper>(x.true_model, x.scenario.loads, x.plant.step, MjcfIntegrator::euler);
#endif
  throw std::invalid_argument("unknown engine " + engine);
}

// One stepper per engine for the whole process (built on first use).
Stepper& engine(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Stepper>> engines;
  auto it = engines.find(name);
  if (it == engines.end()) it = engines.emplace(name, make_engine(name)).first;
  return *it->second;
}

void BM_plant_step(benchmark::State& state, const std::string& name) {
  Stepper& s = engine(name);
  StepReplay replay(s, recorded_ct_run());
  for (auto _ : state) {
    replay.next();
    benchmark::DoNotOptimize(s.q().data());
  }
}

// ODE's dWorldStep alone (torques added, nothing read, no loads), reset every 1000 steps.
void BM_raw_ode_world_step(benchmark::State& state) {
  auto& s = dynamic_cast<RawOdeArm&>(engine("raw_ode"));
  const RecordedRun& run = recorded_ct_run();
  Eigen::VectorXd q = run.q.row(0).transpose(), dq = run.dq.row(0).transpose();
  Eigen::VectorXd tau = run.tau.row(0).transpose();
  long k = 0;
  for (auto _ : state) {
    if (k % 1000 == 0) s.reset(q, dq, 0.0);
    s.world_step_only(tau);
    ++k;
  }
}

void BM_ct_20s(benchmark::State& state, const std::string& name) {
  const Experiment& x = paper_experiment("analytic", Integrator::rk4);
  const RowMatrix& reference = rk4_ct_reference();
  const long ticks = reference.rows() - 1;
  Stepper& s = engine(name);
  RowMatrix q_log(ticks + 1, x.nominal.dof());
  for (auto _ : state) {
    run_computed_torque(x, s, ticks, q_log);
    benchmark::ClobberMemory();
  }
  state.counters["steps"] = static_cast<double>(ticks);
  state.counters["per_step"] =
      benchmark::Counter(static_cast<double>(ticks), benchmark::Counter::kIsIterationInvariantRate |
                                                          benchmark::Counter::kInvert);
  state.counters["max_dq_vs_rk4"] = max_abs_diff_rows(q_log, reference);
#ifdef ARMTUNE_BENCH_HAVE_MUJOCO
  if (auto* mj = dynamic_cast<MujocoStepper*>(&s)) {
    // Sanity check of the MJCF: MuJoCo's joint-space inertia against armtune's CRBA.
    const RecordedRun& run = recorded_ct_run();
    const Eigen::VectorXd q = run.q.row(1000).transpose(), dq = run.dq.row(1000).transpose();
    mj->reset(q, dq, 0.1);
    ArmData data(x.true_model);
    state.counters["max_dM_vs_crba"] = max_abs_diff(mj->mass_matrix(), mass_matrix(x.true_model, data, q));
  }
#endif
}

[[maybe_unused]] const bool registered = [] {
  for (const char* e : kEngines) {
    const std::string name = e;
    benchmark::RegisterBenchmark(("plant_step/" + name).c_str(), BM_plant_step, name);
  }
  benchmark::RegisterBenchmark("plant_step/raw_ode_world_step_only", BM_raw_ode_world_step);
  for (const char* e : kEngines) {
    const std::string name = e;
    benchmark::RegisterBenchmark(("ct_20s/" + name).c_str(), BM_ct_20s, name)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  return true;
}();

}  // namespace
}  // namespace armtune::bench
