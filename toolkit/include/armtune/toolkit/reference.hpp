// Reference trajectories (method.md §4.4): per joint a constant offset plus a sum of sines,
//   q_d,i(t) = offset_i + Σ_k A_ik sin(ω_ik t + φ_ik),
// with exact first and second derivatives (q_d is C^∞, as the surfaces of method.md §3 need).
#pragma once

#include <vector>

#include <Eigen/Core>


namespace armtune {

struct SineComponent {
  Eigen::VectorXd amplitude;  // A, rad (n)
  Eigen::VectorXd omega;      // ω, rad/s (n)
  Eigen::VectorXd phase;      // φ, rad (n)
};

class Reference {
 public:
  Reference() = default;
  // offset: rad (n); components: one or more sines (each of size n).
  Reference(Eigen::VectorXd offset, std::vector<SineComponent> components);
  // Writes q_d (rad), dq_d (rad/s), ddq_d (rad/s²) at time t (s), each n. No allocation.
  void evaluate(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> dq,
                Eigen::Ref<Eigen::VectorXd> ddq) const;
  int dof() const { return static_cast<int>(offset_.size()); }
  const Eigen::VectorXd& offset() const { return offset_; }
  const std::vector<SineComponent>& components() const { return components_; }

 private:
  Eigen::VectorXd offset_;
  std::vector<SineComponent> components_;
};

}  // namespace armtune
