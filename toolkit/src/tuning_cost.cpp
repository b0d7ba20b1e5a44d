#include "armtune/toolkit/tuning_cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "armtune/config/enum_names.hpp"
#include "tuning_cost_lanes.hpp"

namespace armtune {

namespace {
constexpr EnumName<EnsembleAggregate> kAggregates[] = {{EnsembleAggregate::mean, "mean"},
                                                       {EnsembleAggregate::max, "max"}};
}  // namespace

const char* aggregate_to_string(EnsembleAggregate a) { return enum_to_string(kAggregates, a); }
bool string_to_aggregate(const std::string& name, EnsembleAggregate* a) { return string_to_enum(kAggregates, name, a); }
std::vector<std::string> aggregate_names() { return enum_names(kAggregates); }

double aggregate_costs(const std::vector<double>& costs, EnsembleAggregate aggregate) {
  if (costs.empty()) throw std::invalid_argument("aggregate_costs: no members");
  if (aggregate == EnsembleAggregate::max) return *std::max_element(costs.begin(), costs.end());
  double sum = 0.0;
  for (double J : costs) sum += J;
  return sum / static_cast<double>(costs.size());
}

TuningCost::TuningCost(const Experiment& experiment, ParameterSpace space, std::size_t workers)
    : TuningCost(experiment, {&experiment}, EnsembleAggregate::mean, std::move(space), workers) {}

TuningCost::TuningCost(const Experiment& experiment, std::vector<const Experiment*> members,
                       EnsembleAggregate aggregate, ParameterSpace space, std::size_t workers)
    : members_(std::move(members)),
      aggregate_(aggregate),
      space_(std::move(space)),
      base_(experiment.controllers.at(space_.law())) {
  if (workers == 0) throw std::invalid_argument("TuningCost: workers must be >= 1");
  if (members_.empty()) throw std::invalid_argument("TuningCost: an ensemble needs at least one member");
  for (const Experiment* m : members_)
    if (m->nominal.dof() != experiment.nominal.dof())
      throw std::invalid_argument("TuningCost: every member needs the experiment's number of joints");
  loops_.resize(workers);
  for (auto& per_worker : loops_)
    for (const Experiment* m : members_) per_worker.push_back(std::make_unique<ClosedLoop>(m->make_loop()));
}

ControllerSpec TuningCost::spec_at(const double* x) const {
  ControllerSpec spec = base_;
  space_.apply(x, spec);
  return spec;
}

void TuningCost::count_run(const RunResult& r, long full_ticks) const {
  ticks_simulated_ += r.ticks;
  ticks_full_ += full_ticks;
  if (r.diverged()) ++diverged_;
}

RunResult TuningCost::run_member(std::size_t member, std::size_t worker, const ControllerSpec& spec,
                                 double bound) const {
  RunOptions options;
  options.bound = bound;
  ClosedLoop& loop = *loops_[worker][member];
  RunResult r = loop.run(spec, options);
  count_run(r, loop.ticks());
  return r;
}

// method.md §6.6. Members run in order; every member's J is >= 0, so after members 0..k the
// aggregate is at least (Σ_{j<=k} J_j)/K (mean) or max_{j<=k} J_j (max). Member k may stop once its
// own lower bound passes bound (max, and a single member) or K·bound − Σ_{j<k} J_j (mean of K > 1,
// widened by a relative 1e-12 so that the rounding of that difference can never prune an
// aggregate <= bound). A stopped member proves the aggregate > bound, so the evaluation stops.
double TuningCost::member_bound(const Progress& p, double bound) const {
  const std::size_t K = members_.size();
  if (aggregate_ != EnsembleAggregate::mean || K == 1 || !std::isfinite(bound)) return bound;
  const double k_members = static_cast<double>(K);
  double b = k_members * bound - p.sum;
  b += 1e-12 * (std::abs(b) + k_members * std::abs(bound) + p.sum);
  return b;
}

bool TuningCost::member_done(Progress& p, const RunResult& r, double bound, Evaluation* out) const {
  const std::size_t K = members_.size();
  const bool mean = aggregate_ == EnsembleAggregate::mean;
  p.sum += r.J;
  p.worst = std::max(p.worst, r.J);
  const double lower = mean ? p.sum / static_cast<double>(K) : p.worst;
  ++p.member;
  if (r.truncated() || (p.member < K && lower > bound)) {
    ++truncated_;
    *out = Evaluation{std::max(lower, std::nextafter(bound, std::numeric_limits<double>::infinity())), true};
    return true;
  }
  if (p.member < K) return false;
  *out = Evaluation{lower, false};
  return true;
}

Evaluation TuningCost::evaluate(const double* x, double bound, std::size_t worker) const {
  if (worker >= loops_.size()) throw std::out_of_range("TuningCost::evaluate: worker index out of range");
  Evaluation out;
  if (!lanes_.empty()) {  // the same kernel as every batch (bit-identical J)
    PointQueue queue;
    queue.points = x;
    queue.bounds = &bound;
    queue.out = &out;
    queue.count = 1;
    queue.dimension = dimension();
    evaluate_queue(queue, worker);
    return out;
  }
  const ControllerSpec spec = spec_at(x);
  ++evaluations_;
  Progress p;
  while (!member_done(p, run_member(p.member, worker, spec, member_bound(p, bound)), bound, &out)) {
  }
  return out;
}

RunResult TuningCost::evaluate_detailed(const double* x) const {
  RunOptions options;
  options.record = true;
  options.decimation = members_.front()->decimation;
  return run_recorded(0, 0, spec_at(x), options);
}

std::vector<RunResult> TuningCost::evaluate_members(const double* x) const {
  const ControllerSpec spec = spec_at(x);
  std::vector<RunResult> out;
  for (std::size_t k = 0; k < members_.size(); ++k) {
    RunOptions options;
    options.record = true;
    options.decimation = members_[k]->decimation;
    out.push_back(run_recorded(k, 0, spec, options));
  }
  return out;
}

}  // namespace armtune
