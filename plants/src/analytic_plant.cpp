// The analytic plant (method.md §1.10): forward dynamics of the true arm under tau − F(dq) − tau_d(t),
// integrated with fixed-step Bogacki–Shampine (ode3) or classical RK4.
#include "armtune/plants/analytic_plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace armtune {

AnalyticPlant::AnalyticPlant(const ArmModel& true_model, const PlantLoads& loads, Integrator integrator,
                             double step)
    : model_(true_model), loads_(loads), integrator_(integrator), h_(step), data_(true_model) {
  if (!(std::isfinite(step) && step > 0.0)) {
    throw std::invalid_argument("AnalyticPlant: step must be finite and > 0, got " + std::to_string(step));
  }
  if (integrator != Integrator::ode3 && integrator != Integrator::rk4) {
    throw std::invalid_argument("AnalyticPlant: unknown integrator");
  }
  const int n = model_.dof();
  for (Eigen::VectorXd* v : {&q_, &dq_, &tau_held_, &tau_net_, &q_stage_, &dq_stage_, &kq1_, &kq2_, &kq3_,
                             &kq4_, &kv1_, &kv2_, &kv3_, &kv4_}) {
    *v = Eigen::VectorXd::Zero(n);
  }
}

void AnalyticPlant::reset(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq,
                          double t0) {
  if (q.size() != q_.size() || dq.size() != dq_.size()) {
    throw std::invalid_argument("AnalyticPlant::reset: q and dq must have " + std::to_string(q_.size()) +
                                " entries");
  }
  q_ = q;
  dq_ = dq;
  t0_ = t0;
  steps_ = 0;
}

void AnalyticPlant::acceleration(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& dq,
                                 Eigen::VectorXd& out) {
  external_torque(model_, loads_, t, dq, tau_net_);
  tau_net_ = tau_held_ - tau_net_;
  out = forward_dynamics(model_, data_, q, dq, tau_net_);
}

// Bogacki–Shampine 3(2) tableau, third-order solution only (MATLAB ode3):
// c = (0, 1/2, 3/4), b = (2/9, 1/3, 4/9).
void AnalyticPlant::step_ode3(double t) {
  const double h = h_;
  kq1_ = dq_;
  acceleration(t, q_, dq_, kv1_);
  q_stage_ = q_ + (0.5 * h) * kq1_;
  dq_stage_ = dq_ + (0.5 * h) * kv1_;
  kq2_ = dq_stage_;
  acceleration(t + 0.5 * h, q_stage_, dq_stage_, kv2_);
  q_stage_ = q_ + (0.75 * h) * kq2_;
  dq_stage_ = dq_ + (0.75 * h) * kv2_;
  kq3_ = dq_stage_;
  acceleration(t + 0.75 * h, q_stage_, dq_stage_, kv3_);
  q_ += h * ((2.0 / 9.0) * kq1_ + (1.0 / 3.0) * kq2_ + (4.0 / 9.0) * kq3_);
  dq_ += h * ((2.0 / 9.0) * kv1_ + (1.0 / 3.0) * kv2_ + (4.0 / 9.0) * kv3_);
}

void AnalyticPlant::step_rk4(double t) {
  const double h = h_;
  kq1_ = dq_;
  acceleration(t, q_, dq_, kv1_);
  q_stage_ = q_ + (0.5 * h) * kq1_;
  dq_stage_ = dq_ + (0.5 * h) * kv1_;
  kq2_ = dq_stage_;
  acceleration(t + 0.5 * h, q_stage_, dq_stage_, kv2_);
  q_stage_ = q_ + (0.5 * h) * kq2_;
  dq_stage_ = dq_ + (0.5 * h) * kv2_;
  kq3_ = dq_stage_;
  acceleration(t + 0.5 * h, q_stage_, dq_stage_, kv3_);
  q_stage_ = q_ + h * kq3_;
  dq_stage_ = dq_ + h * kv3_;
  kq4_ = dq_stage_;
  acceleration(t + h, q_stage_, dq_stage_, kv4_);
  q_ += (h / 6.0) * (kq1_ + 2.0 * kq2_ + 2.0 * kq3_ + kq4_);
  dq_ += (h / 6.0) * (kv1_ + 2.0 * kv2_ + 2.0 * kv3_ + kv4_);
}

void AnalyticPlant::advance(const Eigen::Ref<const Eigen::VectorXd>& tau, double period) {
  if (tau.size() != tau_held_.size()) {
    throw std::invalid_argument("AnalyticPlant::advance: tau must have " + std::to_string(tau_held_.size()) +
                                " entries");
  }
  if (!(std::isfinite(period) && period > 0.0)) {
    throw std::invalid_argument("AnalyticPlant::advance: period must be finite and > 0");
  }
  const double ratio = period / h_;
  const double rounded = std::round(ratio);
  if (rounded < 1.0 || std::abs(rounded * h_ - period) > 1e-9 * period) {
    throw std::invalid_argument("AnalyticPlant::advance: period " + std::to_string(period) +
                                " s is not a whole multiple of the step " + std::to_string(h_) + " s");
  }
  const auto steps = static_cast<std::int64_t>(rounded);
  tau_held_ = tau;
  for (std::int64_t s = 0; s < steps; ++s) {
    const double t = time();
    if (integrator_ == Integrator::ode3) {
      step_ode3(t);
    } else {
      step_rk4(t);
    }
    ++steps_;
  }
}

std::unique_ptr<Plant> make_analytic_plant(const ArmModel& true_model, const PlantLoads& loads,
                                           Integrator integrator, double h) {
  return std::make_unique<AnalyticPlant>(true_model, loads, integrator, h);
}

}  // namespace armtune
