// method.md §2.2: numerics of the Riemann–Liouville fractional integral D^{-mu}.
#include "armtune/toolkit/fractional.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace armtune {

namespace {

std::string num(double v) { return std::to_string(v); }

void check_mu(double mu, const char* field) {
  if (!(mu > 0.0 && mu < 1.0)) throw std::invalid_argument(std::string(field) + " must be in (0, 1), got " + num(mu));
}

void check_band(double omega_b, double omega_h, int order, const char* prefix) {
  const std::string p(prefix);
  if (!(omega_b > 0.0) || !std::isfinite(omega_b))
    throw std::invalid_argument(p + "omega_b must be finite and > 0 rad/s, got " + num(omega_b));
  if (!(omega_h > omega_b) || !std::isfinite(omega_h))
    throw std::invalid_argument(p + "omega_h must be finite and > omega_b (" + num(omega_b) + ") rad/s, got " +
                                num(omega_h));
  if (order < 0 || order > 100)
    throw std::invalid_argument(p + "order must be in [0, 100], got " + std::to_string(order));
}

// The 2N+1 Oustaloup sections (s + w'_k)/(s + w_k) for s^r over [omega_b, omega_h] (method.md §2.2.2).
void append_oustaloup_sections(double r, double omega_b, double omega_h, int order,
                               std::vector<FirstOrderSection>& out) {
  const double ratio = omega_h / omega_b;
  const double m = 2.0 * order + 1.0;
  for (int k = -order; k <= order; ++k) {
    const double zero = omega_b * std::pow(ratio, (k + order + 0.5 * (1.0 - r)) / m);
    const double pole = omega_b * std::pow(ratio, (k + order + 0.5 * (1.0 + r)) / m);
    out.push_back({pole, zero - pole, 1.0});
  }
}

void check_oustaloup(const OustaloupSettings& s) {
  check_mu(s.mu, "oustaloup.mu");
  check_band(s.omega_b, s.omega_h, s.order, "oustaloup.");
}

std::vector<FirstOrderSection> oustaloup_sections(const OustaloupSettings& s) {
  check_oustaloup(s);
  std::vector<FirstOrderSection> sections;
  append_oustaloup_sections(-s.mu, s.omega_b, s.omega_h, s.order, sections);
  return sections;
}

// K = omega_h^r, r = -mu (method.md (2.11)).
double oustaloup_gain(const OustaloupSettings& s) {
  check_oustaloup(s);
  return std::pow(s.omega_h, -s.mu);
}

void check_refined(const RefinedOustaloupSettings& s) {
  check_mu(s.mu, "refined_oustaloup.mu");
  check_band(s.omega_b, s.omega_h, s.order, "refined_oustaloup.");
  if (!(s.b > 0.0) || !std::isfinite(s.b))
    throw std::invalid_argument("refined_oustaloup.b must be finite and > 0, got " + num(s.b));
  if (!(s.d > 0.0) || !std::isfinite(s.d))
    throw std::invalid_argument("refined_oustaloup.d must be finite and > 0, got " + num(s.d));
  const double bw = s.b * s.omega_h;
  if (!(bw * bw > 4.0 * s.d * s.d * s.mu * (1.0 - s.mu)))
    throw std::invalid_argument("refined_oustaloup: (b omega_h)^2 must exceed 4 d^2 mu (1-mu) (real poles), got b = " +
                                num(s.b) + ", d = " + num(s.d) + ", omega_h = " + num(s.omega_h));
}

std::vector<FirstOrderSection> refined_sections(const RefinedOustaloupSettings& s) {
  check_refined(s);
  // (d s + b wh) / (d mu s² + b wh s + d(1-mu)) = (1/mu) (s + z)/((s + p_fast)(s + p_slow)).
  const double a2 = s.d * s.mu, a1 = s.b * s.omega_h, a0 = s.d * (1.0 - s.mu);
  const double p_fast = (a1 + std::sqrt(a1 * a1 - 4.0 * a2 * a0)) / (2.0 * a2);  // no cancellation
  const double p_slow = a0 / (a2 * p_fast);                                      // product of the roots is a0/a2
  const double zero = s.b * s.omega_h / s.d;
  std::vector<FirstOrderSection> sections;
  sections.push_back({p_fast, zero - p_fast, 1.0});
  append_oustaloup_sections(1.0 - s.mu, s.omega_b, s.omega_h, s.order, sections);
  sections.push_back({p_slow, 1.0, 0.0});
  return sections;
}

// (d omega_h / b)^q with q = 1 - mu, times the 1/mu of the factored second-order term.
double refined_gain(const RefinedOustaloupSettings& s) {
  check_refined(s);
  return std::pow(s.d * s.omega_h / s.b, 1.0 - s.mu) / s.mu;
}

void check_channels_period(int n, double period) {
  if (n < 1) throw std::invalid_argument("fractional integral: n (channels) must be >= 1, got " + std::to_string(n));
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument("fractional integral: period T must be finite and > 0 s, got " + num(period));
}

}  // namespace

FractionalIntegral::~FractionalIntegral() = default;

