#include "armtune/toolkit/closed_loop.hpp"

#include <cmath>
#include <sstream>

#include "armtune/config/enum_names.hpp"
#include "armtune/toolkit/random_streams.hpp"

namespace armtune {

std::string stop_reason::ceiling(double ceiling) {
  return "cost passed the feasibility ceiling " + std::to_string(ceiling);
}

const char* run_status_to_string(RunStatus status) {
  static constexpr EnumName<RunStatus> kNames[] = {
      {RunStatus::ok, "ok"}, {RunStatus::diverged, "diverged"}, {RunStatus::truncated, "truncated"}};
  return enum_to_string(kNames, status);
}

namespace {
std::string joint_reason(const char* what, Eigen::Index i, double value, double limit) {
  std::ostringstream os;
  os.precision(4);
  os << what << " of joint " << (i + 1) << " reached " << value << " (bound " << limit << ")";
  return os.str();
}
}  // namespace

ClosedLoop::ClosedLoop(const ArmModel& nominal, const ArmModel& true_model, const Scenario& scenario,
                       const PlantSettings& plant, const MetricsSettings& metrics, const CostSettings& cost)
    : nominal_(nominal),
      true_(true_model),
      scenario_(scenario),
      plant_settings_(plant),
      metrics_(metrics),
      cost_(cost),
      plant_(make_plant(true_model, scenario.loads, plant)),
      ticks_(std::lround(scenario.horizon / scenario.control_period)),
      accumulator_(nominal.dof(), scenario.control_period, metrics, cost.weights) {
  const int n = nominal.dof();
  for (Eigen::VectorXd* v : {&q_d_, &dq_d_, &ddq_d_, &q_meas_, &dq_meas_, &tau_cmd_, &tau_, &e_}) v->setZero(n);
  delay_line_.setZero(n, scenario.practical.delay_ticks + 1);
  if (!(cost.penalty >= cost.ceiling && cost.ceiling > 0))
    throw std::invalid_argument("cost: need 0 < ceiling <= penalty");
}

// method.md §4.3: a state with |e_i| = |q_i − q_d,i| beyond scenario.max_abs_error, or |dq_i|
// beyond max_rate_factor × the velocity limit, ends the run as diverged (q_d_: the reference at
// the time of q).
bool ClosedLoop::out_of_bounds(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& rate_bound,
                               RunResult& r) const {
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const double ei = std::abs(q[i] - q_d_[i]);
    if (ei > scenario_.max_abs_error) {
      r.status = RunStatus::diverged;
      r.reason = joint_reason("|e|", i, ei, scenario_.max_abs_error);
      return true;
    }
    if (std::abs(dq[i]) > rate_bound[i]) {
      r.status = RunStatus::diverged;
      r.reason = joint_reason("|dq|", i, std::abs(dq[i]), rate_bound[i]);
      return true;
    }
  }
  return false;
}

Eigen::Index stream_window(long ticks, int decimation) {
  const long dec = std::max(1, decimation);
  const long stretch = std::max<long>(1, ticks / 100);
  return 4 * ((stretch + dec - 1) / dec + 1);
}

Trace Trace::sized(double dt, long ticks, int n, int decimation, bool surface, bool full_rate, Eigen::Index window) {
  Trace tr;
  tr.dt = dt;
  const long dec = std::max(1, decimation);
  const Eigen::Index all = (ticks + dec - 1) / dec;
  const Eigen::Index rows = window > 0 ? std::min(window, all) : all;
  tr.window = window > 0 ? rows : 0;
  if (full_rate) {
    tr.e_full.setZero(ticks, n);
    tr.tau_full.setZero(ticks, n);
  }
  tr.t.assign(static_cast<std::size_t>(rows), 0.0);
  for (SampleMatrix* m : {&tr.q, &tr.dq, &tr.q_ref, &tr.e, &tr.tau}) m->setZero(rows, n);
  if (surface) tr.s.setZero(rows, n);
  return tr;
}

Trace Trace::for_run(const RunOptions& options, double dt, long ticks, int n, bool surface) {
  if (options.stream_only && !options.rows) throw std::invalid_argument("RunOptions::stream_only needs rows");
  return sized(dt, ticks, n, options.decimation, surface, options.full_rate,
               options.stream_only ? stream_window(ticks, options.decimation) : 0);
}

void Trace::trim(long ticks, Eigen::Index kept_rows) {
  rows = window > 0 ? 0 : kept_rows;  // a windowed trace's rows went to RunOptions::rows
  window = 0;
  const Eigen::Index n = q.cols();
  t.resize(static_cast<std::size_t>(rows));
  for (SampleMatrix* m : {&q, &dq, &q_ref, &e, &tau}) m->conservativeResize(rows, n);
  if (s.rows() > 0) s.conservativeResize(rows, n);
  if (e_full.rows() > 0) {
    e_full.conservativeResize(ticks, n);
    tau_full.conservativeResize(ticks, n);
  }
}

