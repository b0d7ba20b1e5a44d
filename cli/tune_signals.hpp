// SIGINT / SIGTERM during `armtune tune` (issue 14): the handlers only note the signal
// (async-signal-safe); the optimiser polls the note at its boundaries (RunControl::stop_requested,
// run_control.hpp) and the command then writes its best-so-far, log and checkpoint and exits
// 128 + the signal's number. A second signal while those files are written is noted and changes
// nothing: every file is written to a temporary and renamed, so none is ever half written.
//
// Test hooks (deterministic interrupts, docs/cli.md): ARMTUNE_FAULT_INTERRUPT_AFTER=E raises
// SIGINT (ARMTUNE_FAULT_SIGNAL=TERM: SIGTERM) once E evaluations are done; ARMTUNE_FAULT_KILL_AFTER=E
// raises SIGKILL at the first iteration record with at least E evaluations, after progress.jsonl
// and before that iteration's checkpoint (the worst moment a kill -9 can pick).
#pragma once

#include <cstddef>

namespace armtune::cli {

// Installs the noting handlers for SIGINT and SIGTERM; the previous ones are back when it ends.
// One at a time per process.
class InterruptGuard {
 public:
  InterruptGuard();
  ~InterruptGuard();
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

  // The first signal received since construction (SIGINT or SIGTERM), or 0.
  static int signal();
};

// "SIGINT" | "SIGTERM" | "signal N".
const char* signal_name(int signal);

// The test hooks above, read from the environment once (ConfigError naming the variable when a
// value is not an integer >= 1).
struct FaultHooks {
  std::size_t interrupt_after = 0;  // 0 = off
  int interrupt_signal = 0;         // SIGINT or SIGTERM
  std::size_t kill_after = 0;       // 0 = off
  static FaultHooks from_environment();
  // Raises the interrupt signal once evaluations >= interrupt_after (once per process).
  void maybe_interrupt(std::size_t evaluations);
  // Raises SIGKILL once evaluations >= kill_after.
  void maybe_kill(std::size_t evaluations) const;

 private:
  bool interrupted_ = false;
};

}  // namespace armtune::cli
