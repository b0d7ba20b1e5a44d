// Plant-side joint loads (method.md §1.3): friction F(dq) and the disturbance tau_d(t), both per joint.
#include <cmath>
#include <stdexcept>
#include <string>

#include "armtune/plants/plant.hpp"

namespace armtune {
namespace {

void require_size(Eigen::Index size, Eigen::Index n, const char* what) {
  if (size != n) {
    throw std::invalid_argument(std::string("external_torque: ") + what + " has " + std::to_string(size) +
                                " entries, expected " + std::to_string(n));
  }
}

}  // namespace

void external_torque(const ArmModel& model, const PlantLoads& loads, double t,
                     const Eigen::Ref<const Eigen::VectorXd>& dq, Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index n = model.dof();
  require_size(dq.size(), n, "dq");
  require_size(out.size(), n, "out");
  out.setZero();

  if (loads.friction) {
    // F = Fc ⊙ tanh(dq/ε) + Fv ⊙ dq [+ (Fs − Fc) ⊙ exp(−(dq/vs)²) ⊙ tanh(dq/ε)]
    const FrictionParams& f = model.friction;
    require_size(f.coulomb.size(), n, "model.friction.coulomb");
    require_size(f.viscous.size(), n, "model.friction.viscous");
    if (!(f.smoothing > 0.0)) throw std::invalid_argument("external_torque: model.friction.smoothing must be > 0");
    if (f.stribeck) {
      require_size(f.static_.size(), n, "model.friction.static_");
      if (!(f.stribeck_velocity > 0.0)) {
        throw std::invalid_argument("external_torque: model.friction.stribeck_velocity must be > 0");
      }
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      const double smooth_sign = std::tanh(dq[i] / f.smoothing);
      double fi = f.coulomb[i] * smooth_sign + f.viscous[i] * dq[i];
      if (f.stribeck) {
        const double u = dq[i] / f.stribeck_velocity;
        fi += (f.static_[i] - f.coulomb[i]) * std::exp(-u * u) * smooth_sign;
      }
      out[i] += fi;
    }
  }

  const Disturbance& dist = loads.disturbance;
  if (dist.amplitude.size() != 0) {
    // A ⊙ sin(ω t + φ); an empty phase means φ = 0.
    require_size(dist.amplitude.size(), n, "disturbance.amplitude");
    require_size(dist.omega.size(), n, "disturbance.omega");
    if (dist.phase.size() != 0) require_size(dist.phase.size(), n, "disturbance.phase");
    for (Eigen::Index i = 0; i < n; ++i) {
      const double phase = dist.phase.size() == 0 ? 0.0 : dist.phase[i];
      out[i] += dist.amplitude[i] * std::sin(dist.omega[i] * t + phase);
    }
  }

  for (const Impact& imp : dist.impacts) {
    // A lasting step from `time` on, or a pulse on [time, time + duration).
    require_size(imp.amplitude.size(), n, "impact.amplitude");
    if (!(imp.duration >= 0.0)) throw std::invalid_argument("external_torque: impact.duration must be >= 0");
    const bool active = t >= imp.time && (imp.duration == 0.0 || t < imp.time + imp.duration);
    if (active) out += imp.amplitude;
  }
}

}  // namespace armtune
