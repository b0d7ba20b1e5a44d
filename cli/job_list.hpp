// The work of a resumable command (study, sweep-weights, sweep-boundary in distributed mode; the
// benchmark) as a list of independent jobs, and the drivers that run it in one process, as one
// slice of N (`--shard k/N`, e.g. a Slurm array task) or across MPI ranks (`--mpi`).
//
// A command plugs in by implementing JobList (what its jobs are, which are finished on disk, how
// to compute one job's files) and calling run_job_list; when that says so it builds its summary
// from the files on disk exactly as a single process does, so every mode gives the same bytes.
// A job computes its files in memory and writes nothing itself: the driver commits them into the
// job's folder (on MPI, on rank 0's disk: no shared file system is needed for the outputs).
// Folders are output units (output_folder.hpp): the driver opens --out through OutputFolder
// (exclusive in one process, shared by the shards of one run and by an MPI rank 0), each job
// folder is a unit with its own lock, and its files are staged and committed as a whole.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "output_folder.hpp"

namespace armtune::cli {

// One output file of a job: `name` is relative to the job's folder, `content` its bytes.
struct JobFile {
  std::string name;
  std::string content;
};

// What one job produced. `files` are staged and committed as one unit; the last one is the job's
// commit marker (moved last; JobList::finished asks Unit::committed for it), so a crash never
// leaves a job that looks finished without all its files. `summary` ends the progress line, e.g. "best J 14.08 in 0.4
// s".
struct JobResult {
  std::vector<JobFile> files;
  std::string summary;
};

class JobList {
 public:
  virtual ~JobList() = default;
  virtual std::size_t size() const = 0;
  // Job k's folder (k < size()), under the output folder: a unit (output_folder.hpp) whose lock
  // the driver holds while the job runs and commits.
  virtual std::string dir(std::size_t k) const = 0;
  // Job k in progress lines and messages, e.g. "aspso run 3/5".
  virtual std::string label(std::size_t k) const = 0;
  // Appended to label(k) when job k starts, e.g. ", seed 123" (default: nothing).
  virtual std::string start_note(std::size_t) const { return ""; }
  // True when job k's commit marker is committed in its unit (Unit::committed) and belongs to
  // this run; throws ConfigError (exit 2) when it belongs to another run (another fingerprint).
  // Reads only job k's folder.
  virtual bool finished(std::size_t k) const = 0;
  // Computes job k (k < size()) and returns its files; writes nothing. May print progress on
  // stderr. Must give the same bytes in any process for the same k (results are seeded per job).
  virtual JobResult run(std::size_t k) const = 0;
  // What a job is called in counts: "runs" (tuning runs), "points" (sweep points).
  virtual const char* noun() const { return "runs"; }
  // True when run() stops at SIGINT / SIGTERM by throwing JobInterrupted after saving what it
  // did (a tuning run's checkpoint): run_job_list then installs the noting handlers
  // (tune_signals.hpp) while its jobs run. Else a signal ends the process as usual.
  virtual bool interruptible() const { return false; }
};

// Thrown by JobList::run when a signal stopped the job where it could save its state; `where`
// names the job and that state, e.g. "aspso run 2/5 after 120 of 1860 evaluations (checkpoint in …)".
class JobInterrupted : public std::runtime_error {
 public:
  JobInterrupted(int signal, const std::string& where)
      : std::runtime_error("interrupted: " + where), signal(signal), where(where) {}
  int signal;
  std::string where;
};

// The output folder of a job list and the settings that bind it: its marker
// (.armtune/folder.json, output_folder.hpp) holds {command, fingerprint, settings}.
struct JobFolder {
  std::string dir;          // --out
  std::string command;      // "study", "sweep-weights", …: progress prefix and marker
  nlohmann::json settings;  // everything that decides the results (its fingerprint binds the folder)
  std::string header;       // printed on stderr by the process that writes, after the claim
  bool force = false;       // --force: replace another run's results (output_folder.hpp)
};

// What run_job_list decided: either an exit code to return at once, or the opened folder (still
// locked) into whose own unit this process now commits the summary built from disk.
struct JobListOutcome {
  std::optional<int> exit_code;
  std::optional<OutputFolder> folder;
};

// How the jobs are spread: --mpi, --shard k/N, or neither (one process, every job).
struct Distribution {
  bool mpi = false;
  std::string shard_text;    // "k/N" as given (validated by validate)
  bool shard_given = false;  // --shard was on the command line (even as "")
  std::size_t shard = 0;     // k in 1..N (0: no shard)
  std::size_t shards = 0;    // N
  bool distributed() const { return mpi || shard_given; }
};

// Adds --mpi and --shard k/N to a command.
void add_distribution_options(CLI::App* sub, Distribution& d);

// Parses and checks d.shard_text into shard/shards; throws ConfigError (exit 2) naming the flag,
// the value and the allowed form; also refuses --mpi with --shard, and --mpi in a binary built
// without MPI. Call before any work.
void validate(Distribution& d);

// Opens the folder (OutputFolder::open: exclusive in one process, shared for --shard and on MPI
// rank 0; ConfigError on another run's marker, nothing written), then runs the unfinished jobs as
// `d` says, committing each job's unit as soon as it ends:
//   one process: every unfinished job, in order;
//   --shard k/N: the unfinished jobs j with j mod N = k − 1 (0-based j), in order;
//   --mpi: rank 0 opens the folder and checks every rank's fingerprint, hands out the unfinished
//          jobs one at a time to ranks 1…P−1 and commits the files they send back (one rank: it
//          runs them).
// A job whose lock another process holds is skipped (that process runs it). Returns the folder
// when this process should now build the summary from disk (every job finished, and it is the one
// process, a shard, or rank 0), else the exit code to return at once: 0 for an MPI worker rank and
// for a shard whose slice is done while other jobs are not (it says so on stderr), 1 when jobs
// failed or are held by others (it names them). A failing job stops a single process (its
// exception propagates, as before); under MPI the other jobs go on and rank 0 names it.
// SIGINT / SIGTERM in one process or a shard, with an interruptible list: the running job saves
// its state and stops, no further job starts, and the exit code is 128 + the signal (one line
// on stderr says where it stopped); the same command continues. Under MPI a signal ends the run
// abruptly (mpirun forwards it), and the checkpoints continue it.
JobListOutcome run_job_list(const JobList& jobs, const JobFolder& folder, const Distribution& d);

// Stages a job's files in its unit and commits them (the last file is the marker, moved last).
void commit_job(Unit& unit, const JobResult& result);

// The jobs that are not finished, by label, for messages ("aspso run 2/5, pso run 1/5").
std::string unfinished_labels(const JobList& jobs, const std::vector<std::size_t>& which);

// ---- for the drivers (job_list.cpp, mpi/job_list_mpi.cpp) ----------------------------------------

// OutputFolder::open of the job list's folder with `access` (its claim names the settings).
OutputFolder open_job_folder(const JobFolder& folder, FolderAccess access);

// The jobs not yet finished (in list order) among those with j mod shards = shard − 1 (every
// job when shards = 0); `finished` gets how many of those were finished.
std::vector<std::size_t> unfinished_jobs(const JobList& jobs, std::size_t shard, std::size_t shards,
                                         std::size_t& finished);

// Progress lines of a job list on stderr: "<command>: <label><note> (i of n to do)" when a job
// starts, "<command>: <label>: <summary>; d/N <noun> done, E s elapsed, ~L s left" when it ends.
class JobProgress {
 public:
  JobProgress(const JobList& jobs, std::string command, std::size_t finished, std::size_t to_do);
  void started(std::size_t k, const std::string& where = "");
  void ended(std::size_t k, const std::string& summary);
  std::size_t ended_count() const { return ended_; }

 private:
  const JobList& jobs_;
  std::string command_;
  std::size_t finished_, to_do_, started_ = 0, ended_ = 0;
  double start_;
};

}  // namespace armtune::cli
