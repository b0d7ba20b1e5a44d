// The checkpoint of `armtune tune` (issue 14, docs/cli.md (interrupting and resuming a tune)):
// D/checkpoint/state.json — what was asked (the invocation), the run's fingerprint, the build,
// the cost's counters and, for a swarm, its whole state and log; for NLopt,
// D/checkpoint/evaluations.tsv — every evaluation as it happened, replayed on resume
// (method.md §7.7). Every double is written as a C99 hex float (%a), so it reads back to the bit.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "armtune/optimisers/run_control.hpp"
#include "armtune/optimisers/tuning_config.hpp"
#include "commands.hpp"
#include "load.hpp"
#include "tune_outputs.hpp"

namespace armtune::cli {

// What `tune` was asked, so that `tune --resume D` needs nothing else.
struct TuneInvocation {
  std::string cwd;         // where it ran (a relative --config is read from there)
  ExperimentArgs x;        // --config, --plant, --law, --set
  std::string optimizer;   // --optimizer ("" = tuning.optimizer)
  long seed = -1;          // --seed (-1 = the config's)
  std::size_t budget = 0;  // --budget (0 = tuning.budget)
  long threads = 0;        // --threads (0 = tuning.threads)
  long lanes = -1;         // --lanes (-1 = tuning.lanes)
  bool plots = false;      // --plots
};

// A checkpoint read back.
struct TuneCheckpoint {
  std::string dir;  // D
  TuneInvocation invocation;
  std::string fingerprint;
  std::string kernel;  // "scalar" | "lanes": the cost's path (lanes.md), which decides J's bits
  CostCounters counters;
  bool swarm = false;
  SwarmCheckpoint state;                     // swarm
  std::vector<IterationRecord> log;          // swarm: the log up to state.iteration
  EvaluationTrace trace;                     // NLopt: the evaluations so far
  std::vector<CostCounters> trace_counters;  // NLopt: the cost's counters after each of them
  std::size_t trace_bytes = 0;               // NLopt: length of the trace's complete lines
};

// D/checkpoint/state.json and D/checkpoint/evaluations.tsv.
std::string checkpoint_dir(const std::string& dir);
std::string checkpoint_state_path(const std::string& dir);
std::string checkpoint_trace_path(const std::string& dir);

// The settings that decide the run's results (run_settings of study_common.hpp with the seed,
// the optimiser and the ensemble) hashed: a resumed run must have the interrupted one's.
std::string tune_fingerprint(const Loaded& l, const TuningConfig& t, std::uint64_t seed);
// "armtune <version> (<git revision>)": a checkpoint is continued only by the build that wrote it.
std::string tune_build();

// D/checkpoint/state.json: the invocation, fingerprint, optimiser, kernel, the objective's
// dimension and the cost's counters; a swarm's state and log when `swarm` is given.
std::string checkpoint_json(const TuneInvocation& inv, const std::string& fingerprint, const std::string& optimizer,
                            const std::string& kernel, std::size_t dimension, const CostCounters& counters,
                            const SwarmCheckpoint* swarm = nullptr, const std::vector<IterationRecord>* log = nullptr);
// One line of evaluations.tsv: J, the point, the counters after it (hex floats, tab-separated).
std::string trace_line(const double* x, std::size_t d, double J, const CostCounters& counters);
std::string trace_header(std::size_t d);

// Reads D's checkpoint for `tune --resume D`. ConfigError (exit 2, one line, nothing written)
// when D is no folder, holds no checkpoint, holds a finished run, or a checkpoint this build
// cannot continue (another build, unreadable, a relative --config from another directory).
TuneCheckpoint read_tune_checkpoint(const std::string& dir);

}  // namespace armtune::cli
