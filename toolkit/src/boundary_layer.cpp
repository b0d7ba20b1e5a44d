// method.md §2.1: element-wise mappings and the closed forms of Theorem 1 / Corollary 1.
#include "armtune/toolkit/boundary_layer.hpp"

#include <stdexcept>
#include <string>

namespace armtune {

namespace {

void check_alpha(double alpha) {
  if (!(alpha > 0.0 && alpha < 1.0))
    throw std::invalid_argument("alpha must be in (0, 1), got " + std::to_string(alpha));
}

void check_positive(const char* name, double v) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string(name) + " must be finite and > 0, got " +
                                std::to_string(v));
}

}  // namespace

void sat(const Eigen::Ref<const Eigen::VectorXd>& x, double width,
         Eigen::Ref<Eigen::VectorXd> out) {
  const double inv = 1.0 / width;
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = sat(x[i] * inv);
}

void sig(const Eigen::Ref<const Eigen::VectorXd>& x, double a, Eigen::Ref<Eigen::VectorXd> out) {
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = sig(x[i], a);
}

void psi(const Eigen::Ref<const Eigen::VectorXd>& x, double alpha,
         Eigen::Ref<Eigen::VectorXd> out) {
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = psi(x[i], alpha);
}

void phi_delta(const Eigen::Ref<const Eigen::VectorXd>& x, double alpha, double delta,
               Eigen::Ref<Eigen::VectorXd> out) {
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = phi_delta(x[i], alpha, delta);
}

void phi_delta_derivative(const Eigen::Ref<const Eigen::VectorXd>& x, double alpha, double delta,
                          Eigen::Ref<Eigen::VectorXd> out) {
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = phi_delta_derivative(x[i], alpha, delta);
}

double lipschitz_bound(double alpha, double delta) {
  check_alpha(alpha);
  check_positive("delta", delta);
  return (1.0 + alpha) * std::pow(delta, alpha - 1.0);
}

double error_bound(double alpha, double delta) {
  check_alpha(alpha);
  check_positive("delta", delta);
  return std::pow(alpha, alpha) / std::pow(1.0 + alpha, 1.0 + alpha) * std::pow(delta, alpha);
}

DeltaInterval corollary_interval(double alpha, double eps_max, double lip_max) {
  check_alpha(alpha);
  check_positive("eps_max", eps_max);
  check_positive("lip_max", lip_max);
  DeltaInterval r;
  // L(delta) = (1+alpha) delta^(alpha-1) decreases in delta: L <= lip_max  <=>  delta >= lo.
  r.lo = std::pow((1.0 + alpha) / lip_max, 1.0 / (1.0 - alpha));
  // E(delta) grows in delta: E <= eps_max  <=>  delta <= hi.
  r.hi =
      std::pow(eps_max * std::pow(1.0 + alpha, 1.0 + alpha) / std::pow(alpha, alpha), 1.0 / alpha);
  r.feasible = r.lo <= r.hi;
  return r;
}

}  // namespace armtune
