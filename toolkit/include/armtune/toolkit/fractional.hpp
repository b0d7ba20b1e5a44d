// Riemann–Liouville fractional integral D^{-mu} (0 < mu < 1) of n channels (method.md §2.2):
//   D^{-mu} f(t) = (1/Gamma(mu)) ∫_0^t (t - tau)^(mu-1) f(tau) dtau,
// with its time derivative d/dt D^{-mu} f (= D^{1-mu} f for f(0) = 0), behind one interface.
//
// Sampling semantics (all implementations):
//   After reset() the integral starts at t = 0 with zero history. Call step(u, du) exactly once
//   per sample time t_k = k T, k = 0, 1, 2, ..., with the input sample u = f(t_k) and, for the
//   filters, its time derivative du = f'(t_k). After the (k+1)-th call since reset():
//     value()      ≈ D^{-mu} f (t_k),
//     derivative() ≈ d/dt D^{-mu} f (t_k),
//     samples() == k + 1, time() == t_k.
//   The first call after reset() is the sample at t_0 = 0 and does not advance the clock; every
//   later call advances it by T. Before the first call value() and derivative() are zero.
//   The controller (method.md §3.5) calls step(phi_delta(e(t_k)), phi_delta'(e(t_k)) ⊙ ė(t_k)) at
//   each tick t_k, then reads value()/derivative() as D^{-mu}phi_delta(e)(t_k) and its derivative.
// step() does not allocate (all storage is sized at construction).
#pragma once

#include <Eigen/Core>
#include <complex>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace armtune {

class FractionalIntegral {
 public:
  virtual ~FractionalIntegral();
  // Zero history and state; the next step() is the sample at t = 0.
  virtual void reset() = 0;
  // One sample (see the file comment). u: input samples f(t_k) (n); du: f'(t_k) (n), used by
  // the filters for the exact derivative output (ignored by Grünwald–Letnikov).
  virtual void step(const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& du) = 0;
  // ≈ D^{-mu} f (t_k) (n), unit of f times s^mu.
  virtual const Eigen::VectorXd& value() const = 0;
  // ≈ d/dt D^{-mu} f (t_k) (n), unit of f times s^(mu-1).
  virtual const Eigen::VectorXd& derivative() const = 0;
  // A copy including the current state.
  virtual std::unique_ptr<FractionalIntegral> clone() const = 0;
  virtual int channels() const = 0;   // n
  virtual double period() const = 0;  // T, s
  virtual double order() const = 0;   // mu
  virtual long samples() const = 0;   // step() calls since reset()
  double time() const { return samples() > 0 ? static_cast<double>(samples() - 1) * period() : 0.0; }
  virtual std::string name() const = 0;
  // method.md §2.2.6: takes the input to have been constant at u0 (rate 0) at the `samples`
  // sampling instants before the next step(), i.e. over a history of samples·T; then the first
  // real sample continues from there. Call right after reset(). No allocation.
  void start_with_history(const Eigen::Ref<const Eigen::VectorXd>& u0, long samples) {
    for (long k = 0; k < samples; ++k) step(u0, zero_rate_);
  }

 protected:
  Eigen::VectorXd zero_rate_;  // zeros (n), sized by the implementations' constructors
};

// One first-order section H(s) = c / (s + p) + d, realised as x' = -p x + u, y = c x + d u.
// A biproper (s + z)/(s + p) has c = z - p, d = 1; a strictly proper 1/(s + p) has c = 1, d = 0.
struct FirstOrderSection {
  double pole = 0.0;  // p > 0, rad/s
  double c = 0.0;     // rad/s
  double d = 0.0;     // dimensionless
};

// How each section sees its input between samples.
//   zero_order:  held over (t_{k-1}, t_k] at its value at t_k (method.md §2.2.4's formula
//                x ← e^{-pT} x + (1-e^{-pT})/p·u, "update, then output"); O(T).
//   first_order: linear between its samples at t_{k-1} and t_k, x ← e^{-pT} x + g0 u_{k-1} + g1 u_k
//                (exact for a piecewise-linear input); O(T²). The default: measured on
//                f = sin 3t, mu = 0.5, T = 1e-4 s against T = 1e-6 s, the Oustaloup derivative
//                output is off by 1.2 % with zero_order (its fast sections have p T ~ 0.1) and
//                by 3e-6 with first_order; the value by 1e-4 and 1e-8. Same cost.
enum class InputHold { zero_order, first_order };

