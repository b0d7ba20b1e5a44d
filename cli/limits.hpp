// The resource caps of [limits] (armtune::Limits; docs/configuration.md, "Resource limits"),
// checked once the config is loaded and before any work: one line naming the flag or the key,
// the value or the estimate, and the cap (ConfigError, exit 2, nothing written).
#pragma once

#include <cstddef>
#include <string>

#include "armtune/toolkit/experiment.hpp"

namespace armtune::cli {

// A thread count given as `what` (a flag "--threads" or a key "tuning.threads"; 0 = every core,
// which the pool caps itself) against limits.max_threads, and the controllers every thread runs
// (controller_bytes each) against limits.memory_mb.
void check_threads(const Experiment& x, long threads, const std::string& what);

// Bytes a controller of x holds beyond O(n): the Grünwald–Letnikov history of a law that uses it
// (n + 1 numbers a sample: horizon/T + 2 samples with full memory, L + 1 with short memory), the
// largest over x's laws; 0 when no law uses it (the filters are O(n)).
double controller_bytes(const Experiment& x);

// Bytes one run of `x` holds while it records its signals (ClosedLoop::run with record = true):
// the decimated q, dq, q_ref, e, τ, s and t (8 bytes a number) and their CSV text (≤ 17 bytes a
// number), the streamed metrics' torque window (n × the chattering window), its controller
// (controller_bytes), and the lane kernel's sensor-noise table (ticks × 2n) when the scenario has
// noise.
double recorded_run_bytes(const Experiment& x);

// Refuses (ConfigError) a command whose estimate exceeds limits.memory_mb: the message names
// `key` (what to change, e.g. "scenario.horizon = 1e+05" or "--runs 100000"), the estimate
// with `detail`, and the cap.
void check_memory(const Experiment& x, double bytes, const std::string& key, const std::string& detail);

// check_memory for `concurrent` recorded runs of x at once (simulate 1; a sweep or evaluate: its
// threads), naming scenario.horizon (and output.decimation) as what to change.
void check_recorded_runs(const Experiment& x, std::size_t concurrent);

}  // namespace armtune::cli
