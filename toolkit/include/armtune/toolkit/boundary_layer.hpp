// Boundary-layer terminal mapping and its closed-form bounds (method.md §2.1, Theorem 1, Corollary 1).
//
// The element-wise functions are the per-tick operators of the IITSMC/ITSMC surfaces (method.md §3)
// and of the reaching laws (method.md §3): they do not allocate and do not validate their arguments
// (0 < alpha < 1, delta > 0 is the caller's contract; the controller validates its settings once).
// The closed forms (lipschitz_bound, error_bound, corollary_interval) validate and throw
// std::invalid_argument naming the argument and its allowed range.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace armtune {

// sat(x) = x for |x| <= 1, sign(x) otherwise (method.md (2.1), used as sat(x/delta)).
inline double sat(double x) { return x > 1.0 ? 1.0 : (x < -1.0 ? -1.0 : x); }

// sig(x, a) = |x|^a sign(x); a > 0 (a = 1/2 in the super-twisting law, method.md (3.10)). sig(0, a) = 0.
inline double sig(double x, double a) {
  if (x == 0.0) return 0.0;
  const double m = std::pow(std::abs(x), a);
  return x > 0.0 ? m : -m;
}

// psi(x) = |x|^alpha sign(x), the conventional terminal power mapping (method.md (2.3)), 0 < alpha < 1.
inline double psi(double x, double alpha) { return sig(x, alpha); }

// phi_delta(x) = |x|^alpha sat(x/delta) (method.md (2.4)): sign(x)|x|^(1+alpha)/delta for |x| <= delta,
// |x|^alpha sign(x) outside. x: any unit; alpha in (0,1); delta > 0 (same unit as x).
inline double phi_delta(double x, double alpha, double delta) {
  if (x == 0.0) return 0.0;
  return std::pow(std::abs(x), alpha) * sat(x / delta);
}

// d phi_delta / dx (method.md (2.5)): (1+alpha)|x|^alpha/delta for |x| <= delta, alpha|x|^(alpha-1)
// outside. At x = 0 it is 0 (phi_delta ~ |x|^(1+alpha)/delta there, so this is the true
// derivative, not a convention). Note: phi_delta is C¹ everywhere EXCEPT at |x| = delta, where
// the derivative jumps from (1+alpha) delta^(alpha-1) (inside) to alpha delta^(alpha-1)
// (outside); at |x| = delta exactly this returns the inner one-sided value, which is also the
// Lipschitz constant L(alpha, delta).
inline double phi_delta_derivative(double x, double alpha, double delta) {
  const double ax = std::abs(x);
  if (ax <= delta) return (1.0 + alpha) * std::pow(ax, alpha) / delta;  // 0 at x = 0
  return alpha * std::pow(ax, alpha - 1.0);
}

// phi_delta(x) and phi_delta_derivative(x) together from one |x|^alpha (one pow instead of two:
// the surface's per-tick cost, method.md §3.5). value: phi_delta(x, alpha, delta); slope:
// phi_delta_derivative(x, alpha, delta), the outer branch as alpha |x|^alpha / |x| (equal to
// alpha |x|^(alpha-1) to rounding). Arguments as phi_delta.
inline void phi_delta_with_derivative(double x, double alpha, double delta, double& value, double& slope) {
  const double ax = std::abs(x);
  if (ax == 0.0) {
    value = 0.0;
    slope = 0.0;
    return;
  }
  const double p = std::pow(ax, alpha);
  value = p * sat(x / delta);
  slope = ax <= delta ? (1.0 + alpha) * p / delta : alpha * p / ax;
}

// Element-wise versions: x and out have the same size n (out may alias x). No allocation.
// out_i = sat(x_i / width); width > 0 (e.g. the reaching-law layer Phi of method.md (3.8)).
void sat(const Eigen::Ref<const Eigen::VectorXd>& x, double width, Eigen::Ref<Eigen::VectorXd> out);
// out_i = sig(x_i, a).
void sig(const Eigen::Ref<const Eigen::VectorXd>& x, double a, Eigen::Ref<Eigen::VectorXd> out);
// out_i = psi(x_i, alpha).
void psi(const Eigen::Ref<const Eigen::VectorXd>& x, double alpha, Eigen::Ref<Eigen::VectorXd> out);
// out_i = phi_delta(x_i, alpha, delta).
void phi_delta(const Eigen::Ref<const Eigen::VectorXd>& x, double alpha, double delta,
               Eigen::Ref<Eigen::VectorXd> out);
// out_i = phi_delta_derivative(x_i, alpha, delta).
void phi_delta_derivative(const Eigen::Ref<const Eigen::VectorXd>& x, double alpha, double delta,
                          Eigen::Ref<Eigen::VectorXd> out);

// L(alpha, delta) = (1+alpha) delta^(alpha-1), the global Lipschitz constant of phi_delta
// (Theorem 1, attained at |x| = delta). alpha in (0,1), delta > 0 (unit of x), else throws.
double lipschitz_bound(double alpha, double delta);

// E(alpha, delta) = alpha^alpha / (1+alpha)^(1+alpha) * delta^alpha = sup_x |phi_delta - psi|
// (Theorem 1, attained at |x| = delta alpha/(1+alpha)). alpha in (0,1), delta > 0, else throws.
double error_bound(double alpha, double delta);

// The Corollary 1 interval of delta: [lo, hi] with lo = ((1+alpha)/lip_max)^(1/(1-alpha)),
// hi = (eps_max (1+alpha)^(1+alpha) / alpha^alpha)^(1/alpha); feasible = (lo <= hi). Every
// delta in [lo, hi] has L(alpha,delta) <= lip_max and E(alpha,delta) <= eps_max.
struct DeltaInterval {
  double lo = 0.0;
  double hi = 0.0;
  bool feasible = false;
};
// alpha in (0,1); eps_max > 0 (required max approximation error, unit of x^alpha); lip_max > 0
// (required max Lipschitz constant). Throws std::invalid_argument otherwise.
DeltaInterval corollary_interval(double alpha, double eps_max, double lip_max);

}  // namespace armtune
