// An output folder as a unit (issue 14): checked before any work, locked against a second
// writer, bound to one command and one run, and changed only by whole commits — after any crash
// it holds either the complete previous result or the complete new one.
//
// Layout (hidden bookkeeping beside the results):
//   D/.armtune/folder.lock   flock(2) target; holds "pid <pid> command <cmd>" of the holder
//   D/.armtune/folder.json   marker {command, fingerprint, settings}: which run's results D holds
//   D/.armtune/claim.lock    held while a process checks or writes the marker (never long)
//   D/.armtune/unit.lock     held by the shard that writes D's own files (shared access)
//   U/.armtune/files         manifest: the result files of unit U, one name a line
//   U/.armtune/commit        journal of a commit in progress (its presence = committed)
//   U/.armtune/staging/      the new files before they are moved into U
// A unit U is D itself or a job folder under D (a study's runs/<optimizer>/<r>, a sweep's
// points/<k>): each job is its own unit with its own lock (U/.armtune/folder.lock), so resume,
// shards and MPI ranks work per job (cli/job_list.hpp).
//
// Commit protocol (Unit::commit): every file is written under staging/ (a full disk or a
// read-only file system fails here, with the path, and U is untouched); the journal listing the
// new files is renamed into place — the commit point; the files are moved into U with
// record.json last; files of the previous manifest the new run did not write (stale plots of
// another law) are removed; the manifest is replaced; the journal removed. Opening a unit rolls
// an interrupted commit forward (journal present) or drops its staging (journal absent), and
// removes orphan `*.tmp.<pid>` files of dead processes.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "folder_files.hpp"

namespace armtune::cli {

// Which run a folder holds: the command, and a fingerprint of the settings that decide its
// results (settings_fingerprint of study_common.hpp, or any stable hash). `settings` (optional)
// is stored in the marker so that a refusal can name the settings that differ.
struct FolderClaim {
  FolderClaim(std::string command_, std::string fingerprint_, nlohmann::json settings_ = nullptr, bool jobs_ = false)
      : command(std::move(command_)),
        fingerprint(std::move(fingerprint_)),
        settings(std::move(settings_)),
        jobs(jobs_) {}
  std::string command;
  std::string fingerprint;
  nlohmann::json settings;  // null: not stored
  // A job list's folder (study, sweep, benchmark): its jobs are committed one by one, so when
  // --force replaces another run the earlier run's job folders and summary go at once.
  bool jobs = false;
};

enum class FolderAccess {
  exclusive,  // one process (tune, simulate, compare, a study without --shard)
  shared,     // several processes of ONE run (--shard slices, an MPI rank 0): the marker must
              // match, each job is locked by itself (OutputFolder::try_job), and the folder's own
              // files (the summary) are written under a lock of their own
};

// An advisory flock(2) on a file, released when the object (or the process) ends.
class FolderLock {
 public:
  // The lock of folder `dir` (dir/.armtune/folder.lock). Never waits. exclusive: LOCK_EX;
  // shared: LOCK_EX when nobody else holds it (`alone` set true), else LOCK_SH. Throws
  // ConfigError naming the holder (pid, command) when the lock conflicts; returns nullopt
  // instead when `or_nullopt`.
  static std::optional<FolderLock> take(const std::string& dir, FolderAccess access, const std::string& command,
                                        bool or_nullopt = false, bool* alone = nullptr);
  // A blocking LOCK_EX on `path` (created): short critical sections (the marker's claim).
  static FolderLock wait(const std::string& path);
  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  ~FolderLock();
  // LOCK_EX -> LOCK_SH (a shard that claimed the folder alone lets the other shards in).
  void share();

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// One staged file written piece by piece (Unit::stage_stream): into staging/<name>.tmp.<pid>,
// then `commit` syncs it and renames it to staging/<name>, which the unit's commit then moves
// like a stage()d file. Not committed, it is removed with the unit's staging when the object
// ends (as after a failed stage()). `write` may be called
// from any one thread at a time; it throws std::runtime_error "cannot write <path>: <reason>".
class StagedStream {
 public:
  StagedStream(StagedStream&& o) noexcept;
  StagedStream& operator=(StagedStream&&) = delete;
  StagedStream(const StagedStream&) = delete;
  ~StagedStream();
  void write(const char* data, std::size_t size);
  void commit();