// A rational approximation G(s) = gain · ∏_i H_i(s) realised per channel as a cascade of
// first-order sections (method.md §2.2.4), each discretised exactly under its input hold (above), the
// input of section i+1 being the output of section i at the same sample ("update, then
// output"), so the cascade is stable for any T > 0 and uses the current sample.
// The derivative output is exact for the continuous cascade at the current states: with
// u_1 = f, u̇_1 = f', each section gives ẏ_i = c_i(-p_i x_i + u_i) + d_i u̇_i and feeds
// (y_i, ẏ_i) to the next; derivative() = gain · ẏ_last. Error sources: the rational
// approximation (Oustaloup, [1e-3, 1e3] rad/s, N = 5, on f = 1 and f = t: <= 1.4 % relative on
// [0.1, 20] s, up to 14 % at t = 0.01 s; see the tests) and the hold.
class SectionCascadeIntegral : public FractionalIntegral {
 public:
  void reset() override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& du) override;
  const Eigen::VectorXd& value() const override { return value_; }
  const Eigen::VectorXd& derivative() const override { return derivative_; }
  int channels() const override { return static_cast<int>(value_.size()); }
  double period() const override { return period_; }
  double order() const override { return mu_; }
  long samples() const override { return samples_; }
  std::string name() const override { return name_; }

  // The continuous filter's frequency response G(j omega); omega in rad/s.
  std::complex<double> frequency_response(double omega) const;
  double gain() const { return gain_; }
  InputHold hold() const { return hold_; }
  const std::vector<FirstOrderSection>& sections() const { return sections_; }

 protected:
  // Throws std::invalid_argument unless n >= 1 and T > 0 (finite).
  SectionCascadeIntegral(std::string name, double mu, int n, double period, double gain,
                         std::vector<FirstOrderSection> sections, InputHold hold);

 private:
  std::string name_;
  double mu_;
  double period_;
  double gain_;
  std::vector<FirstOrderSection> sections_;
  InputHold hold_;
  Eigen::VectorXd decay_;                 // e^{-p_i T} (sections)
  Eigen::VectorXd gain_prev_;             // g0_i: weight of the section input at t_{k-1}, s (sections)
  Eigen::VectorXd gain_now_;              // g1_i: weight of the section input at t_k, s (sections)
  Eigen::MatrixXd state_;                 // x, column i = section i for all channels (n × sections)
  Eigen::MatrixXd prev_input_;            // section inputs at t_{k-1} (n × sections)
  Eigen::VectorXd signal_, signal_rate_;  // work: y_i and ẏ_i along the cascade (n)
  Eigen::VectorXd value_, derivative_;
  long samples_ = 0;
};

// Settings of the Oustaloup filter for s^r, r = -mu (method.md §2.2.2). The initial values mirror the
// config defaults (method.md §2.2.2: [1e-3, 1e3] rad/s, N = 5); mu has none and must be set.
struct OustaloupSettings {
  double mu = std::numeric_limits<double>::quiet_NaN();  // in (0, 1)
  double omega_b = 1e-3;                                 // rad/s, > 0
  double omega_h = 1e3;                                  // rad/s, > omega_b
  int order = 5;                                         // N >= 0: 2N+1 pole/zero pairs
  InputHold hold = InputHold::first_order;
};

// Oustaloup: G(s) = omega_h^r ∏_{k=-N..N} (s + w'_k)/(s + w_k), r = -mu,
// w'_k = omega_b (omega_h/omega_b)^((k+N+(1-r)/2)/(2N+1)), w_k likewise with (1+r)/2 (method.md (2.11)).
// Biproper (high-frequency gain omega_h^-mu), 2N+1 biproper sections.
class OustaloupIntegral final : public SectionCascadeIntegral {
 public:
  // n: channels; period: T, s. Throws std::invalid_argument naming the bad field.
  OustaloupIntegral(const OustaloupSettings& settings, int n, double period);
  std::unique_ptr<FractionalIntegral> clone() const override;
};

// Settings of Xue's refined (modified) Oustaloup filter. Initial values mirror the config
// defaults (method.md §2.2.3: b = 10, d = 9); mu must be set.
struct RefinedOustaloupSettings {
  double mu = std::numeric_limits<double>::quiet_NaN();  // in (0, 1)
  double omega_b = 1e-3;                                 // rad/s, > 0
  double omega_h = 1e3;                                  // rad/s, > omega_b
  int order = 5;                                         // N >= 0
  double b = 10.0;                                       // > 0
  double d = 9.0;                                        // > 0
  InputHold hold = InputHold::first_order;
};

// Xue's refined (modified) Oustaloup filter for s^q, 0 < q < 1. Formula as implemented in
// Xue's FOTF toolbox `new_fod.m` and in FOMCON's `new_fod.m` (D. Xue, C. Zhao, Y.Q. Chen,
// "A modified approximation method of fractional order system", IEEE ICMA 2006):
//   s^q ≈ (d omega_h / b)^q · (d s² + b omega_h s) / (d(1-q) s² + b omega_h s + d q)
//         · ∏_{k=-N..N} (s + w'_k)/(s + w_k)   (w'_k, w_k of Oustaloup with r = q).
// Applied directly with q = -mu its denominator has a positive real root (constant term
// -d mu < 0): an unstable filter. So we split off the integer part, s^-mu = s^-1 · s^(1-mu),
// q = 1 - mu. The factor's zero at s = 0 cancels the 1/s, leaving
//   G(s) = (d omega_h/b)^q · (d s + b omega_h) / (d mu s² + b omega_h s + d (1-mu)) · ∏(...),
// strictly proper and stable with two real poles (needs (b omega_h)² > 4 d² mu (1-mu), checked),
// realised as (1/mu)·(s + b omega_h/d)/(s + p_fast) · 1/(s + p_slow) plus the 2N+1 Oustaloup
// sections (the 1/mu goes into gain()). Measured property of the published gain: in mid band
// the filter is (d/b)^q s^-mu (0.9^(1-mu): -3 % to -7 % for mu in [0.3, 0.8]); its phase and its
// band edges are better than plain Oustaloup's. We keep the published gain.
class RefinedOustaloupIntegral final : public SectionCascadeIntegral {
 public:
  RefinedOustaloupIntegral(const RefinedOustaloupSettings& settings, int n, double period);
  std::unique_ptr<FractionalIntegral> clone() const override;
};

