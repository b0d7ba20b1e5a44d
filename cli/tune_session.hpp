// One `armtune tune` run with its interrupt handling, periodic checkpoint and resume (issue 14,
// docs/cli.md (interrupting and resuming a tune); method.md §7.7 for the optimiser side).
//
// - SIGINT / SIGTERM only note the signal (tune_signals.hpp); the optimiser stops at its next
//   boundary: a swarm finishes the batch in flight (its iteration) — a lane batch spans every
//   thread and cannot be cut at a point without making the result depend on where — NLopt the
//   evaluation in flight. The command then writes best_params.toml, convergence.csv, record.json
//   ("status": "interrupted") and the checkpoint, prints one line on stderr with the command that
//   resumes, and exits 130 (SIGINT) / 143 (SIGTERM).
// - Swarms write D/checkpoint/state.json every tuning.checkpoint_every iterations (configs/), so a
//   kill -9 loses at most that many; NLopt appends every evaluation to D/checkpoint/evaluations.tsv
//   (flushed to the kernel, never synced) and loses none.
// - `tune --resume D` continues: the swarm from its state, NLopt by replaying its trace.
// - A finished run removes D/checkpoint.
#pragma once

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "armtune/config/error.hpp"
#include "progress_log.hpp"
#include "tune_checkpoint.hpp"
#include "tune_signals.hpp"

namespace armtune::cli {

// The refusal of a checkpoint made on the other kernel (lanes or scalar, docs/lanes.md), thrown
// before the first evaluation: exit 2 for `tune --resume`; a job list starts the run afresh.
class KernelMismatch : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

class TuneSession {
 public:
  // dir: the run's --out. inv: what was asked (stored in the checkpoint). fingerprint:
  // tune_fingerprint of the run. resume: the checkpoint being continued, or null for a fresh run;
  // ConfigError (exit 2, nothing written) when its fingerprint is not `fingerprint`.
  // handlers = false (a run of a study, sweep or benchmark, study_common.hpp): the session polls
  // the signal note but installs no handlers — the job list does (run_job_list) and reports the
  // interrupt; without them a signal ends the process and the checkpoint continues the run.
  TuneSession(std::string dir, TuneInvocation inv, std::string fingerprint, const TuningConfig& t,
              const TuneCheckpoint* resume, bool handlers = true);
  ~TuneSession();
  TuneSession(const TuneSession&) = delete;
  TuneSession& operator=(const TuneSession&) = delete;

  // The hooks of tune() (tune_outputs.hpp): progress.jsonl, the interrupt poll, the checkpoint.
  // Installs the signal handlers (until the session ends) unless constructed without handlers.
  TuneHooks hooks(const Ensemble* ensemble);

  // True when the run ended on a signal (stop_reason "interrupted").
  static bool interrupted(const TuneResult& r);
  // Adds "status" ("complete" | "interrupted") and, when interrupted, {"interrupted": {signal,
  // iterations_done, evaluations_done, resume}} to a record.
  void annotate(nlohmann::json& record, const TuneResult& r) const;
  // After the results are written: a complete run removes the checkpoint and returns 0; an
  // interrupted one keeps it and returns 128 + the signal (with handlers, after printing its one
  // line on stderr).
  int finish(const TuneResult& r);

 private:
  void start(const TuningCost& cost);
  void on_record(const IterationRecord& r);
  void on_swarm_boundary(const SwarmCheckpoint& s, const std::vector<IterationRecord>& log, const char* reason);
  void on_evaluation(const double* x, std::size_t d, double J);
  std::string state_json(const SwarmCheckpoint* s, const std::vector<IterationRecord>* log) const;
  std::string resume_command() const;

  std::string dir_;
  TuneInvocation inv_;
  std::string fingerprint_;
  std::string optimizer_;
  std::size_t dimension_;
  std::size_t budget_;
  std::size_t every_;
  const TuneCheckpoint* resume_;
  bool handlers_;
  FaultHooks faults_;
  RunControl control_;
  std::unique_ptr<InterruptGuard> guard_;
  std::unique_ptr<ProgressLog> live_;
  const TuningCost* cost_ = nullptr;
  std::string kernel_;
  CostCounters before_;
  std::FILE* trace_ = nullptr;
  std::size_t nlopt_evaluations_ = 0;
};

}  // namespace armtune::cli