// ---------------------------------------------------------------- section cascade

SectionCascadeIntegral::SectionCascadeIntegral(std::string name, double mu, int n, double period, double gain,
                                               std::vector<FirstOrderSection> sections, InputHold hold)
    : name_(std::move(name)), mu_(mu), period_(period), gain_(gain), sections_(std::move(sections)), hold_(hold) {
  check_channels_period(n, period);
  const Eigen::Index m = static_cast<Eigen::Index>(sections_.size());
  decay_.resize(m);
  gain_prev_.resize(m);
  gain_now_.resize(m);
  for (Eigen::Index i = 0; i < m; ++i) {
    const double x = sections_[static_cast<std::size_t>(i)].pole * period;  // p T
    decay_[i] = std::exp(-x);
    const double held = -std::expm1(-x) / x;  // (1 - e^{-x})/x without cancellation
    if (hold == InputHold::zero_order) {
      gain_prev_[i] = 0.0;
      gain_now_[i] = period * held;  // (1 - e^{-pT})/p
    } else {
      // Linear input over the period: g1 = T (1 - held)/x, g0 = T (held - e^{-x})/x; series
      // below x = 1e-2 (truncation < 1e-13 relative), where the differences cancel.
      if (x < 1e-2) {
        gain_now_[i] = period * (0.5 - x / 6.0 + x * x / 24.0 - x * x * x / 120.0 + x * x * x * x / 720.0);
        gain_prev_[i] = period * (0.5 - x / 3.0 + x * x / 8.0 - x * x * x / 30.0 + x * x * x * x / 144.0);
      } else {
        gain_now_[i] = period * (1.0 - held) / x;
        gain_prev_[i] = period * (held - decay_[i]) / x;
      }
    }
  }
  zero_rate_.setZero(n);
  state_.setZero(n, m);
  prev_input_.setZero(n, m);
  signal_.setZero(n);
  signal_rate_.setZero(n);
  value_.setZero(n);
  derivative_.setZero(n);
}

void SectionCascadeIntegral::reset() {
  state_.setZero();
  prev_input_.setZero();
  value_.setZero();
  derivative_.setZero();
  samples_ = 0;
}

void SectionCascadeIntegral::step(const Eigen::Ref<const Eigen::VectorXd>& u,
                                  const Eigen::Ref<const Eigen::VectorXd>& du) {
  // Raw loops over the (independent) channels of each section: the per-tick cost of method.md §2.2.4's
  // cascade, without the dynamic-size Eigen column expressions' overhead (n = 6 is short).
  const Eigen::Index n = signal_.size();
  double* sig = signal_.data();
  double* rate = signal_rate_.data();
  for (Eigen::Index j = 0; j < n; ++j) {
    sig[j] = u[j];
    rate[j] = du[j];
  }
  const bool advance = samples_ > 0;  // the first sample is t = 0: zero state, no advance
  for (std::size_t i = 0; i < sections_.size(); ++i) {
    const FirstOrderSection& s = sections_[i];
    const Eigen::Index col = static_cast<Eigen::Index>(i);
    double* x = state_.col(col).data();
    double* prev = prev_input_.col(col).data();
    const double decay = decay_[col], g_prev = gain_prev_[col], g_now = gain_now_[col];
    const double c = s.c, d = s.d, pole = s.pole;
    if (advance) {
      for (Eigen::Index j = 0; j < n; ++j) x[j] = decay * x[j] + g_prev * prev[j] + g_now * sig[j];
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const double in = sig[j];
      const double xj = x[j];
      prev[j] = in;
      // ẏ = c (−p x + u) + d u̇, then y = c x + d u (ẏ first: it needs the section's input u).
      rate[j] = c * (in - pole * xj) + d * rate[j];
      sig[j] = c * xj + d * in;
    }
  }
  value_ = gain_ * signal_;
  derivative_ = gain_ * signal_rate_;
  ++samples_;
}

std::complex<double> SectionCascadeIntegral::frequency_response(double omega) const {
  const std::complex<double> s(0.0, omega);
  std::complex<double> g(gain_, 0.0);
  for (const FirstOrderSection& sec : sections_) g *= sec.c / (s + sec.pole) + sec.d;
  return g;
}

OustaloupIntegral::OustaloupIntegral(const OustaloupSettings& settings, int n, double period)
    : SectionCascadeIntegral("oustaloup", settings.mu, n, period, oustaloup_gain(settings),
                             oustaloup_sections(settings), settings.hold) {}

std::unique_ptr<FractionalIntegral> OustaloupIntegral::clone() const {
  return std::make_unique<OustaloupIntegral>(*this);
}

RefinedOustaloupIntegral::RefinedOustaloupIntegral(const RefinedOustaloupSettings& settings, int n, double period)
    : SectionCascadeIntegral("refined_oustaloup", settings.mu, n, period, refined_gain(settings),
                             refined_sections(settings), settings.hold) {}

std::unique_ptr<FractionalIntegral> RefinedOustaloupIntegral::clone() const {
  return std::make_unique<RefinedOustaloupIntegral>(*this);
}

