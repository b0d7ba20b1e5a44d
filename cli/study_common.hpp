// What `armtune study`, `armtune sweep-weights` and `armtune benchmark` share: the settings
// fingerprint that keeps one output folder to one study (its marker, output_folder.hpp),
// resumable run folders (each an output unit; a run counts as finished once its record.json is
// committed — moved last), tuning runs as a job list (run in one process, as shards or over MPI
// by job_list.hpp), and reading finished runs back.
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
#include "ensemble.hpp"
#include "job_list.hpp"
#include "tune_outputs.hpp"

namespace armtune::cli {

// Directory name of an optimiser under runs/: its name with ':' replaced by '_'
// (nlopt:GN_CRS2_LM -> nlopt_GN_CRS2_LM).
std::string optimizer_dir_name(const std::string& optimizer);

// The settings that decide a tuning run's result: the config as loaded (after --set; without
// `base`, [study], [sweep_weights], [sweep_boundary], tuning.threads, tuning.checkpoint_every and
// tuning.optimizer — neither the thread count nor tune's checkpoints change results, and the optimiser is
// chosen per run), the plant, the
// stopping rule (budget and iteration cap after --budget), plus `extra` (e.g. the seed base).
nlohmann::json run_settings(const Experiment& x, const TuningConfig& t, const nlohmann::json& extra);
// FNV-1a 64-bit hash of the settings' JSON text (keys sorted), 16 hex digits.
std::string settings_fingerprint(const nlohmann::json& settings);

// One tuning run of a study: where it goes and what it runs.
struct TuneJob {
  std::string label;  // progress label, e.g. "aspso run 3/5"
  std::string dir;    // run directory (record.json, convergence.csv, best_params.toml)
  const Experiment* x = nullptr;
  TuningConfig tuning;  // optimiser and budget already chosen
  std::uint64_t seed = 0;
  std::string command;   // "study" | "sweep-weights" | "benchmark", stored in the record
  nlohmann::json extra;  // stored under record["study"] (must hold "fingerprint")
  // Optional (e.g. the benchmark's re-simulation on its validation scenarios): called after the
  // tuning run with the job's files so far (convergence.csv, best_params.toml), before anything
  // is committed; may add files (committed before record.json, so they are part of a finished
  // run) and fields to the record. Writes nothing itself (an MPI worker has no output folder).
  std::function<void(const TuneResult&, std::vector<JobFile>& files, nlohmann::json& record)> more;
  const Ensemble* ensemble = nullptr;  // [tuning.ensemble]'s members, or null: x alone
};

// True when dir/record.json is committed (Unit::committed).
bool run_finished(const std::string& dir);

// A list of tuning runs as a job list (job_list.hpp): job k is jobs[k]; it writes
// convergence.csv, best_params.toml, then record.json (the commit marker); finished(k) also
// checks that the record carries the job's fingerprint. `what` prefixes messages ("study").
// While a job runs, the process running it writes its live log <dir>/progress.jsonl
// (progress_log.hpp) and its checkpoint <dir>/checkpoint (as `tune` does, docs/cli.md) there:
// under MPI on the worker's host, at the same path. A job run again after its run was cut (a
// kill, a signal, a lost node) continues from that checkpoint and gives the same bits; a
// finished run removes it.
class TuneJobList : public JobList {
 public:
  // Job k is make(k) (k < count), built when asked for and not kept: a study of 100 000 runs per
  // optimiser holds no list of 400 000 jobs (issue 14). `make` must give the same job for the
  // same k every time.
  TuneJobList(std::size_t count, std::function<TuneJob(std::size_t)> make, std::string what)
      : count_(count), make_(std::move(make)), what_(std::move(what)) {}
  // A list held by the caller (it must outlive this object).
  TuneJobList(const std::vector<TuneJob>& jobs, std::string what)
      : TuneJobList(
            jobs.size(), [&jobs](std::size_t k) { return jobs[k]; }, std::move(what)) {}
  std::size_t size() const override { return count_; }
  std::string dir(std::size_t k) const override { return make_(k).dir; }
  std::string label(std::size_t k) const override { return make_(k).label; }
  std::string start_note(std::size_t k) const override;
  bool finished(std::size_t k) const override;
  JobResult run(std::size_t k) const override;
  bool interruptible() const override { return true; }

 private:
  std::size_t count_;
  std::function<TuneJob(std::size_t)> make_;
  std::string what_;
};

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
