// method.md §2.3: Gaussian RBF network and its sigma-modified weight law.
#include "armtune/toolkit/rbf_network.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace armtune {

namespace {
std::string num(double v) { return std::to_string(v); }

// out_j = Σ_i W_ij h_i = (Wᵀ h)_j; W m × n, h (m), out (n).
void weighted_sum(const Eigen::MatrixXd& W, const Eigen::VectorXd& h, Eigen::VectorXd& out) {
  const Eigen::Index m = h.size();
  const double* hv = h.data();
  for (Eigen::Index j = 0; j < W.cols(); ++j) {
    const double* w = W.col(j).data();
    double y = 0.0;
    for (Eigen::Index i = 0; i < m; ++i) y += w[i] * hv[i];
    out[j] = y;
  }
}
}  // namespace

RbfNetwork::RbfNetwork(const RbfSettings& settings, int n, double period) : period_(period) {
  if (n < 1) throw std::invalid_argument("rbf: n (inputs) must be >= 1, got " + std::to_string(n));
  if (!(period > 0.0) || !std::isfinite(period))
    throw std::invalid_argument("rbf: period T must be finite and > 0 s, got " + num(period));
  if (!(settings.sigma >= 0.0) || !std::isfinite(settings.sigma))
    throw std::invalid_argument("rbf.sigma must be finite and >= 0, got " + num(settings.sigma));
  if (settings.gamma.size() != n)
    throw std::invalid_argument("rbf.gamma must have n = " + std::to_string(n) + " entries, got " +
                                std::to_string(settings.gamma.size()));
  for (Eigen::Index j = 0; j < n; ++j)
    if (!(settings.gamma[j] >= 0.0) || !std::isfinite(settings.gamma[j]))
      throw std::invalid_argument("rbf.gamma[" + std::to_string(j) +
                                  "] must be finite and >= 0, got " + num(settings.gamma[j]));

  Eigen::Index m = 0;
  if (settings.centres.size() > 0) {
    if (settings.centres.cols() != n)
      throw std::invalid_argument("rbf.centres must be m × n with n = " + std::to_string(n) +
                                  " columns, got " + std::to_string(settings.centres.cols()));
    if (!settings.centres.allFinite()) throw std::invalid_argument("rbf.centres must be finite");
    m = settings.centres.rows();
    centres_ = settings.centres.transpose();
  } else {
    if (settings.nodes < 1)
      throw std::invalid_argument("rbf.nodes (m) must be >= 1, got " +
                                  std::to_string(settings.nodes));
    if (!std::isfinite(settings.centre_lo) || !std::isfinite(settings.centre_hi) ||
        !(settings.centre_hi >= settings.centre_lo))
      throw std::invalid_argument("rbf.centre_lo/centre_hi must be finite with hi >= lo, got [" +
                                  num(settings.centre_lo) + ", " + num(settings.centre_hi) + "]");
    m = settings.nodes;
    centres_.resize(n, m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const double c = m == 1 ? 0.5 * (settings.centre_lo + settings.centre_hi)
                              : settings.centre_lo + static_cast<double>(i) *
                                                         (settings.centre_hi - settings.centre_lo) /
                                                         static_cast<double>(m - 1);
      centres_.col(i).setConstant(c);
    }
  }
  if (settings.widths.size() > 0) {
    if (settings.widths.size() != m)
      throw std::invalid_argument("rbf.widths must have m = " + std::to_string(m) +
                                  " entries, got " + std::to_string(settings.widths.size()));
    widths_ = settings.widths;
  } else {
    widths_.setConstant(m, settings.width);
  }
  for (Eigen::Index i = 0; i < m; ++i)
    if (!(widths_[i] > 0.0) || !std::isfinite(widths_[i]))
      throw std::invalid_argument("rbf.width (b_" + std::to_string(i) +
                                  ") must be finite and > 0, got " + num(widths_[i]));
  inv_two_b2_ = (2.0 * widths_.array().square()).inverse().matrix();

  decay_.resize(n);
  drive_.resize(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double g = settings.gamma[j];
    if (settings.sigma > 0.0) {
      decay_[j] = std::exp(-g * settings.sigma * period);
      drive_[j] = -std::expm1(-g * settings.sigma * period) / settings.sigma;
    } else {
      decay_[j] = 1.0;
      drive_[j] = g * period;
    }
  }
  weights_.setZero(m, n);
  hidden_.setZero(m);
  output_.setZero(n);
}

void RbfNetwork::reset() {
  weights_.setZero();
  hidden_.setZero();
  output_.setZero();
}

// The per-tick loops are written out on raw columns: with m ≈ 7 and n = 6 Eigen's dynamic-size
// matrix–vector product and column expressions cost more in dispatch than in arithmetic.
void RbfNetwork::compute_hidden(const Eigen::Ref<const Eigen::VectorXd>& s) {
  const Eigen::Index n = centres_.rows();
  const double* sv = s.data();
  for (Eigen::Index i = 0; i < hidden_.size(); ++i) {
    const double* c = centres_.col(i).data();
    double d2 = 0.0;
    for (Eigen::Index k = 0; k < n; ++k) {
      const double diff = c[k] - sv[k];
      d2 += diff * diff;
    }
    hidden_[i] = std::exp(-d2 * inv_two_b2_[i]);
  }
}

void RbfNetwork::apply_law(const Eigen::Ref<const Eigen::VectorXd>& s) {
  // ŵ_j ← e^{−γ_j σ T} ŵ_j + drive_j s_j h (method.md (2.23), exact under the held h and s)
  const Eigen::Index m = hidden_.size();
  const double* h = hidden_.data();
  for (Eigen::Index j = 0; j < weights_.cols(); ++j) {
    double* w = weights_.col(j).data();
    const double decay = decay_[j], push = drive_[j] * s[j];
    for (Eigen::Index i = 0; i < m; ++i) w[i] = decay * w[i] + push * h[i];
  }
}

const Eigen::VectorXd& RbfNetwork::evaluate(const Eigen::Ref<const Eigen::VectorXd>& s) {
  compute_hidden(s);
  weighted_sum(weights_, hidden_, output_);
  return output_;
}

void RbfNetwork::adapt(const Eigen::Ref<const Eigen::VectorXd>& s) {
  compute_hidden(s);
  apply_law(s);
}

const Eigen::VectorXd& RbfNetwork::evaluate_and_adapt(const Eigen::Ref<const Eigen::VectorXd>& s) {
  compute_hidden(s);
  weighted_sum(weights_, hidden_, output_);
  apply_law(s);
  return output_;
}

void RbfNetwork::set_weights(const Eigen::Ref<const Eigen::MatrixXd>& w) {
  if (w.rows() != weights_.rows() || w.cols() != weights_.cols())
    throw std::invalid_argument("rbf weights must be " + std::to_string(weights_.rows()) + " × " +
                                std::to_string(weights_.cols()));
  weights_ = w;
}

}  // namespace armtune
