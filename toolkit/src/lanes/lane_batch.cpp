// LaneBatch (lane_batch.hpp): loading, running and collecting lanes; the storage is in
// loop_data.cpp, the per-tick work in the per-target kernels (loop_impl.hpp).
#include "armtune/toolkit/lanes/lane_batch.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "armtune/toolkit/lanes/lane_laws.hpp"
#include "loop_data.hpp"
#include "loop_tables.hpp"

namespace armtune::lanes {

namespace {

// A LaneRecorder's take: the tick's e and τ into the metrics stream.
void push_metrics(void* sink, const double* e, const double* tau) {
  static_cast<MetricsAccumulator*>(sink)->push(e, tau);
}

// ClosedLoop's wording of a state bound.
std::string joint_reason(const char* what, int i, double value, double limit) {
  std::ostringstream os;
  os.precision(4);
  os << what << " of joint " << (i + 1) << " reached " << value << " (bound " << limit << ")";
  return os.str();
}

}  // namespace

struct LaneBatch::Impl {
  template <class... Args>
  explicit Impl(Args&&... args) : data(std::forward<Args>(args)...) {}
  LoopData data;
  ControllerSpec prototype;      // what idle lanes run
  MetricsSettings metrics;       // for run_recorded's metrics
  Eigen::VectorXd effort_limit;  // of the true model
  const LoopKernels* kernels = nullptr;
  int width = 0;
  std::vector<std::unique_ptr<Group>> groups;
  std::vector<StopRecord> ended;  // the record of each lane whose result waits for take()
  std::vector<char> has_result;
  std::vector<int> finished;
  // LaneOptions::metrics: lane l's metrics stream, fed by its recorder (no decimated columns).
  struct LaneMetrics {
    MetricsAccumulator acc;
    std::vector<double> row;  // the tick's e and τ
    LaneRecorder rec;
  };
  std::vector<std::unique_ptr<LaneMetrics>> lane_metrics;  // [lane]; empty without
  std::vector<std::vector<LaneRecorder*>> recorders;       // [vector][lane of the vector]

  Group& group_of(int lane) { return *groups[static_cast<std::size_t>(lane / width)]; }
  void capture(int lane);
  RunResult result_of(const StopRecord& s) const;
};

LaneBatch::LaneBatch(const ArmModel& nominal, const ArmModel& true_model, const Scenario& scenario,
                     const PlantSettings& plant, const MetricsSettings& metrics, const CostSettings& cost,
                     const ControllerSpec& prototype, const LaneOptions& options)
    : target_(options.target.empty() ? best_simd_target() : parse_simd_target(options.target)) {
  if (options.lanes < 0) throw std::invalid_argument("lanes: must be >= 0 (0 = one vector)");
  impl_ =
      std::make_unique<Impl>(nominal, true_model, scenario, plant, metrics, cost, prototype, options.bound_check_ticks);
  Impl& I = *impl_;
  I.prototype = prototype;
  I.metrics = metrics;
  I.effort_limit = true_model.effort_limit;
  I.kernels = &for_target(target_, kLoopSse2, kLoopAvx2, kLoopAvx512);
  I.width = I.kernels->width;
  const LoopView& L = I.data.view;
  const int requested = options.lanes == 0 ? I.width : options.lanes;
  const int count = (requested + I.width - 1) / I.width;
  for (int g = 0; g < count; ++g) I.groups.push_back(std::make_unique<Group>(L, I.width));
  const int W = count * I.width;
  I.ended.resize(static_cast<std::size_t>(W));
  I.has_result.assign(static_cast<std::size_t>(W), 0);
  I.finished.reserve(static_cast<std::size_t>(W));
  I.recorders.assign(static_cast<std::size_t>(count), std::vector<LaneRecorder*>(static_cast<std::size_t>(I.width)));
  if (options.metrics)
    for (int l = 0; l < W; ++l) {
      auto m = std::unique_ptr<Impl::LaneMetrics>(
          new Impl::LaneMetrics{MetricsAccumulator(metrics, L.period, L.n, true_model.effort_limit, L.ticks),
                                std::vector<double>(static_cast<std::size_t>(2 * L.n)), LaneRecorder{}});
      m->rec.take = push_metrics;
      m->rec.sink = &m->acc;
      m->rec.e_row = m->row.data();
      m->rec.tau_row = m->row.data() + L.n;
      I.recorders[static_cast<std::size_t>(l / I.width)][static_cast<std::size_t>(l % I.width)] = &m->rec;
      I.lane_metrics.push_back(std::move(m));
    }
  for (int g = 0; g < count; ++g)
    I.groups[static_cast<std::size_t>(g)]->view.recorders =
        options.metrics ? I.recorders[static_cast<std::size_t>(g)].data() : nullptr;
  // Idle lanes run the prototype, so that they compute finite values until refilled.
  for (int l = 0; l < W; ++l) {
    Group& g = I.group_of(l);
    write_lane_parameters(prototype, L.law, L.period, g.view.params, I.width, l % I.width);
    g.view.bound[l % I.width] = std::numeric_limits<double>::infinity();
    I.kernels->setup(L, g.view, l % I.width);
  }
}

LaneBatch::~LaneBatch() = default;

int LaneBatch::lanes() const { return static_cast<int>(impl_->groups.size()) * impl_->width; }

long LaneBatch::ticks() const { return impl_->data.view.ticks; }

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
  write_lane_parameters(spec, I.data.view.law, I.data.view.period, g.view.params, I.width, l);
  g.view.bound[l] = bound;
  I.kernels->setup(I.data.view, g.view, l);
  if (!I.lane_metrics.empty()) I.lane_metrics[static_cast<std::size_t>(lane)]->acc.reset();
  g.loaded[static_cast<std::size_t>(l)] = 1;
}