// ---------------------------------------------------------------- Grünwald–Letnikov

GrunwaldLetnikovIntegral::GrunwaldLetnikovIntegral(const GrunwaldLetnikovSettings& settings, int n, double period)
    : mu_(settings.mu), period_(period), memory_(settings.memory) {
  check_mu(settings.mu, "grunwald_letnikov.mu");
  check_channels_period(n, period);
  if (settings.memory < 0)
    throw std::invalid_argument("grunwald_letnikov.memory must be >= 0 (0 = full), got " +
                                std::to_string(settings.memory));
  long capacity = 0;
  if (settings.memory == 0) {
    if (settings.max_samples < 1 || settings.max_samples > 100000000L)
      throw std::invalid_argument("grunwald_letnikov.max_samples must be in [1, 1e8] with full memory, got " +
                                  std::to_string(settings.max_samples));
    capacity = settings.max_samples;
  } else {
    capacity = static_cast<long>(settings.memory) + 1;
  }
  scale_ = std::pow(period, settings.mu);
  weights_.resize(capacity);
  weights_[0] = 1.0;
  for (long j = 1; j < capacity; ++j)
    weights_[j] = weights_[j - 1] * (1.0 - (1.0 - settings.mu) / static_cast<double>(j));
  zero_rate_.setZero(n);
  history_.setZero(n, capacity);
  value_.setZero(n);
  derivative_.setZero(n);
}

void GrunwaldLetnikovIntegral::reset() {
  history_.setZero();
  head_ = -1;
  value_.setZero();
  derivative_.setZero();
  samples_ = 0;
}

void GrunwaldLetnikovIntegral::step(const Eigen::Ref<const Eigen::VectorXd>& u,
                                    const Eigen::Ref<const Eigen::VectorXd>& /*du*/) {
  const long capacity = history_.cols();
  head_ = (head_ + 1) % capacity;
  history_.col(head_) = u;
  ++samples_;
  const long terms = samples_ < capacity ? samples_ : capacity;  // j = 0 .. terms-1
  // derivative = (y_k - y_{k-1}) / T: keep -y_{k-1}/T, add y_k/T below.
  derivative_ = -value_ / period_;
  value_.setZero();
  // Newest first: columns head_, head_-1, ..., 0, then capacity-1, ... (ring order).
  long j = 0;
  for (long c = head_; c >= 0 && j < terms; --c, ++j) value_ += weights_[j] * history_.col(c);
  for (long c = capacity - 1; j < terms; --c, ++j) value_ += weights_[j] * history_.col(c);
  value_ *= scale_;
  derivative_ += value_ / period_;
}

std::unique_ptr<FractionalIntegral> GrunwaldLetnikovIntegral::clone() const {
  return std::make_unique<GrunwaldLetnikovIntegral>(*this);
}

// ---------------------------------------------------------------- factory

std::unique_ptr<FractionalIntegral> make_fractional_integral(const FractionalSettings& settings, int n, double period) {
  check_channels_period(n, period);
  InputHold hold = InputHold::first_order;
  if (settings.method != "grunwald_letnikov") {
    if (settings.hold == "zero_order")
      hold = InputHold::zero_order;
    else if (settings.hold != "first_order")
      throw std::invalid_argument("fractional.hold must be \"first_order\" or \"zero_order\", got \"" + settings.hold +
                                  "\"");
  }
  if (settings.method == "oustaloup") {
    OustaloupSettings s;
    s.mu = settings.mu;
    s.omega_b = settings.omega_b;
    s.omega_h = settings.omega_h;
    s.order = settings.order;
    s.hold = hold;
    return std::make_unique<OustaloupIntegral>(s, n, period);
  }
  if (settings.method == "refined_oustaloup") {
    RefinedOustaloupSettings s;
    s.mu = settings.mu;
    s.omega_b = settings.omega_b;
    s.omega_h = settings.omega_h;
    s.order = settings.order;
    s.b = settings.refined_b;
    s.d = settings.refined_d;
    s.hold = hold;
    return std::make_unique<RefinedOustaloupIntegral>(s, n, period);
  }
  if (settings.method == "grunwald_letnikov") {
    GrunwaldLetnikovSettings s;
    s.mu = settings.mu;
    s.memory = settings.memory;
    if (settings.memory == 0) {
      if (!(settings.horizon > 0.0) || !std::isfinite(settings.horizon))
        throw std::invalid_argument("fractional.horizon must be finite and > 0 s, got " + num(settings.horizon));
      // t_0, rounding and the samples of the history before t = 0
      const double samples = std::ceil((settings.horizon + settings.history) / period) + 2.0;
      if (samples > 1e8)
        throw std::invalid_argument("fractional.horizon / T must be <= 1e8 samples, got " + num(samples));
      s.max_samples = static_cast<long>(samples);
    }
    return std::make_unique<GrunwaldLetnikovIntegral>(s, n, period);
  }
  throw std::invalid_argument(
      "fractional.method must be \"oustaloup\", \"refined_oustaloup\" or "
      "\"grunwald_letnikov\", got \"" +
      settings.method + "\"");
}

}  // namespace armtune
