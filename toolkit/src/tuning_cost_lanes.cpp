// TuningCost through SIMD lanes (tuning_cost.hpp, docs/lanes.md): each worker keeps one lane batch
// per member the lane kernel simulates and fills its lanes from the shared point queue. A point
// goes through the members in order (method.md §6.6) — member k's bound needs members 0..k−1's J —,
// waiting between members in that member's pending list, so a lane that ends is refilled at once
// by whichever point is next, and each point's J is computed exactly as by evaluate().
#include "tuning_cost_lanes.hpp"

#include <limits>
#include <stdexcept>

namespace armtune {

TuningCost::~TuningCost() = default;

void TuningCost::use_lanes(int lanes, const std::string& target) {
  if (lanes < 0) throw std::invalid_argument("lanes = " + std::to_string(lanes) + ": must be >= 0");
  lanes_.clear();
  lane_count_ = lanes;
  lane_target_ = target;
  if (lanes == 1) return;
  std::vector<std::unique_ptr<WorkerLanes>> all;
  bool any = false;
  for (std::size_t worker = 0; worker < loops_.size(); ++worker) {
    auto w = std::make_unique<WorkerLanes>();
    std::size_t slots = 0;
    for (std::size_t k = 0; k < members_.size(); ++k) {
      std::unique_ptr<lanes::LaneBatch> b = member_batch(k, /*metrics=*/false);
      any = any || b;
      const int width = b ? b->lanes() : 1;
      slots += static_cast<std::size_t>(width);
      w->owner.emplace_back(static_cast<std::size_t>(width), 0);
      w->batch.push_back(std::move(b));
    }
    w->points.resize(slots);
    for (std::size_t s = slots; s-- > 0;) w->free.push_back(s);
    w->pending.resize(members_.size());
    for (auto& p : w->pending) p.reserve(slots);
    all.push_back(std::move(w));
  }
  if (any) lanes_ = std::move(all);
}

bool TuningCost::member_in_lanes(std::size_t member) const {
  if (member >= members_.size()) throw std::out_of_range("TuningCost: member index out of range");
  return lane_count_ != 1 && lanes::lanes_unsupported(members_[member]->plant, base_).empty();
}

std::unique_ptr<lanes::LaneBatch> TuningCost::member_batch(std::size_t member, bool metrics) const {
  if (!member_in_lanes(member)) return nullptr;
  const Experiment& m = *members_[member];
  lanes::LaneOptions options;
  options.lanes = lane_count_;
  options.target = lane_target_;
  options.metrics = metrics;
  return std::make_unique<lanes::LaneBatch>(m.nominal, m.true_model, m.scenario, m.plant, m.metrics, m.cost, base_,
                                            options);
}

std::string TuningCost::simd_target() const {
  if (!lanes_.empty())
    for (const auto& b : lanes_.front()->batch)
      if (b) return b->target_name();
  return "scalar";
}

int TuningCost::lanes() const {
  if (lanes_.empty() || !lanes_.front()->batch.front()) return 1;
  return lanes_.front()->batch.front()->lanes();
}

RunResult TuningCost::run_recorded(std::size_t member, std::size_t worker, const ControllerSpec& spec,
                                   const RunOptions& options) const {
  if (member >= members_.size() || worker >= loops_.size())
    throw std::out_of_range("TuningCost::run_recorded: member or worker index out of range");
  RunOptions o = options;
  o.bound = std::numeric_limits<double>::infinity();
  lanes::LaneBatch* b = lanes_.empty() ? nullptr : lanes_[worker]->batch[member].get();
  return b ? b->run_recorded(spec, o) : loops_[worker][member]->run(spec, o);
}

void TuningCost::evaluate_queue(PointQueue& queue, std::size_t worker) const {
  if (lanes_.empty()) {
    Objective::evaluate_queue(queue, worker);
    return;
  }
  if (worker >= lanes_.size()) throw std::out_of_range("TuningCost::evaluate_queue: worker index out of range");
  WorkerLanes& w = *lanes_[worker];
  const std::size_t K = members_.size();
  bool exhausted = false;
  const auto finished = [&](std::size_t slot, const RunResult& r) {
    WorkerLanes::Point& p = w.points[slot];
    if (member_done(p.progress, r, p.bound, &queue.out[p.index]))
      w.free.push_back(slot);
    else
      w.pending[p.progress.member].push_back(slot);
  };
  for (;;) {
    // Take points from the queue while member 0 has room for them.
    lanes::LaneBatch* first = w.batch.front().get();
    while (
        !exhausted && !w.free.empty() &&
        (first ? static_cast<int>(w.pending[0].size()) < first->lanes() - first->busy_lanes() : w.pending[0].empty())) {
      std::size_t index = 0;
      if (!queue.take(&index)) {
        exhausted = true;
        break;
      }
      const std::size_t slot = w.free.back();
      w.free.pop_back();
      WorkerLanes::Point& p = w.points[slot];
      p.index = index;
      p.bound = queue.bounds[index];
      p.progress = Progress{};
      p.spec = spec_at(queue.points + index * queue.dimension);
      ++evaluations_;
      w.pending[0].push_back(slot);
    }
    bool running = false;
    for (std::size_t k = 0; k < K; ++k) {
      std::vector<std::size_t>& pending = w.pending[k];
      lanes::LaneBatch* b = w.batch[k].get();
      if (!b) {  // a scalar member: run its waiting points now
        while (!pending.empty()) {
          const std::size_t slot = pending.back();
          pending.pop_back();
          WorkerLanes::Point& p = w.points[slot];
          finished(slot, run_member(k, worker, p.spec, member_bound(p.progress, p.bound)));
        }
        continue;
      }
      for (int lane = 0; lane < b->lanes() && !pending.empty(); ++lane) {
        if (b->busy(lane)) continue;
        const std::size_t slot = pending.back();
        pending.pop_back();
        const WorkerLanes::Point& p = w.points[slot];
        b->load(lane, p.spec, member_bound(p.progress, p.bound));
        w.owner[k][static_cast<std::size_t>(lane)] = slot;
      }
      if (b->busy_lanes() == 0) continue;
      running = true;
      for (int lane : b->advance()) {
        const RunResult r = b->take(lane);
        count_run(r, b->ticks());
        finished(w.owner[k][static_cast<std::size_t>(lane)], r);
      }
    }
    bool waiting = false;
    for (const auto& p : w.pending) waiting = waiting || !p.empty();
    if (exhausted && !running && !waiting) return;
  }
}

}  // namespace armtune