 private:
  friend class Unit;
  StagedStream(class Unit& unit, std::string name, std::string path);
  class Unit* unit_;
  std::string name_;
  detail::DurableFile file_;
  bool committed_ = false;
};

// A set of result files committed as a whole (see the protocol above).
class Unit {
 public:
  // dir must exist and be locked by the caller. Recovers an interrupted commit first.
  explicit Unit(std::string dir);
  const std::string& dir() const { return dir_; }

  // True when `name` is among the committed files of the unit in `dir` (its manifest) and on
  // disk (removing it by hand asks for the job again); reads only, takes no lock. A folder written before units existed
  // (no .armtune/) counts `name` as committed when it exists: such writers wrote their marker file last.
  static bool committed(const std::string& dir, const std::string& name);

  // Writes `content` to staging/<name> (name: a file name, may contain '/'); throws
  // std::runtime_error "cannot write <path>: <reason>" (ENOSPC, EROFS …) after removing staging.
  void stage(const std::string& name, const std::string& content);
  // The same for a file written while the command works (a run's time series, written as the
  // run goes): staged when the returned object's commit() returns.
  StagedStream stage_stream(const std::string& name);
  // Commits the staged files (record.json last, or `last` when given: the file whose presence
  // marks the unit finished). `keep`: files of the manifest to keep although not staged;
  // every other earlier file goes.
  void commit(const std::vector<std::string>& keep = {}, const std::string& last = "");
  // Adds files already written into dir (the figures gnuplot writes) to the manifest.
  void adopt(const std::vector<std::string>& names);
  // adopt() for figures written by gnuplot: each PNG (a path in dir) and its .gp script.
  void adopt_figures(const std::vector<std::string>& pngs);
  // The manifest: the unit's result files.
  std::vector<std::string> files() const;

 private:
  friend class StagedStream;
  void recover();
  void add_staged(const std::string& name);
  std::string dir_;
  std::vector<std::string> staged_;
};

class OutputFolder {
 public:
  // Checks `dir` before any work: creates it (and .armtune/); refuses with ConfigError (exit 2,
  // one line naming the path) a path that is a file, a folder that cannot be written or is on a
  // read-only file system, a folder locked by another process (naming it; with `shared`, only
  // an exclusive holder conflicts), and a folder that holds another command's or another run's
  // results (marker; naming up to five differing settings) unless `force` — and never while
  // shards of that other run hold it. The check and the marker's write happen under a short
  // claim lock (.armtune/claim.lock), so shards starting at once bind the folder to one run.
  // A folder that open() created and that holds no result when the object ends (the command
  // was refused or failed before its first commit) is removed again: a refusal writes nothing.
  static OutputFolder open(const std::string& dir, const FolderClaim& claim, FolderAccess access, bool force);
  OutputFolder(OutputFolder&& o) noexcept
      : dir_(std::move(o.dir_)),
        access_(o.access_),
        lock_(std::move(o.lock_)),
        unit_lock_(std::move(o.unit_lock_)),
        created_(o.created_),
        unit_(std::move(o.unit_)) {
    o.created_ = false;
  }
  OutputFolder& operator=(OutputFolder&&) = delete;
  ~OutputFolder();

  const std::string& dir() const { return dir_; }
  // The folder's own unit (its top-level result files). With shared access its first call waits
  // for .armtune/unit.lock (held until the object ends), so two shards never commit at once.
  Unit& unit();
  // A job folder (a path under dir(), e.g. dir()/runs/aspso/1) as a unit with its own exclusive
  // lock, or nullopt when another process (a shard, an MPI rank 0) holds it.
  struct Job {
    FolderLock lock;
    Unit unit;
  };
  std::optional<Job> try_job(const std::string& job_dir) const;

 private:
  OutputFolder(std::string dir, FolderAccess access, FolderLock lock)
      : dir_(std::move(dir)), access_(access), lock_(std::move(lock)) {}
  std::string dir_;
  FolderAccess access_;
  FolderLock lock_;
  std::optional<FolderLock> unit_lock_;
  bool created_ = false;  // open() made the folder
  std::optional<Unit> unit_;
};

}  // namespace armtune::cli
