// What `armtune study` and `armtune sweep-weights` share: the settings fingerprint that keeps
// one output directory to one study, resumable run directories (a run counts as finished once
// its record.json exists — written atomically and last), the sequential run loop with an ETA
// over all runs, and reading finished runs back.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "armtune/analysis/study_summary.hpp"
#include "armtune/config/config.hpp"
#include "armtune/optimisers/tuning_config.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "tune_outputs.hpp"

namespace armtune::cli {

// Directory name of an optimiser under runs/: its name with ':' replaced by '_'
// (nlopt:GN_CRS2_LM -> nlopt_GN_CRS2_LM).
std::string optimizer_dir_name(const std::string& optimizer);

// The settings that decide a tuning run's result: the config as loaded (after --set; without
// `base`, [study], [sweep_weights], [sweep_boundary], tuning.threads and tuning.optimizer — the
// thread count does not change results and the optimiser is chosen per run), the plant, the
// stopping rule (budget and iteration cap after --budget), plus `extra` (e.g. the seed base).
nlohmann::json run_settings(const Experiment& x, const TuningConfig& t, const nlohmann::json& extra);
// FNV-1a 64-bit hash of the settings' JSON text (keys sorted), 16 hex digits.
std::string settings_fingerprint(const nlohmann::json& settings);

// Binds `dir` to these settings: writes dir/study.json {command, fingerprint, settings} when it
// is absent; otherwise checks that its command and fingerprint match. On a mismatch throws
// ConfigError (exit code 2) naming up to five differing settings, before anything is written.
void claim_output_dir(const std::string& dir, const std::string& command, const nlohmann::json& settings);

// One tuning run of a study: where it goes and what it runs.
struct TuneJob {
  std::string label;  // progress label, e.g. "aspso run 3/5"
  std::string dir;    // run directory (record.json, convergence.csv, best_params.toml)
  const Experiment* x = nullptr;
  TuningConfig tuning;  // optimiser and budget already chosen
  std::uint64_t seed = 0;
  std::string command;   // "study" | "sweep-weights" | "benchmark", stored in the record
  nlohmann::json extra;  // stored under record["study"] (must hold "fingerprint")
  // Called once the run's convergence.csv and best_params.toml are written and before its
  // record.json (so what it writes into `dir` is part of the finished run), e.g. the benchmark's
  // re-simulation on the validation scenarios. Empty: nothing.
  std::function<void(const TuneJob&, const TuneResult&)> after_tune;
};

// True when dir/record.json exists.
bool run_finished(const std::string& dir);

// Runs one job whatever its state: tunes, writes convergence.csv and best_params.toml, calls
// after_tune, then writes record.json (atomically and last: it marks the run finished). The unit
// of work of run_jobs (and of any other distribution of a job list). `progress_label`: the label
// of the tuner's progress lines.
TuneResult run_one_job(const TuneJob& job, const std::string& progress_label);

// Runs the unfinished jobs in order (a finished one is skipped; "skipping N finished runs" on
// stderr), writing each run's convergence.csv and best_params.toml, then record.json, as soon as
// it ends. Progress on stderr: the running job, its best J, runs done and an ETA over all the
// runs still to do. Throws ConfigError (exit 2) if a finished run's record carries another
// fingerprint than its job.
void run_jobs(const std::vector<TuneJob>& jobs, const std::string& what);

// A finished run read back from dir/record.json (and convergence.csv for the curves).
struct FinishedRun {
  nlohmann::json record;
  double best_cost = kMissing;
  double evaluations = 0.0, wall_seconds = 0.0;
  std::vector<double> mae_ss, chatter_pp;  // per joint of the re-simulated best θ (NaN: missing)
};
FinishedRun read_run(const std::string& dir);
// Best-so-far curves of dir/convergence.csv: (x = iteration, x = evaluations).
std::pair<StepCurve, StepCurve> read_convergence_curves(const std::string& dir);

}  // namespace armtune::cli
