// The lane-invariant parts of the lane-batched dynamics and plant (lane_dynamics.hpp,
// lane_plant.hpp): workspaces, the plant model and the run-time choice of target.
#include "armtune/plants/lanes/lane_plant.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "target_tables.hpp"

namespace armtune::lanes {

DynamicsWork::DynamicsWork(int n, int width) {
  if (n < 1) throw std::invalid_argument("DynamicsWork: n must be >= 1");
  const std::size_t un = static_cast<std::size_t>(n);
  SlotPlan plan;
  const std::size_t axis = plan.take(3 * un), point = plan.take(3 * un), plucker = plan.take(3 * un);
  const std::size_t com = plan.take(3 * un), inertia = plan.take(6 * un), trig = plan.take(2 * un);
  const std::size_t force = plan.take(3 * un), moment = plan.take(3 * un), tau = plan.take(un);
  const std::size_t M = plan.take(un * un), ldlt = plan.take(un * un), inv_d = plan.take(un), ddq = plan.take(un);
  buffer_ = LaneBuffer(plan.used(), width);
  view_.n = n;
  view_.axis = buffer_.slot(axis);
  view_.point = buffer_.slot(point);
  view_.plucker = buffer_.slot(plucker);
  view_.com = buffer_.slot(com);
  view_.inertia = buffer_.slot(inertia);
  view_.trig = buffer_.slot(trig);
  view_.force = buffer_.slot(force);
  view_.moment = buffer_.slot(moment);
  view_.tau = buffer_.slot(tau);
  view_.M = buffer_.slot(M);
  view_.ldlt = buffer_.slot(ldlt);
  view_.inv_d = buffer_.slot(inv_d);
  view_.ddq = buffer_.slot(ddq);
}

namespace {

void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("LanePlantModel: " + what);
}

std::vector<double> copy_vector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

void group_waves(const std::vector<double>& omega, const std::vector<double>& phase, std::vector<double>& wave_omega,
                 std::vector<double>& wave_phase, std::vector<int>& wave_of) {
  wave_omega.clear();
  wave_phase.clear();
  wave_of.clear();
  for (std::size_t i = 0; i < omega.size(); ++i) {
    std::size_t k = 0;
    while (k < wave_omega.size() && !(wave_omega[k] == omega[i] && wave_phase[k] == phase[i])) ++k;
    if (k == wave_omega.size()) {
      wave_omega.push_back(omega[i]);
      wave_phase.push_back(phase[i]);
    }
    wave_of.push_back(static_cast<int>(k));
  }
}

namespace {}  // namespace

LanePlantModel::LanePlantModel(const ArmModel& true_model, const PlantLoads& loads, const PlantSettings& settings,
                               double control_period)
    : arm_(lane_arm(true_model)),
      friction_(loads.friction),
      stribeck_(loads.friction && true_model.friction.stribeck),
      rk4_(settings.integrator == Integrator::rk4),
      smoothing_(true_model.friction.smoothing),
      stribeck_velocity_(true_model.friction.stribeck_velocity),
      h_(settings.step) {
  const Eigen::Index n = true_model.dof();
  require(std::isfinite(h_) && h_ > 0.0, "step must be finite and > 0");
  const double ratio = control_period / h_;
  require(std::isfinite(ratio) && std::round(ratio) >= 1.0 &&
              std::abs(std::round(ratio) * h_ - control_period) <= 1e-9 * control_period,
          "control period must be a whole multiple of the step");
  steps_per_tick_ = static_cast<int>(std::round(ratio));
  const FrictionParams& f = true_model.friction;
  if (friction_) {
    require(f.coulomb.size() == n && f.viscous.size() == n, "friction coulomb/viscous need n entries");
    require(f.smoothing > 0.0, "friction smoothing must be > 0");
    coulomb_ = copy_vector(f.coulomb);
    viscous_ = copy_vector(f.viscous);
    if (stribeck_) {
      require(f.static_.size() == n, "friction static_ needs n entries");
      require(f.stribeck_velocity > 0.0, "friction stribeck_velocity must be > 0");
      // Fs − Fc, the Stribeck bump's height, once (loads.cpp takes the same difference per call)
      stribeck_gap_ = copy_vector(f.static_);
      for (std::size_t i = 0; i < stribeck_gap_.size(); ++i) stribeck_gap_[i] -= coulomb_[i];
    }
  }
  const Disturbance& d = loads.disturbance;
  if (d.amplitude.size() != 0) {
    require(d.amplitude.size() == n && d.omega.size() == n, "disturbance amplitude/omega need n entries");
    require(d.phase.size() == 0 || d.phase.size() == n, "disturbance phase needs 0 or n entries");
    amplitude_ = copy_vector(d.amplitude);
    omega_ = copy_vector(d.omega);
    phase_ = d.phase.size() == 0 ? std::vector<double>(static_cast<std::size_t>(n), 0.0) : copy_vector(d.phase);
    group_waves(omega_, phase_, wave_omega_, wave_phase_, wave_of_);
  }
  for (const Impact& imp : d.impacts) {
    require(imp.amplitude.size() == n, "impact amplitude needs n entries");
    require(imp.duration >= 0.0, "impact duration must be >= 0");
    impact_time_.push_back(imp.time);
    impact_duration_.push_back(imp.duration);
    for (Eigen::Index i = 0; i < n; ++i) impact_amplitude_.push_back(imp.amplitude[i]);
  }
}

LanePlantView LanePlantModel::view() const {
  LanePlantView v;
  v.arm = arm_.view();
  v.friction = friction_;
  v.stribeck = stribeck_;
  v.coulomb = coulomb_.data();
  v.viscous = viscous_.data();
  v.stribeck_gap = stribeck_gap_.data();
  v.smoothing = smoothing_;
  v.stribeck_velocity = stribeck_velocity_;
  v.disturbance = !amplitude_.empty();
  v.amplitude = amplitude_.data();
  v.omega = omega_.data();
  v.phase = phase_.data();
  v.waves = static_cast<int>(wave_omega_.size());
  v.wave_omega = wave_omega_.data();
  v.wave_phase = wave_phase_.data();
  v.wave_of = wave_of_.data();
  v.impacts = static_cast<int>(impact_time_.size());
  v.impact_time = impact_time_.data();
  v.impact_duration = impact_duration_.data();
  v.impact_amplitude = impact_amplitude_.data();
  v.rk4 = rk4_;
  v.h = h_;
  v.steps_per_tick = steps_per_tick_;
  return v;
}

LanePlantWork::LanePlantWork(int n, int width) : dynamics_(n, width) {
  const std::size_t un = static_cast<std::size_t>(n);
  buffer_ = LaneBuffer(12 * un, width);
  view_.dyn = dynamics_.view();
  std::size_t s = 0;
  const auto take = [&](std::size_t slots) {
    double* p = buffer_.slot(s);
    s += slots;
    return p;
  };
  view_.tau_net = take(un);
  view_.q_stage = take(un);
  view_.dq_stage = take(un);
  for (int i = 0; i < 4; ++i) view_.kq[i] = take(un);
  for (int i = 0; i < 4; ++i) view_.kv[i] = take(un);
  view_.waves = take(un);
}

const DynamicsKernels& dynamics_kernels(SimdTarget target) {
  return for_target(target, kDynamicsSse2, kDynamicsAvx2, kDynamicsAvx512);
}

const PlantKernels& plant_kernels(SimdTarget target) {
  return for_target(target, kPlantSse2, kPlantAvx2, kPlantAvx512);
}

}  // namespace armtune::lanes
