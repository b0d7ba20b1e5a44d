// ControllerSpec -> lane arrays (lane_laws.hpp).
#include "armtune/toolkit/lanes/lane_laws.hpp"

#include <stdexcept>
#include <string>

#include "armtune/toolkit/fractional.hpp"
#include "armtune/toolkit/rbf_network.hpp"

namespace armtune::lanes {

namespace {

int law_kind(const std::string& law) {
  if (law == "computed-torque") return kComputedTorque;
  if (law == "itsmc") return kItsmc;
  if (law == "st-itsmc") return kStItsmc;
  if (law == "rbf-iitsmc") return kRbfIitsmc;
  throw std::invalid_argument("controller law '" + law + "' is unknown to the lane kernel");
}

// The fractional settings with the surface's order (controller.cpp: spec.mu is the one tuned).
FractionalSettings fractional_of(const ControllerSpec& spec) {
  FractionalSettings f = spec.fractional;
  f.mu = spec.mu;
  return f;
}

}  // namespace

LawLayout law_layout(const ControllerSpec& spec, int n, double period) {
  LawLayout w;
  w.law = law_kind(spec.law);
  w.n = n;
  int next = 0;
  const auto vec = [&]() {
    const int at = next;
    next += n;
    return at;
  };
  const auto one = [&]() { return next++; };
  if (w.law == kComputedTorque) {
    w.kp = vec();
    w.kd = vec();
  } else if (w.law == kItsmc || w.law == kStItsmc) {
    w.K1 = vec();
    w.K2 = vec();
    w.alpha = one();
    if (w.law == kItsmc) {
      w.K = vec();
      w.eta = vec();
      w.Phi = vec();
    } else {
      w.k1 = vec();
      w.k2 = vec();
    }
  } else {
    const FractionalSettings f = fractional_of(spec);
    if (f.method == "grunwald_letnikov")
      throw std::invalid_argument(
          "fractional.method = \"grunwald_letnikov\": the lane kernel supports \"oustaloup\" and "
          "\"refined_oustaloup\"; Grünwald–Letnikov runs on the scalar path only (lanes = 1)");
    const std::unique_ptr<FractionalIntegral> filter = make_fractional_integral(f, n, period);
    const auto& cascade = dynamic_cast<const SectionCascadeIntegral&>(*filter);
    w.sections = static_cast<int>(cascade.sections().size());
    w.first_order_hold = cascade.hold() == InputHold::first_order;
    w.refined = f.method == "refined_oustaloup";
    w.order = f.order;
    w.nodes = RbfNetwork(spec.rbf, n, period).nodes();
    w.kp = vec();
    w.ki = vec();
    w.K = vec();
    w.eta = vec();
    w.Phi = vec();
    w.gamma = vec();
    for (int* s : {&w.mu, &w.alpha, &w.delta, &w.sigma, &w.omega_b, &w.omega_h, &w.refined_b, &w.refined_d}) *s = one();
    w.centres = next;
    next += w.nodes * n;
    w.widths = next;
    next += w.nodes;
    w.gain = one();
    for (int* s : {&w.sec_decay, &w.sec_prev, &w.sec_now, &w.sec_c, &w.sec_d, &w.sec_pole}) {
      *s = next;
      next += w.sections;
    }
    w.inv_two_b2 = next;
    next += w.nodes;
    w.rbf_decay = vec();
    w.rbf_drive = vec();
  }
  w.slots = next;
  return w;
}

void write_lane_parameters(const ControllerSpec& spec, const LawLayout& layout, double period, double* params,
                           int width, int lane) {
  const int n = layout.n;
  validate(spec, n);
  const LawLayout shape = law_layout(spec, n, period);
  if (shape.law != layout.law || shape.sections != layout.sections || shape.nodes != layout.nodes ||
      shape.refined != layout.refined || shape.first_order_hold != layout.first_order_hold ||
      shape.order != layout.order)
    throw std::invalid_argument("controller " + spec.law +
                                ": its law, RBF nodes or fractional method/order/hold differ from the batch's");
  const auto put = [&](int slot, double value) { params[slot * width + lane] = value; };
  const auto put_vec = [&](int slot, const Eigen::VectorXd& v) {
    for (int i = 0; i < n; ++i) put(slot + i, v[i]);
  };
  switch (layout.law) {
    case kComputedTorque:
      put_vec(layout.kp, spec.ct_kp);
      put_vec(layout.kd, spec.ct_kd);
      return;
    case kItsmc:
    case kStItsmc:
      put_vec(layout.K1, spec.K1);
      put_vec(layout.K2, spec.K2);
      put(layout.alpha, spec.alpha);
      if (layout.law == kItsmc) {
        put_vec(layout.K, spec.K);
        put_vec(layout.eta, spec.eta);
        put_vec(layout.Phi, spec.Phi);
      } else {
        put_vec(layout.k1, spec.k1);
        put_vec(layout.k2, spec.k2);
      }
      return;
    default:
      break;
  }
  put_vec(layout.kp, spec.kp);
  put_vec(layout.ki, spec.ki);
  put_vec(layout.K, spec.K);
  put_vec(layout.eta, spec.eta);
  put_vec(layout.Phi, spec.Phi);
  put_vec(layout.gamma, spec.rbf.gamma);
  put(layout.mu, spec.mu);
  put(layout.alpha, spec.alpha);
  put(layout.delta, spec.delta);
  put(layout.sigma, spec.rbf.sigma);
  put(layout.omega_b, spec.fractional.omega_b);
  put(layout.omega_h, spec.fractional.omega_h);
  put(layout.refined_b, spec.fractional.refined_b);
  put(layout.refined_d, spec.fractional.refined_d);
  // The network as the scalar law builds it (validates; its centres and widths).
  const RbfNetwork network(spec.rbf, n, period);
  for (int i = 0; i < layout.nodes; ++i) {
    for (int k = 0; k < n; ++k) put(layout.centres + i * n + k, network.centres()(k, i));
    put(layout.widths + i, network.widths()[i]);
  }
}

}  // namespace armtune::lanes
