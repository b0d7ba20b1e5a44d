#include "armtune/toolkit/reference.hpp"

#include <cmath>
#include <stdexcept>

namespace armtune {

Reference::Reference(Eigen::VectorXd offset, std::vector<SineComponent> components)
    : offset_(std::move(offset)), components_(std::move(components)) {
  const auto n = offset_.size();
  for (const auto& c : components_)
    if (c.amplitude.size() != n || c.omega.size() != n || c.phase.size() != n)
      throw std::invalid_argument("Reference: every sine component needs n = " + std::to_string(n) + " values");
}

void Reference::evaluate(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> dq,
                         Eigen::Ref<Eigen::VectorXd> ddq) const {
  q = offset_;
  dq.setZero();
  ddq.setZero();
  for (const auto& c : components_) {
    for (Eigen::Index i = 0; i < offset_.size(); ++i) {
      const double arg = c.omega[i] * t + c.phase[i];
      const double s = std::sin(arg), co = std::cos(arg);
      q[i] += c.amplitude[i] * s;
      dq[i] += c.amplitude[i] * c.omega[i] * co;
      ddq[i] -= c.amplitude[i] * c.omega[i] * c.omega[i] * s;
    }
  }
}

}  // namespace armtune