// Settings of the Grünwald–Letnikov sum.
struct GrunwaldLetnikovSettings {
  double mu = std::numeric_limits<double>::quiet_NaN();  // in (0, 1)
  int memory = 0;                                        // 0 = full memory; L >= 1 = short memory of L past samples
  long max_samples = 0;                                  // full memory only: buffer capacity (>= 1), e.g. horizon/T + 1
};

// Grünwald–Letnikov (method.md §2.2.5, the reference method):
//   D^{-mu} f(t_k) ≈ T^mu Σ_{j=0}^{min(k, L)} w_j f(t_{k-j}),  w_0 = 1, w_j = w_{j-1}(1 - (1-mu)/j)
// (the coefficients of (1 - z)^{-mu}; all positive). Full memory: L = k, O(k n) per step, the
// ring buffer holds max_samples samples; past that the oldest samples are dropped (it continues
// as short memory with L = max_samples - 1 rather than fail inside a control loop).
// derivative() is the backward difference (y_k - y_{k-1})/T (y_{-1} = 0); with full memory this
// equals the Grünwald–Letnikov sum of order 1 - mu exactly. du is not used. First order in T:
// for f = 1 the relative error at t_k is ≈ mu(1+mu)/(2k).
class GrunwaldLetnikovIntegral final : public FractionalIntegral {
 public:
  GrunwaldLetnikovIntegral(const GrunwaldLetnikovSettings& settings, int n, double period);
  void reset() override;
  void step(const Eigen::Ref<const Eigen::VectorXd>& u, const Eigen::Ref<const Eigen::VectorXd>& du) override;
  const Eigen::VectorXd& value() const override { return value_; }
  const Eigen::VectorXd& derivative() const override { return derivative_; }
  std::unique_ptr<FractionalIntegral> clone() const override;
  int channels() const override { return static_cast<int>(value_.size()); }
  double period() const override { return period_; }
  double order() const override { return mu_; }
  long samples() const override { return samples_; }
  std::string name() const override { return "grunwald_letnikov"; }
  int memory() const { return memory_; }  // 0 = full

 private:
  double mu_;
  double period_;
  int memory_;
  double scale_;             // T^mu
  Eigen::VectorXd weights_;  // w_j, j = 0 .. capacity-1
  Eigen::MatrixXd history_;  // ring buffer of samples, one column per sample (n × capacity)
  long head_ = -1;           // column of the newest sample
  Eigen::VectorXd value_, derivative_;
  long samples_ = 0;
};

// How D^{-mu} is approximated (method.md §2.2), as the config selects it: everything but the
// order mu, which is a parameter of the law (laws.hpp). Initial values mirror the config
// defaults.
struct FractionalApproximation {
  std::string method = "oustaloup";      // "oustaloup" | "refined_oustaloup" | "grunwald_letnikov"
  double omega_b = 1e-3, omega_h = 1e3;  // rad/s (filters)
  int order = 5;                         // N (filters)
  // filters: "first_order" | "zero_order" (method.md §2.2.4: the zero-order formula is the
  // paper's; first_order is our default, see InputHold).
  std::string hold = "first_order";
  double refined_b = 10.0, refined_d = 9.0;  // refined_oustaloup
  int memory = 0;                            // grunwald_letnikov: 0 = full, else L samples
  double horizon = 20.0;                     // s; grunwald_letnikov full memory sizes its buffer to horizon/T + 1
  // s: the input is taken as constant at its t = 0 value over [−history, 0) (method.md §2.2.6),
  // so D^{−μ} and its derivative are bounded at t = 0; 0 = no history (the literal reading,
  // whose derivative grows like t^{−μ} at the start).
  double history = 0.0;
};

// The approximation plus the order mu: what make_fractional_integral builds from.
struct FractionalSettings : FractionalApproximation {
  double mu = std::numeric_limits<double>::quiet_NaN();  // in (0, 1)
};

// The integral selected by settings.method for n channels and sample period T (s). Throws
// std::invalid_argument on an unknown method or any out-of-range field (named in the message).
std::unique_ptr<FractionalIntegral> make_fractional_integral(const FractionalSettings& settings, int n, double period);

}  // namespace armtune
