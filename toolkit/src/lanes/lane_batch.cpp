// LaneBatch (lane_batch.hpp): the lane-invariant scenario, the vectors of lanes, loading and
// collecting runs; the per-tick work is in the per-target kernels (loop_impl.hpp).
#include "armtune/toolkit/lanes/lane_batch.hpp"

#include <climits>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "armtune/plants/lanes/lane_arm.hpp"
#include "armtune/plants/lanes/lane_dynamics.hpp"
#include "armtune/plants/lanes/lane_plant.hpp"
#include "armtune/toolkit/cost_terms.hpp"
#include "armtune/toolkit/lanes/lane_laws.hpp"
#include "loop_tables.hpp"

namespace armtune::lanes {

namespace {

std::vector<double> values(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

// ClosedLoop's wording of a state bound.
std::string joint_reason(const char* what, int i, double value, double limit) {
  std::ostringstream os;
  os.precision(4);
  os << what << " of joint " << (i + 1) << " reached " << value << " (bound " << limit << ")";
  return os.str();
}

std::string ceiling_reason(double ceiling) { return "cost passed the feasibility ceiling " + std::to_string(ceiling); }

}  // namespace

// What a lane's run ended with, kept until take(): the kernel's record and, for a state bound,
// the first offending joint (ClosedLoop's order: |e| before |dq|, joint by joint).
struct Ended {
  StopRecord record;
  int joint = -1;
  bool error_bound = false;
  double value = 0.0, limit = 0.0;
};

// One vector of lanes: its state slots, workspaces and bookkeeping.
struct Group {
  LaneBuffer state;
  DynamicsWork dynamics;
  LanePlantWork plant;
  std::vector<long> tick;
  std::vector<int> loaded;
  std::vector<StopRecord> stop;
  long group_tick = 0;
  GroupView view;
  Group(const LoopView& loop, int width);
};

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

struct LaneBatch::Impl {
  const LoopKernels* kernels = nullptr;
  int width = 0;
  LoopView loop;
  LaneArm nominal;
  std::unique_ptr<LanePlantModel> plant;
  std::vector<double> ref_offset, ref_amplitude, ref_omega, ref_phase, e0, de0, effort, noise, rate_bound;
  std::vector<double> impact_times, abs_e0, sign_e0, settle_band, ref_wave_omega, ref_wave_phase;
  std::vector<int> ref_wave_of;
  double penalty = 0.0;
  std::vector<std::unique_ptr<Group>> groups;
  std::vector<Ended> ended;
  std::vector<char> has_result;
  std::vector<int> finished;

