// LoopData and Group (loop_data.hpp): a batch's lane-invariant data and its vectors of lanes.
#include "loop_data.hpp"

#include <cmath>
#include <random>
#include <stdexcept>

#include "armtune/toolkit/cost_terms.hpp"
#include "armtune/toolkit/lanes/lane_laws.hpp"
#include "armtune/toolkit/random_streams.hpp"

namespace armtune::lanes {

namespace {

std::vector<double> values(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

LoopData::LoopData(const ArmModel& nominal, const ArmModel& true_model, const Scenario& scenario,
                   const PlantSettings& plant, const MetricsSettings& metrics, const CostSettings& cost,
                   const ControllerSpec& prototype, int bound_check_ticks) {
  if (plant.kind != PlantKind::analytic)
    throw std::invalid_argument(std::string("lanes: plant.kind = \"") + plant_kind_to_string(plant.kind) +
                                "\": the lane kernel simulates the analytic plant; the ODE plant runs on the scalar "
                                "path only (lanes = 1)");
  if (!(cost.penalty >= cost.ceiling && cost.ceiling > 0))
    throw std::invalid_argument("cost: need 0 < ceiling <= penalty");
  if (bound_check_ticks < 1) throw std::invalid_argument("lanes: bound_check_ticks must be >= 1");
  const int n = nominal.dof();
  const double Tc = scenario.control_period;
  CostAccumulator(n, Tc, metrics, cost.weights);  // validates the metrics settings and weights
  view.n = n;
  view.period = Tc;
  view.ticks = std::lround(scenario.horizon / Tc);
  nominal_ = lane_arm(nominal);
  view.nominal = nominal_.view();
  plant_ = std::make_unique<LanePlantModel>(true_model, scenario.loads, plant, Tc);
  view.plant = plant_->view();
  view.law = law_layout(prototype, n, Tc);
  set_reference(scenario);
  set_practical(scenario, true_model);
  set_cost(metrics, cost, bound_check_ticks);
  // The law measures the true state (no sensor noise) of an arm shaped as its model: the
  // kinematics it computes at q are the plant's first stage's too (lane_forward_kinematics_twin).
  view.share_kinematics = view.noise == nullptr && same_geometry(view.nominal, view.plant.arm);
}

void LoopData::set_reference(const Scenario& scenario) {
  const Reference& ref = scenario.reference;
  ref_offset_ = values(ref.offset());
  for (const SineComponent& c : ref.components())
    for (int i = 0; i < view.n; ++i) {
      ref_amplitude_.push_back(c.amplitude[i]);
      ref_omega_.push_back(c.omega[i]);
      ref_phase_.push_back(c.phase[i]);
    }
  view.components = static_cast<int>(ref.components().size());
  view.ref_offset = ref_offset_.data();
  view.ref_amplitude = ref_amplitude_.data();
  view.ref_omega = ref_omega_.data();
  view.ref_phase = ref_phase_.data();
  group_waves(ref_omega_, ref_phase_, ref_wave_omega_, ref_wave_phase_, ref_wave_of_);
  view.ref_waves = static_cast<int>(ref_wave_omega_.size());
  view.ref_wave_omega = ref_wave_omega_.data();
  view.ref_wave_phase = ref_wave_phase_.data();
  view.ref_wave_of = ref_wave_of_.data();
  e0_ = values(scenario.initial_error);
  de0_ = values(scenario.initial_rate_error);
  view.initial_error = e0_.data();
  view.initial_rate_error = de0_.data();
}

void LoopData::set_practical(const Scenario& scenario, const ArmModel& true_model) {
  const PracticalEffects& pe = scenario.practical;
  view.saturation = pe.saturation;
  effort_ = values(true_model.effort_limit);
  view.effort_limit = effort_.data();
  view.delay = pe.delay_ticks;
  view.noise_q_std = pe.noise_q_std;
  view.noise_dq_std = pe.noise_dq_std;
  if (pe.noise_q_std > 0.0 || pe.noise_dq_std > 0.0) {
    // ClosedLoop's stream: seeded by the scenario, q then dq per joint, tick after tick; shared
    // by the lanes (it depends on the tick only).
    NormalStream normal(scenario.noise_seed);
    noise_.resize(static_cast<std::size_t>(view.ticks) * 2 * static_cast<std::size_t>(view.n));
    for (double& v : noise_) v = normal.next();
    view.noise = noise_.data();
  }
  view.max_abs_error = scenario.max_abs_error;
  rate_bound_ = values(scenario.max_rate_factor * true_model.velocity_limit);
  view.rate_bound = rate_bound_.data();
}

void LoopData::set_cost(const MetricsSettings& metrics, const CostSettings& cost, int bound_check_ticks) {
  view.w_ss = cost.weights.w_ss;
  view.w_tv = cost.weights.w_tv;
  view.w_os = cost.weights.w_os;
  view.w_ts = cost.weights.w_ts;
  view.ceiling = cost.ceiling;
  penalty = cost.penalty;
  view.bound_check_ticks = bound_check_ticks;
  view.t_ss = metrics.t_ss;
  view.eps = kSampleTimeTolerance * view.period;
  view.settling_floor = metrics.settling_floor;
  view.recovery_band_factor = metrics.recovery_band_factor;
  view.pre_impact_window = metrics.pre_impact_window;
  impact_times_ = metrics.impact_times;
  view.impacts = static_cast<int>(impact_times_.size());
  view.impact_times = impact_times_.data();
  for (double e : e0_) {  // CostAccumulator::reset's bands from e(0)
    abs_e0_.push_back(std::abs(e));
    sign_e0_.push_back(e > 0.0 ? 1.0 : -1.0);
    settle_band_.push_back(std::max(metrics.settling_fraction * std::abs(e), metrics.settling_floor));
  }
  view.abs_e0 = abs_e0_.data();
  view.sign_e0 = sign_e0_.data();
  view.settle_band = settle_band_.data();
}

Group::Group(const LoopView& L, int width)
    : dynamics(L.n, width), plant(L.n, width), tick(width, 0), loaded(width, 0), stop(width) {
  const std::size_t n = static_cast<std::size_t>(L.n), S = static_cast<std::size_t>(L.law.sections);
  const std::size_t m = static_cast<std::size_t>(L.law.nodes);
  SlotPlan plan;
  const std::size_t params = plan.take(static_cast<std::size_t>(L.law.slots));
  double* GroupView::*per_joint[] = {&GroupView::q,         &GroupView::dq,
                                     &GroupView::q_meas,    &GroupView::dq_meas,
                                     &GroupView::q_d,       &GroupView::dq_d,
                                     &GroupView::ddq_d,     &GroupView::tau_cmd,
                                     &GroupView::tau,       &GroupView::e,
                                     &GroupView::a,         &GroupView::s,
                                     &GroupView::v_ref,     &GroupView::z,
                                     &GroupView::v,         &GroupView::u,
                                     &GroupView::du,        &GroupView::sig,
                                     &GroupView::rate,      &GroupView::int_ss,
                                     &GroupView::tv,        &GroupView::prev_tau,
                                     &GroupView::overshoot, &GroupView::committed,
                                     &GroupView::pending,   &GroupView::recovery_band};
  std::vector<std::size_t> joint_slots;
  for (std::size_t i = 0; i < std::size(per_joint); ++i) joint_slots.push_back(plan.take(n));
  const std::size_t x = plan.take(S * n), prev = plan.take(S * n), weights = plan.take(m * n), hidden = plan.take(m);
  const std::size_t delay = plan.take(static_cast<std::size_t>(L.delay + 1) * n);
  const std::size_t pre = plan.take(static_cast<std::size_t>(L.impacts) * n);
  double* GroupView::*singles[] = {&GroupView::next_impact, &GroupView::segment, &GroupView::time,
                                   &GroupView::step,        &GroupView::bound,   &GroupView::mask};
  std::vector<std::size_t> single_slots;
  for (std::size_t i = 0; i < std::size(singles); ++i) single_slots.push_back(plan.take(1));
  const std::size_t scratch = plan.take(8);
  const std::size_t waves = static_cast<std::size_t>(L.ref_waves);
  const std::size_t ref_sin = plan.take(waves), ref_cos = plan.take(waves);
  state = LaneBuffer(plan.used(), width);
  view.params = state.slot(params);
  for (std::size_t i = 0; i < std::size(per_joint); ++i) view.*per_joint[i] = state.slot(joint_slots[i]);
  for (std::size_t i = 0; i < std::size(singles); ++i) view.*singles[i] = state.slot(single_slots[i]);
  view.x = state.slot(x);
  view.prev = state.slot(prev);
  view.weights = state.slot(weights);
  view.hidden = state.slot(hidden);
  view.delay = state.slot(delay);
  view.pre_level = state.slot(pre);
  view.scratch = state.slot(scratch);
  view.ref_sin = state.slot(ref_sin);
  view.ref_cos = state.slot(ref_cos);
  view.dyn = dynamics.view();
  view.plant = plant.view();
  view.tick = tick.data();
  view.loaded = loaded.data();
  view.stop = stop.data();
  view.group_tick = &group_tick;
}

}  // namespace armtune::lanes
