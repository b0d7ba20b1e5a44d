// Shared fixtures of the armtune benchmarks; see bench_support.hpp.
#include "bench_support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>
#include <stdexcept>

#include "armtune/toolkit/reference.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"

namespace armtune::bench {

std::string paper_config_path() { return std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml"; }

const Experiment& paper_experiment(const std::string& kind, Integrator integrator, double horizon) {
  static std::map<std::string, std::unique_ptr<Experiment>> cache;
  std::ostringstream key;
  key.precision(17);
  key << kind << '/' << (integrator == Integrator::rk4 ? "rk4" : "ode3") << '/' << horizon;
  auto it = cache.find(key.str());
  if (it != cache.end()) return *it->second;

  LoadOptions options;
  options.plant = kind;
  options.controller = "rbf-iitsmc";
  // Other modules may add sections (e.g. [tuning], [optimiser]) that load_experiment does not
  // read; the benchmarks only need what it does read.
  options.check_unknown = false;
  options.overrides.push_back(std::string("plant.integrator=\"") +
                              (integrator == Integrator::rk4 ? "rk4" : "ode3") + "\"");
  if (horizon > 0.0) {
    std::ostringstream h, tss;
    h.precision(17);
    tss.precision(17);
    h << "scenario.horizon=" << horizon;
    tss << "metrics.t_ss=" << 0.5 * horizon;
    options.overrides.push_back(h.str());
    options.overrides.push_back(tss.str());
  }
  if (const char* extra = std::getenv("ARMTUNE_BENCH_SET")) {
    std::stringstream list(extra);
    for (std::string item; std::getline(list, item, ';');)
      if (!item.empty()) options.overrides.push_back(item);
  }
  auto x = std::make_unique<Experiment>(load_experiment(paper_config_path(), options));
  const Experiment& ref = *x;
  cache.emplace(key.str(), std::move(x));
  return ref;
}

PlantStepper::PlantStepper(std::unique_ptr<Plant> plant, double h) : plant_(std::move(plant)), h_(h) {}

void PlantStepper::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double t) { plant_->reset(q, dq, t); }

void PlantStepper::step(const Eigen::VectorXd& tau) { plant_->advance(tau, h_); }

std::unique_ptr<PlantStepper> make_paper_plant_stepper(const std::string& kind, Integrator integrator) {
  const Experiment& x = paper_experiment(kind, integrator);
  return std::make_unique<PlantStepper>(make_plant(x.true_model, x.scenario.loads, x.plant), x.plant.step);
}

namespace {

void run_ct_impl(const Experiment& x, Stepper& stepper, long ticks, RowMatrix& q_log, RowMatrix* dq_log,
                 RowMatrix* tau_log) {
  const int n = x.nominal.dof();
  const double h = stepper.step_size();
  if (q_log.rows() != ticks + 1 || q_log.cols() != n)
    throw std::invalid_argument("run_computed_torque: q_log must be (ticks + 1) x n");
  if (tau_log && (tau_log->rows() != ticks || tau_log->cols() != n))
    throw std::invalid_argument("run_computed_torque: tau_log must be ticks x n");
  if (dq_log && (dq_log->rows() != ticks + 1 || dq_log->cols() != n))
    throw std::invalid_argument("run_computed_torque: dq_log must be (ticks + 1) x n");
  std::unique_ptr<Controller> law = make_controller(x.controllers.at(Law::computed_torque), x.nominal, h);
  Eigen::VectorXd q_d(n), dq_d(n), ddq_d(n), tau(n);
  x.scenario.reference.evaluate(0.0, q_d, dq_d, ddq_d);
  const Eigen::VectorXd q0 = q_d + x.scenario.initial_error;
  const Eigen::VectorXd dq0 = dq_d + x.scenario.initial_rate_error;
  stepper.reset(q0, dq0, 0.0);
  law->reset();
  q_log.row(0) = stepper.q().transpose();
  if (dq_log) dq_log->row(0) = stepper.dq().transpose();
  for (long k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * h;
    x.scenario.reference.evaluate(t, q_d, dq_d, ddq_d);
    law->compute(t, stepper.q(), stepper.dq(), q_d, dq_d, ddq_d, tau);
    if (tau_log) tau_log->row(k) = tau.transpose();
    stepper.step(tau);
    q_log.row(k + 1) = stepper.q().transpose();
    if (dq_log) dq_log->row(k + 1) = stepper.dq().transpose();
  }
}

}  // namespace

void run_computed_torque(const Experiment& x, Stepper& stepper, long ticks, RowMatrix& q_log, RowMatrix* tau_log) {
  run_ct_impl(x, stepper, ticks, q_log, nullptr, tau_log);
}

double max_abs_diff(const Eigen::Ref<const Eigen::MatrixXd>& a, const Eigen::Ref<const Eigen::MatrixXd>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) throw std::invalid_argument("max_abs_diff: size mismatch");
  double m = 0.0;
  for (Eigen::Index j = 0; j < a.cols(); ++j)
    for (Eigen::Index i = 0; i < a.rows(); ++i) m = std::max(m, std::abs(a(i, j) - b(i, j)));
  return m;
}

