// Stopping a run at a boundary on request and continuing it later exactly (method.md §7.7).
// A swarm hands out its whole state after every iteration (SwarmCheckpoint) and continues from
// one; NLopt cannot be checkpointed, so it reports every evaluation and, to continue, is re-run
// from the start with the same seed while its first M evaluations are answered from the record
// (replay) — NLopt is deterministic given the seed and the answers, so the continued run is the
// uninterrupted one. The caller (armtune tune) stores and reads these; the optimisers never touch
// a file.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "armtune/optimisers/optimizer.hpp"

namespace armtune {

// stop_reason of a run ended by RunControl::stop_requested.
inline constexpr const char* kInterruptedReason = "interrupted";

// Everything a swarm (swarm_core.hpp) carries from one iteration to the next, at the end of an
// iteration (record written). n particles of dimension d.
struct SwarmCheckpoint {
  std::size_t iteration = 0;    // iterations completed after the initial one
  std::size_t evaluations = 0;  // evaluate calls so far
  std::size_t stall = 0;        // c: iterations without strict gbest improvement (reset by DE)
  std::size_t no_improve = 0;   // the same count for stall_iterations (never reset by DE)
  std::size_t gbest = 0;        // index of the global best's particle
  double gbest_f = std::numeric_limits<double>::infinity();  // its cost
  double d_max = 0.0;                                        // largest diversity seen, D_max
  std::vector<double> x, v, pbest_x;                         // positions, velocities, personal bests: n × d, row-major
  std::vector<double> pbest_f;                               // personal-best costs (n); +inf = not evaluated yet
  std::string rng;                                           // the std::mt19937_64 state as its operator<< writes it
};

// The evaluations of an NLopt run in the order NLopt asked for them.
struct EvaluationTrace {
  std::size_t dimension = 0;
  std::vector<double> x;  // size() × dimension: the points as evaluated (clipped to [0,1])
  std::vector<double> J;  // their exact costs
  std::size_t size() const { return J.size(); }
};

// What a caller may ask of a run besides the per-iteration callback. All optional.
struct RunControl {
  // Polled at every boundary — swarms: after each iteration's record, callback and checkpoint
  // call; NLopt: after each evaluation. True ends the run there, normally, with stop_reason
  // kInterruptedReason (the batch in flight is always finished first: a swarm never stops
  // inside an iteration). Not polled once another stop criterion holds.
  std::function<bool()> stop_requested;
  // Swarms: called after each iteration (0 included) with the state that continues the run and
  // the log so far; `stop_reason` is the reason the run ends here, or nullptr when it goes on.
  std::function<void(const SwarmCheckpoint&, const std::vector<IterationRecord>& log, const char* stop_reason)>
      checkpoint;
  // NLopt: called after each evaluation NLopt asked for (not for replayed ones), before the
  // evaluation's record, with the point (d values) and its cost.
  std::function<void(const double* x, std::size_t d, double J)> evaluated;

  // Swarms: continue from this state (and `resume_log`, its log) instead of initialising; the
  // settings, stop criteria and objective must be the run's. Null: start afresh.
  const SwarmCheckpoint* resume = nullptr;
  std::vector<IterationRecord> resume_log;
  // NLopt: answer the first replay->size() evaluations from here. std::runtime_error when NLopt
  // asks for a point other than the recorded one (the trace is of another run).
  const EvaluationTrace* replay = nullptr;
};

}  // namespace armtune
