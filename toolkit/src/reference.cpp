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

Reference read_reference(const ConfigNode& node, int n) {
  Eigen::VectorXd offset = node.vector("offset", n, Range::any());
  std::vector<SineComponent> comps;
  for (const ConfigNode& c : node.table_array("component")) {
    SineComponent s;
    s.amplitude = c.vector("amplitude", n, Range::any());
    s.omega = c.vector("omega", n, Range::non_negative());
    s.phase = c.vector("phase", n, Range::any());
    comps.push_back(std::move(s));
  }
  return Reference(std::move(offset), std::move(comps));
}

}  // namespace armtune
