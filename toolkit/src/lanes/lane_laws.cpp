// ControllerSpec -> lane arrays (lane_laws.hpp).
#include "armtune/toolkit/lanes/lane_laws.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <variant>

#include "armtune/toolkit/fractional.hpp"
#include "armtune/toolkit/rbf_network.hpp"

namespace armtune::lanes {

namespace {

int law_kind(Law law) {
  switch (law) {
    case Law::computed_torque:
      return kComputedTorque;
    case Law::itsmc:
      return kItsmc;
    case Law::st_itsmc:
      return kStItsmc;
    case Law::rbf_iitsmc:
      break;
  }
  return kRbfIitsmc;
}

}  // namespace

LawLayout law_layout(const ControllerSpec& spec, int n, double period) {
  LawLayout w;
  w.law = law_kind(spec.law());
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
    const RbfIitsmcParams& p = std::get<RbfIitsmcParams>(spec.params);
    const FractionalSettings f = p.fractional_settings();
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
    w.history = std::lround(f.history / period);  // as the scalar law counts it
    w.nodes = RbfNetwork(p.rbf_settings(), n, period).nodes();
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
      shape.order != layout.order || shape.history != layout.history)
    throw std::invalid_argument(std::string("controller ") + law_to_string(spec.law()) +
                                ": its law, RBF nodes or fractional method/order/hold/history differ from the batch's");
  const auto put = [&](int slot, double value) { params[slot * width + lane] = value; };
  const auto put_vec = [&](int slot, const Eigen::VectorXd& v) {
    for (int i = 0; i < n; ++i) put(slot + i, v[i]);
  };
  if (const auto* p = std::get_if<ComputedTorqueParams>(&spec.params)) {
    put_vec(layout.kp, p->kp);
    put_vec(layout.kd, p->kd);
  } else if (const auto* p = std::get_if<ItsmcParams>(&spec.params)) {
    put_vec(layout.K1, p->K1);
    put_vec(layout.K2, p->K2);
    put(layout.alpha, p->alpha);
    put_vec(layout.K, p->K);
    put_vec(layout.eta, p->eta);
    put_vec(layout.Phi, p->Phi);
  } else if (const auto* p = std::get_if<StItsmcParams>(&spec.params)) {
    put_vec(layout.K1, p->K1);
    put_vec(layout.K2, p->K2);
    put(layout.alpha, p->alpha);
    put_vec(layout.k1, p->k1);
    put_vec(layout.k2, p->k2);
  } else {
    const RbfIitsmcParams& r = std::get<RbfIitsmcParams>(spec.params);
    put_vec(layout.kp, r.kp);
    put_vec(layout.ki, r.ki);
    put_vec(layout.K, r.K);
    put_vec(layout.eta, r.eta);
    put_vec(layout.Phi, r.Phi);
    put_vec(layout.gamma, r.gamma);
    put(layout.mu, r.mu);
    put(layout.alpha, r.alpha);
    put(layout.delta, r.delta);
    put(layout.sigma, r.sigma);
    put(layout.omega_b, r.fractional.omega_b);
    put(layout.omega_h, r.fractional.omega_h);
    put(layout.refined_b, r.fractional.refined_b);
    put(layout.refined_d, r.fractional.refined_d);
    // The network as the scalar law builds it (validates; its centres and widths).
    const RbfNetwork network(r.rbf_settings(), n, period);
    for (int i = 0; i < layout.nodes; ++i) {
      for (int k = 0; k < n; ++k) put(layout.centres + i * n + k, network.centres()(k, i));
      put(layout.widths + i, network.widths()[i]);
    }
  }
}

}  // namespace armtune::lanes