RunResult ClosedLoop::run(const ControllerSpec& spec, const RunOptions& options) {
  const int n = nominal_.dof();
  const double Tc = scenario_.control_period;
  const double T = static_cast<double>(ticks_) * Tc;
  std::unique_ptr<Controller> controller = make_controller(spec, nominal_, Tc);
  RunResult r;
  const int dec = std::max(1, options.decimation);
  if (options.record) {
    if (!metrics_stream_) metrics_stream_.emplace(metrics_, Tc, n, true_.effort_limit, ticks_);
    metrics_stream_->reset();
    r.trace = Trace::for_run(options, Tc, ticks_, n, law_has_surface(spec.law()));
  }

  // Initial state: q(0) = q_d(0) + e(0), dq(0) = dq_d(0) + ė(0).
  scenario_.reference.evaluate(0.0, q_d_, dq_d_, ddq_d_);
  plant_->reset(q_d_ + scenario_.initial_error, dq_d_ + scenario_.initial_rate_error, 0.0);
  controller->reset();
  accumulator_.reset(scenario_.initial_error, 0.0);
  delay_line_.setZero();
  NormalStream normal(scenario_.noise_seed);
  const PracticalEffects& pe = scenario_.practical;
  const int delay = pe.delay_ticks;
  const Eigen::VectorXd rate_bound = scenario_.max_rate_factor * true_.velocity_limit;

  const long progress_every = std::max<long>(1, ticks_ / 100);
  long k = 0;
  for (; k < ticks_; ++k) {
    if (k % progress_every == 0) {
      if (options.progress) options.progress(static_cast<double>(k) / ticks_);
      if (options.record && options.rows) options.rows(r.trace, r.trace.rows, false);
    }
    const double t = static_cast<double>(k) * Tc;
    scenario_.reference.evaluate(t, q_d_, dq_d_, ddq_d_);
    const Eigen::VectorXd& q = plant_->q();
    const Eigen::VectorXd& dq = plant_->dq();
    if (k > 0 && out_of_bounds(q, dq, rate_bound, r)) break;  // the state reached at t_k
    q_meas_ = q;
    dq_meas_ = dq;
    if (pe.noise_q_std > 0.0 || pe.noise_dq_std > 0.0) {
      for (int i = 0; i < n; ++i) {
        q_meas_[i] += pe.noise_q_std * normal.next();
        dq_meas_[i] += pe.noise_dq_std * normal.next();
      }
    }
    controller->compute(t, q_meas_, dq_meas_, q_d_, dq_d_, ddq_d_, tau_cmd_);
    if (delay > 0) {
      delay_line_.col(k % (delay + 1)) = tau_cmd_;
      // the torque computed `delay` ticks ago; zero torque before the first one arrives
      tau_ = delay_line_.col((k + 1) % (delay + 1));
      if (k < delay) tau_.setZero();
    } else {
      tau_ = tau_cmd_;
    }
    if (pe.saturation) tau_ = tau_.cwiseMax(-true_.effort_limit).cwiseMin(true_.effort_limit);
    e_ = q - q_d_;
    if (!tau_.allFinite()) {
      r.status = RunStatus::diverged;
      r.reason = stop_reason::kNonFiniteTorque;
      break;
    }
    accumulator_.add(t, e_, tau_);
    if (options.record) {
      metrics_stream_->push(e_.data(), tau_.data());
      if (options.full_rate) {
        r.trace.e_full.row(k) = e_.transpose();
        r.trace.tau_full.row(k) = tau_.transpose();
      }
      if (k % dec == 0) {
        const Eigen::Index row = r.trace.slot(k / dec);
        r.trace.t[static_cast<std::size_t>(row)] = t;
        r.trace.q.row(row) = q.transpose();
        r.trace.dq.row(row) = dq.transpose();
        r.trace.q_ref.row(row) = q_d_.transpose();
        r.trace.e.row(row) = e_.transpose();
        r.trace.tau.row(row) = tau_.transpose();
        if (const Eigen::VectorXd* s = controller->surface(); s && r.trace.s.rows() > 0)
          r.trace.s.row(row) = s->transpose();
        r.trace.rows = k / dec + 1;
      }
    }
    if ((k + 1) % options.bound_check_ticks == 0) {
      const double lower = accumulator_.lower_bound().J;
      if (lower > cost_.ceiling) {
        r.status = RunStatus::diverged;
        r.reason = stop_reason::ceiling(cost_.ceiling);
        ++k;
        break;
      }
      if (lower > options.bound) {
        r.status = RunStatus::truncated;
        r.reason = stop_reason::kBound;
        ++k;
        break;
      }
    }
    plant_->advance(tau_, Tc);
    const Eigen::VectorXd& qn = plant_->q();
    const Eigen::VectorXd& dqn = plant_->dq();
    if (!qn.allFinite() || !dqn.allFinite()) {
      r.status = RunStatus::diverged;
      r.reason = stop_reason::kNonFiniteState;
      ++k;
      break;
    }
  }
  if (k == ticks_ && r.ok()) {  // the state reached at the horizon T
    scenario_.reference.evaluate(T, q_d_, dq_d_, ddq_d_);
    out_of_bounds(plant_->q(), plant_->dq(), rate_bound, r);
  }
  r.ticks = k;
  r.t_stop = static_cast<double>(k) * Tc;
  if (r.ok()) {
    r.cost = accumulator_.finish();
    r.J = r.cost.J;
    if (!(r.J <= cost_.ceiling)) {
      r.status = RunStatus::diverged;
      r.reason = stop_reason::ceiling(cost_.ceiling);
    }
  } else {
    r.cost = accumulator_.lower_bound();
  }
  if (r.diverged()) r.J = cost_.penalty * (2.0 - r.t_stop / T);
  if (r.truncated()) r.J = r.cost.J;
  if (options.record) {
    if (options.rows) options.rows(r.trace, r.trace.rows, true);
    r.trace.trim(r.ticks, r.trace.rows);
    if (r.ticks > 0) r.metrics = metrics_stream_->finish();
  }
  return r;
}

}  // namespace armtune
