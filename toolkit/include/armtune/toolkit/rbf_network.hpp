// Gaussian RBF network that compensates the lumped uncertainty (method.md §2.3):
//   h_i(s) = exp(-‖s - c_i‖² / (2 b_i²)), i = 1..m;  output Ŵᵀ h(s) (n);  Ŵ ∈ R^{m×n};
//   weight law with sigma-modification, per joint column j:  ŵ̇_j = γ_j (h(s) s_j − σ ŵ_j).
// The controller applies tau_nn = −Ŵᵀh(s).
#pragma once

#include <Eigen/Core>

namespace armtune {

// The network's layout: centres and widths. Initial values mirror the config defaults
// (m = 7 centres on [-1.5, 1.5], b = 1).
struct RbfLayout {
  int nodes = 7;            // m >= 1 (ignored when `centres` is given)
  double centre_lo = -1.5;  // unit of s; centres c_i = lo + i (hi - lo)/(m - 1) in every
  double centre_hi = 1.5;   //   dimension (m = 1: the midpoint); hi >= lo
  double width = 1.0;       // b > 0, unit of s, for every node (ignored when `widths` given)
  Eigen::MatrixXd centres;  // optional explicit centres, m × n (row i = c_i); empty = spread
  Eigen::VectorXd widths;   // optional explicit widths b_i > 0 (m); empty = `width`
};

// Layout plus the weight law's gains (the tuned part lives in the law's parameters,
// laws.hpp, and is copied in when the network is built). gamma has no default.
struct RbfSettings : RbfLayout {
  Eigen::VectorXd gamma;  // learning rates γ_j >= 0 (n), 1/s per unit of s²
  double sigma = 0.01;    // leakage σ >= 0
};

class RbfNetwork {
 public:
  // n: inputs = outputs (joints); period: T (s) over which adapt() integrates the weight law.
  // Throws std::invalid_argument naming the bad field (m >= 1, b > 0, γ >= 0 with n entries,
  // σ >= 0, finite centres, T > 0).
  RbfNetwork(const RbfSettings& settings, int n, double period);

  // Ŵ = 0.
  void reset();

  // h(s) (m) and the output Ŵᵀh(s) (n) with the current weights; s: sliding variable (n).
  // Returns the output; hidden() then holds h(s). No allocation.
  const Eigen::VectorXd& evaluate(const Eigen::Ref<const Eigen::VectorXd>& s);

  // Integrates the weight law over one period T with s held: exact for the linear ODE
  //   ŵ_j(T) = e^{−γ_j σ T} ŵ_j + (1 − e^{−γ_j σ T})/σ · h(s) s_j   (σ > 0),
  //   ŵ_j(T) = ŵ_j + γ_j T h(s) s_j                                (σ = 0).
  // Recomputes h(s) (it does not rely on a previous evaluate()). No allocation.
  void adapt(const Eigen::Ref<const Eigen::VectorXd>& s);

  // evaluate(s) with the weights at the start of the period, then adapt(s); computes h once.
  const Eigen::VectorXd& evaluate_and_adapt(const Eigen::Ref<const Eigen::VectorXd>& s);

  const Eigen::VectorXd& output() const { return output_; }      // Ŵᵀh (n)
  const Eigen::VectorXd& hidden() const { return hidden_; }      // h (m)
  const Eigen::MatrixXd& weights() const { return weights_; }    // Ŵ (m × n)
  void set_weights(const Eigen::Ref<const Eigen::MatrixXd>& w);  // m × n, else throws
  const Eigen::MatrixXd& centres() const { return centres_; }    // c_i as columns (n × m)
  const Eigen::VectorXd& widths() const { return widths_; }      // b_i (m)
  int nodes() const { return static_cast<int>(widths_.size()); }
  int inputs() const { return static_cast<int>(output_.size()); }
  double period() const { return period_; }

 private:
  void compute_hidden(const Eigen::Ref<const Eigen::VectorXd>& s);
  void apply_law(const Eigen::Ref<const Eigen::VectorXd>& s);

  double period_;
  Eigen::MatrixXd centres_;     // n × m (column i = c_i, contiguous)
  Eigen::VectorXd widths_;      // m
  Eigen::VectorXd inv_two_b2_;  // 1 / (2 b_i²) (m)
  Eigen::VectorXd decay_;       // e^{−γ_j σ T} (n)
  Eigen::VectorXd drive_;       // (1 − e^{−γ_j σ T})/σ, or γ_j T when σ = 0 (n)
  Eigen::MatrixXd weights_;     // Ŵ, m × n
  Eigen::VectorXd hidden_;      // h (m)
  Eigen::VectorXd output_;      // Ŵᵀh (n)
};

}  // namespace armtune