void LaneBatch::Impl::capture(int lane) {
  Group& g = group_of(lane);
  const int l = lane % width;
  ended[static_cast<std::size_t>(lane)] = g.stop[static_cast<std::size_t>(l)];
  has_result[static_cast<std::size_t>(lane)] = 1;
  g.loaded[static_cast<std::size_t>(l)] = 0;
  kernels->restart(data.view, g.view, l);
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
    I.kernels->run(I.data.view, g.view, LONG_MAX);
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

RunResult LaneBatch::Impl::result_of(const StopRecord& s) const {
  const LoopView& loop = data.view;
  RunResult r;
  r.ticks = s.ticks;
  r.t_stop = static_cast<double>(s.ticks) * loop.period;
  r.cost.J = s.J;
  r.cost.J_ss = s.J_ss;
  r.cost.J_tv = s.J_tv;
  r.cost.J_os = s.J_os;
  r.cost.J_ts = s.J_ts;
  switch (s.kind) {
    case kNonFiniteTorque:
      r.status = RunStatus::diverged;
      r.reason = stop_reason::kNonFiniteTorque;
      break;
    case kCeiling:
      r.status = RunStatus::diverged;
      r.reason = stop_reason::ceiling(loop.ceiling);
      break;
    case kBound:
      r.status = RunStatus::truncated;
      r.reason = stop_reason::kBound;
      break;
    case kNonFiniteState:
      r.status = RunStatus::diverged;
      r.reason = stop_reason::kNonFiniteState;
      break;
    case kStateBound:
      r.status = RunStatus::diverged;
      r.reason = joint_reason(s.error_bound ? "|e|" : "|dq|", s.joint, s.value, s.limit);
      break;
    default:
      r.J = r.cost.J;
      if (!(r.J <= loop.ceiling)) {
        r.status = RunStatus::diverged;
        r.reason = stop_reason::ceiling(loop.ceiling);
      }
  }
  const double T = static_cast<double>(loop.ticks) * loop.period;
  if (r.diverged()) r.J = data.penalty * (2.0 - r.t_stop / T);
  if (r.truncated()) r.J = r.cost.J;
  return r;
}

RunResult LaneBatch::take(int lane) {
  if (lane < 0 || lane >= lanes() || !impl_->has_result[static_cast<std::size_t>(lane)])
    throw std::logic_error("LaneBatch::take: lane " + std::to_string(lane) + " has no result");
  impl_->has_result[static_cast<std::size_t>(lane)] = 0;
  const std::size_t at = static_cast<std::size_t>(lane);
  RunResult r = impl_->result_of(impl_->ended[at]);
  if (!impl_->lane_metrics.empty() && r.ticks > 0) r.metrics = impl_->lane_metrics[at]->acc.finish();
  return r;
}

RunResult LaneBatch::run_recorded(const ControllerSpec& spec, const RunOptions& options) {
  if (busy_lanes() > 0) throw std::logic_error("LaneBatch::run_recorded: the batch is busy");
  Impl& I = *impl_;
  const LoopView& L = I.data.view;
  const Eigen::Index n = L.n, ticks = L.ticks;
  Trace tr = Trace::for_run(options, L.period, ticks, static_cast<int>(n), law_has_surface(spec.law()));
  MetricsAccumulator metrics(I.metrics, L.period, n, I.effort_limit, ticks);
  std::vector<double> row(static_cast<std::size_t>(2 * n));
  LaneRecorder rec;
  rec.decimation = std::max(1, options.decimation);
  rec.take = push_metrics;
  rec.sink = &metrics;
  rec.e_row = row.data();
  rec.tau_row = row.data() + n;
  rec.e_full = options.full_rate ? tr.e_full.data() : nullptr;
  rec.tau_full = options.full_rate ? tr.tau_full.data() : nullptr;
  rec.t = tr.t.data();
  rec.q = tr.q.data();
  rec.dq = tr.dq.data();
  rec.q_ref = tr.q_ref.data();
  rec.e = tr.e.data();
  rec.tau = tr.tau.data();
  rec.s = tr.s.rows() > 0 ? tr.s.data() : nullptr;
  rec.window = static_cast<long>(tr.window);
  load(0, spec);
  Group& g = I.group_of(0);
  // The other lanes of the vector run the same θ from the same state, so every lane of it carries
  // lane 0's run and the kernels pack the joints of lane 0 instead (DynamicsView::uniform): the
  // same bits, with a fraction of the element-wise vector math (docs/lanes.md "One run").
  const auto set_idle = [&](const ControllerSpec& s) {
    for (int l = 1; l < I.width; ++l) {
      write_lane_parameters(s, L.law, L.period, g.view.params, I.width, l);
      g.view.bound[l] = std::numeric_limits<double>::infinity();
      I.kernels->setup(L, g.view, l);
    }
  };
  set_idle(spec);
  const auto set_uniform = [&](bool on) { g.view.dyn.uniform = g.view.plant.dyn.uniform = on; };
  set_uniform(true);
  LaneRecorder* const streaming = I.recorders[0][0];  // lane 0's metrics stream, if any
  I.recorders[0][0] = &rec;
  g.view.recorders = I.recorders[0].data();
  const long chunk = std::max<long>(1, ticks / 100);  // progress every 1 %, as ClosedLoop::run
  while (g.stop[0].kind == kRunning) {
    if (options.progress) options.progress(static_cast<double>(g.tick[0]) / static_cast<double>(ticks));
    const long before = g.group_tick;
    I.kernels->run(L, g.view, chunk);
    lane_ticks_ += (g.group_tick - before) * I.width;
    busy_lane_ticks_ += g.group_tick - before;
    if (options.rows) options.rows(tr, rec.rows, false);
  }
  set_uniform(false);
  set_idle(I.prototype);
  I.recorders[0][0] = streaming;
  g.view.recorders = I.lane_metrics.empty() ? nullptr : I.recorders[0].data();
  I.capture(0);
  I.has_result[0] = 0;  // take(0) without lane 0's metrics stream, which this run bypassed
  RunResult r = I.result_of(I.ended[0]);
  if (options.rows) options.rows(tr, rec.rows, true);
  tr.trim(r.ticks, rec.rows);
  r.trace = std::move(tr);
  if (r.ticks > 0) r.metrics = metrics.finish();
  return r;
}

std::string lanes_unsupported(const PlantSettings& plant, const ControllerSpec& spec) {
  if (plant.kind != PlantKind::analytic)
    return std::string("plant.kind = \"") + plant_kind_to_string(plant.kind) +
           "\" (the lane kernel simulates the analytic plant)";
  if (const auto* p = std::get_if<RbfIitsmcParams>(&spec.params))
    if (p->fractional_settings().method == "grunwald_letnikov")
      return "fractional.method = \"grunwald_letnikov\" (the lane kernel runs the Oustaloup filters)";
  return "";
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