  Group& group_of(int lane) { return *groups[static_cast<std::size_t>(lane / width)]; }
  void capture(int lane);
  RunResult result_of(const Ended& e) const;
};

LaneBatch::LaneBatch(const ArmModel& nominal, const ArmModel& true_model, const Scenario& scenario,
                     const PlantSettings& plant, const MetricsSettings& metrics, const CostSettings& cost,
                     const ControllerSpec& prototype, const LaneOptions& options)
    : impl_(std::make_unique<Impl>()),
      target_(options.target.empty() ? best_simd_target() : parse_simd_target(options.target)) {
  Impl& I = *impl_;
  I.kernels = &for_target(target_, kLoopSse2, kLoopAvx2, kLoopAvx512);
  I.width = I.kernels->width;
  if (plant.kind != "analytic")
    throw std::invalid_argument("lanes: plant.kind = \"" + plant.kind +
                                "\": the lane kernel simulates the analytic plant; the ODE plant runs on the scalar "
                                "path only (lanes = 1)");
  if (!(cost.penalty >= cost.ceiling && cost.ceiling > 0))
    throw std::invalid_argument("cost: need 0 < ceiling <= penalty");
  if (options.lanes < 0) throw std::invalid_argument("lanes: must be >= 0 (0 = one vector)");
  if (options.bound_check_ticks < 1) throw std::invalid_argument("lanes: bound_check_ticks must be >= 1");
  const int n = nominal.dof();
  const double Tc = scenario.control_period;
  CostAccumulator(n, Tc, metrics, cost.weights);  // validates the metrics settings and weights
  LoopView& L = I.loop;
  L.n = n;
  L.period = Tc;
  L.ticks = std::lround(scenario.horizon / Tc);
  I.nominal = lane_arm(nominal);
  L.nominal = I.nominal.view();
  I.plant = std::make_unique<LanePlantModel>(true_model, scenario.loads, plant, Tc);
  L.plant = I.plant->view();
  L.law = law_layout(prototype, n, Tc);
  const Reference& ref = scenario.reference;
  I.ref_offset = values(ref.offset());
  for (const SineComponent& c : ref.components())
    for (int i = 0; i < n; ++i) {
      I.ref_amplitude.push_back(c.amplitude[i]);
      I.ref_omega.push_back(c.omega[i]);
      I.ref_phase.push_back(c.phase[i]);
    }
  L.components = static_cast<int>(ref.components().size());
  L.ref_offset = I.ref_offset.data();
  L.ref_amplitude = I.ref_amplitude.data();
  L.ref_omega = I.ref_omega.data();
  L.ref_phase = I.ref_phase.data();
  group_waves(I.ref_omega, I.ref_phase, I.ref_wave_omega, I.ref_wave_phase, I.ref_wave_of);
  L.ref_waves = static_cast<int>(I.ref_wave_omega.size());
  L.ref_wave_omega = I.ref_wave_omega.data();
  L.ref_wave_phase = I.ref_wave_phase.data();
  L.ref_wave_of = I.ref_wave_of.data();
  I.e0 = values(scenario.initial_error);
  I.de0 = values(scenario.initial_rate_error);
  L.initial_error = I.e0.data();
  L.initial_rate_error = I.de0.data();
  const PracticalEffects& pe = scenario.practical;
  L.saturation = pe.saturation;
  I.effort = values(true_model.effort_limit);
  L.effort_limit = I.effort.data();
  L.delay = pe.delay_ticks;
  L.noise_q_std = pe.noise_q_std;
  L.noise_dq_std = pe.noise_dq_std;
  if (pe.noise_q_std > 0.0 || pe.noise_dq_std > 0.0) {
    // ClosedLoop's stream: seeded by the scenario, q then dq per joint, tick after tick; shared
    // by the lanes (it depends on the tick only).
    std::mt19937_64 rng(scenario.noise_seed);
    std::normal_distribution<double> normal(0.0, 1.0);
    I.noise.resize(static_cast<std::size_t>(L.ticks) * 2 * static_cast<std::size_t>(n));
    for (double& v : I.noise) v = normal(rng);
    L.noise = I.noise.data();
  }
  L.max_abs_error = scenario.max_abs_error;
  I.rate_bound = values(scenario.max_rate_factor * true_model.velocity_limit);
  L.rate_bound = I.rate_bound.data();
  L.w_ss = cost.weights.w_ss;
  L.w_tv = cost.weights.w_tv;
  L.w_os = cost.weights.w_os;
  L.w_ts = cost.weights.w_ts;
  L.ceiling = cost.ceiling;
  I.penalty = cost.penalty;
  L.bound_check_ticks = options.bound_check_ticks;
  L.t_ss = metrics.t_ss;
  L.eps = kSampleTimeTolerance * Tc;
  L.settling_floor = metrics.settling_floor;
  L.recovery_band_factor = metrics.recovery_band_factor;
  L.pre_impact_window = metrics.pre_impact_window;
  I.impact_times = metrics.impact_times;
  L.impacts = static_cast<int>(I.impact_times.size());
  L.impact_times = I.impact_times.data();
  for (int i = 0; i < n; ++i) {  // CostAccumulator::reset's bands from e(0)
    const double e = I.e0[static_cast<std::size_t>(i)];
    I.abs_e0.push_back(std::abs(e));
    I.sign_e0.push_back(e > 0.0 ? 1.0 : -1.0);
    I.settle_band.push_back(std::max(metrics.settling_fraction * std::abs(e), metrics.settling_floor));
  }
  L.abs_e0 = I.abs_e0.data();
  L.sign_e0 = I.sign_e0.data();
  L.settle_band = I.settle_band.data();
  const int requested = options.lanes == 0 ? I.width : options.lanes;
  const int count = (requested + I.width - 1) / I.width;
  for (int g = 0; g < count; ++g) I.groups.push_back(std::make_unique<Group>(L, I.width));
  const int W = count * I.width;
  I.ended.resize(static_cast<std::size_t>(W));
  I.has_result.assign(static_cast<std::size_t>(W), 0);
  I.finished.reserve(static_cast<std::size_t>(W));
  // Idle lanes run the prototype, so that they compute finite values until refilled.
  for (int l = 0; l < W; ++l) {
    Group& g = I.group_of(l);
    write_lane_parameters(prototype, L.law, Tc, g.view.params, I.width, l % I.width);
    g.view.bound[l % I.width] = std::numeric_limits<double>::infinity();
    I.kernels->setup(L, g.view, l % I.width);
  }
}

LaneBatch::~LaneBatch() = default;

int LaneBatch::lanes() const { return static_cast<int>(impl_->groups.size()) * impl_->width; }

long LaneBatch::ticks() const { return impl_->loop.ticks; }

bool LaneBatch::busy(int lane) const {
  if (lane < 0 || lane >= lanes()) throw std::out_of_range("LaneBatch: lane out of range");
  const Group& g = *impl_->groups[static_cast<std::size_t>(lane / impl_->width)];
  return g.loaded[static_cast<std::size_t>(lane % impl_->width)] || impl_->has_result[static_cast<std::size_t>(lane)];
}

int LaneBatch::busy_lanes() const {
  int count = 0;
  for (int l = 0; l < lanes(); ++l) count += busy(l) ? 1 : 0;
  return count;
}

void LaneBatch::load(int lane, const ControllerSpec& spec, double bound) {
  if (busy(lane)) throw std::invalid_argument("LaneBatch::load: lane " + std::to_string(lane) + " is busy");
  Impl& I = *impl_;
  Group& g = I.group_of(lane);
  const int l = lane % I.width;
  write_lane_parameters(spec, I.loop.law, I.loop.period, g.view.params, I.width, l);
  g.view.bound[l] = bound;
  I.kernels->setup(I.loop, g.view, l);
  g.loaded[static_cast<std::size_t>(l)] = 1;
}

void LaneBatch::Impl::capture(int lane) {
  Group& g = group_of(lane);
  const int l = lane % width;
  Ended& e = ended[static_cast<std::size_t>(lane)];
  e = Ended{};
  e.record = g.stop[static_cast<std::size_t>(l)];
  if (e.record.kind == kStateBound) {
    for (int i = 0; i < loop.n && e.joint < 0; ++i) {
      const double err = std::abs(g.view.q[i * width + l] - g.view.q_d[i * width + l]);
      const double rate = std::abs(g.view.dq[i * width + l]);
      if (err > loop.max_abs_error) {
        e = Ended{e.record, i, true, err, loop.max_abs_error};
      } else if (rate > loop.rate_bound[i]) {
        e = Ended{e.record, i, false, rate, loop.rate_bound[i]};
      }
    }
  }
  has_result[static_cast<std::size_t>(lane)] = 1;
  g.loaded[static_cast<std::size_t>(l)] = 0;
  kernels->restart(loop, g.view, l);
}

const std::vector<int>& LaneBatch::advance() {
  Impl& I = *impl_;
  I.finished.clear();
  for (std::size_t gi = 0; gi < I.groups.size(); ++gi) {
    Group& g = *I.groups[gi];
    long running = 0;
    for (int l = 0; l < I.width; ++l) running += g.loaded[static_cast<std::size_t>(l)];
    if (running == 0) continue;
    const long before = g.group_tick;
    I.kernels->run(I.loop, g.view, LONG_MAX);
    const long ran = g.group_tick - before;
    lane_ticks_ += ran * I.width;
    busy_lane_ticks_ += ran * running;
    for (int l = 0; l < I.width; ++l)
      if (g.loaded[static_cast<std::size_t>(l)] && g.stop[static_cast<std::size_t>(l)].kind != kRunning) {
        const int lane = static_cast<int>(gi) * I.width + l;
        I.capture(lane);
        I.finished.push_back(lane);
      }
  }
  return I.finished;
}

RunResult LaneBatch::Impl::result_of(const Ended& e) const {
  RunResult r;
  const StopRecord& s = e.record;
  r.ticks = s.ticks;
  r.t_stop = static_cast<double>(s.ticks) * loop.period;
  r.cost.J = s.J;
  r.cost.J_ss = s.J_ss;
  r.cost.J_tv = s.J_tv;
  r.cost.J_os = s.J_os;
  r.cost.J_ts = s.J_ts;
  switch (s.kind) {
    case kNonFiniteTorque:
      r.status = "diverged";
      r.reason = "the controller produced a non-finite torque";
      break;
    case kCeiling:
      r.status = "diverged";
      r.reason = ceiling_reason(loop.ceiling);
      break;
    case kBound:
      r.status = "truncated";
      r.reason = "cost lower bound passed the given bound";
      break;
    case kNonFiniteState:
      r.status = "diverged";
      r.reason = "the plant state became non-finite";
      break;
    case kStateBound:
      r.status = "diverged";
      r.reason = joint_reason(e.error_bound ? "|e|" : "|dq|", e.joint, e.value, e.limit);
      break;
    default:
      r.J = r.cost.J;
      if (!(r.J <= loop.ceiling)) {
        r.status = "diverged";
        r.reason = ceiling_reason(loop.ceiling);
      }
  }
  const double T = static_cast<double>(loop.ticks) * loop.period;
  if (r.status == "diverged") r.J = penalty * (2.0 - r.t_stop / T);
  if (r.status == "truncated") r.J = r.cost.J;
  return r;
}

RunResult LaneBatch::take(int lane) {
  if (lane < 0 || lane >= lanes() || !impl_->has_result[static_cast<std::size_t>(lane)])
    throw std::logic_error("LaneBatch::take: lane " + std::to_string(lane) + " has no result");
  impl_->has_result[static_cast<std::size_t>(lane)] = 0;
  return impl_->result_of(impl_->ended[static_cast<std::size_t>(lane)]);
}

std::vector<RunResult> run_all(LaneBatch& batch, const std::vector<ControllerSpec>& specs,
                               const std::vector<double>& bounds, bool refill) {
  if (!bounds.empty() && bounds.size() != specs.size())
    throw std::invalid_argument("run_all: need one bound per spec (or none)");
  std::vector<RunResult> results(specs.size());
  std::vector<std::size_t> owner(static_cast<std::size_t>(batch.lanes()));
  std::size_t next = 0;
  const auto start = [&](int lane) {
    batch.load(lane, specs[next], bounds.empty() ? std::numeric_limits<double>::infinity() : bounds[next]);
    owner[static_cast<std::size_t>(lane)] = next++;
  };
  while (next < specs.size() || batch.busy_lanes() > 0) {
    if (batch.busy_lanes() == 0)
      for (int l = 0; l < batch.lanes() && next < specs.size(); ++l) start(l);
    for (int lane : batch.advance()) {
      results[owner[static_cast<std::size_t>(lane)]] = batch.take(lane);
      if (refill && next < specs.size()) start(lane);
    }
  }
  return results;
}

}  // namespace armtune::lanes