double max_abs_diff_rows(const RowMatrix& a, const RowMatrix& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) throw std::invalid_argument("max_abs_diff: size mismatch");
  double m = 0.0;
  const Eigen::Index size = a.size();
  for (Eigen::Index i = 0; i < size; ++i) m = std::max(m, std::abs(a.data()[i] - b.data()[i]));
  return m;
}

const RecordedRun& recorded_ct_run(double seconds) {
  static std::map<long, std::unique_ptr<RecordedRun>> cache;
  const Experiment& x = paper_experiment("analytic", Integrator::rk4);
  const long ticks = std::lround(seconds / x.plant.step);
  auto it = cache.find(ticks);
  if (it != cache.end()) return *it->second;
  auto run = std::make_unique<RecordedRun>();
  const int n = x.nominal.dof();
  run->ticks = ticks;
  run->h = x.plant.step;
  run->q.resize(ticks + 1, n);
  run->dq.resize(ticks + 1, n);
  run->tau.resize(ticks, n);
  auto stepper = make_paper_plant_stepper("analytic", Integrator::rk4);
  run_ct_impl(x, *stepper, ticks, run->q, &run->dq, &run->tau);
  const RecordedRun& ref = *run;
  cache.emplace(ticks, std::move(run));
  return ref;
}

const RowMatrix& rk4_ct_reference() {
  static const RowMatrix reference = [] {
    const Experiment& x = paper_experiment("analytic", Integrator::rk4);
    const long ticks = std::lround(x.scenario.horizon / x.plant.step);
    RowMatrix q(ticks + 1, x.nominal.dof());
    auto stepper = make_paper_plant_stepper("analytic", Integrator::rk4);
    run_computed_torque(x, *stepper, ticks, q);
    return q;
  }();
  return reference;
}

StepReplay::StepReplay(Stepper& stepper, const RecordedRun& run, long window)
    : stepper_(stepper), run_(run), window_(window) {
  if (window_ < 1 || window_ > run_.ticks) throw std::invalid_argument("StepReplay: window must be in [1, ticks]");
  const Eigen::Index n = run_.q.cols();
  q_.setZero(n);
  dq_.setZero(n);
  tau_.setZero(n);
}

void StepReplay::next() {
  if (in_window_ == 0) {
    if (k_ + window_ > run_.ticks) k_ = 0;
    q_ = run_.q.row(k_).transpose();
    dq_ = run_.dq.row(k_).transpose();
    stepper_.reset(q_, dq_, static_cast<double>(k_) * run_.h);
  }
  tau_ = run_.tau.row(k_).transpose();
  stepper_.step(tau_);
  ++k_;
  if (++in_window_ == window_) in_window_ = 0;
}

}  // namespace armtune::bench
