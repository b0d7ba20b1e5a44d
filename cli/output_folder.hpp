// An output folder as a unit (issue 14): checked before any work, locked against a second
// writer, bound to one command and one run, and changed only by whole commits — after any crash
// it holds either the complete previous result or the complete new one.
//
// Layout (hidden bookkeeping beside the results):
//   D/.armtune/folder.lock   flock(2) target; holds "pid <pid> command <cmd>" of the holder
//   D/.armtune/folder.json   marker {command, fingerprint}: which run's results D holds
//   U/.armtune/files         manifest: the result files of unit U, one name a line
//   U/.armtune/commit        journal of a commit in progress (its presence = committed)
//   U/.armtune/staging/      the new files before they are moved into U
// A unit U is D itself or a job folder under D (a study's runs/<optimizer>/<r>): each job is
// its own unit with its own lock (U/.armtune/folder.lock), so resume and shards work per job.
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
#include <vector>

namespace armtune::cli {

// Which run a folder holds: the command, and a fingerprint of the settings that decide its
// results (settings_fingerprint of study_common.hpp, or any stable hash).
struct FolderClaim {
  std::string command;
  std::string fingerprint;
};

enum class FolderAccess {
  exclusive,  // one process (tune, simulate, compare, a whole study)
  shared,     // several processes of ONE run (shards of a study): the marker must match, the
              // jobs are locked one by one (OutputFolder::try_job)
};

// An advisory lock on dir/.armtune/folder.lock, released when the object (or the process) ends.
class FolderLock {
 public:
  // Never waits. Throws ConfigError naming the holder (pid, command) when another process holds
  // a conflicting lock; returns nullopt instead when `or_nullopt`.
  static std::optional<FolderLock> take(const std::string& dir, FolderAccess access, const std::string& command,
                                        bool or_nullopt = false);
  FolderLock(FolderLock&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  FolderLock& operator=(FolderLock&&) = delete;
  FolderLock(const FolderLock&) = delete;
  ~FolderLock();

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

// A set of result files committed as a whole (see the protocol above).
class Unit {
 public:
  // dir must exist and be locked by the caller. Recovers an interrupted commit first.
  explicit Unit(std::string dir);
  const std::string& dir() const { return dir_; }

  // Writes `content` to staging/<name> (name: a file name, may contain '/'); throws
  // std::runtime_error "cannot write <path>: <reason>" (ENOSPC, EROFS …) after removing staging.
  void stage(const std::string& name, const std::string& content);
  // The staging folder (created): a file written into it directly (e.g. by a job's after_tune)
  // is committed with the staged ones.
  std::string staging_dir() const;
  // Commits the staged files (record.json last). `keep`: files of the manifest to keep although
  // not staged (e.g. record.json when only plots are added); every other earlier file goes.
  void commit(const std::vector<std::string>& keep = {});
  // Adds files already written into dir (the figures gnuplot writes) to the manifest.
  void adopt(const std::vector<std::string>& names);
  // adopt() for figures written by gnuplot: each PNG (a path in dir) and its .gp script.
  void adopt_figures(const std::vector<std::string>& pngs);
  // The manifest: the unit's result files.
  std::vector<std::string> files() const;

 private:
  void recover();
  std::string dir_;
  std::vector<std::string> staged_;
};

class OutputFolder {
 public:
  // Checks `dir` before any work: creates it (and .armtune/); refuses with ConfigError (exit 2,
  // one line naming the path) a path that is a file, a folder that cannot be written or is on a
  // read-only file system, a folder locked by another process (naming it), and a folder that
  // holds another command's or another run's results (marker) unless `force`. The marker is
  // written when absent (or forced) — never before these checks pass.
  // A folder that open() created and that holds no result when the object ends (the command
  // was refused or failed before its first commit) is removed again: a refusal writes nothing.
  static OutputFolder open(const std::string& dir, const FolderClaim& claim, FolderAccess access, bool force);
  OutputFolder(OutputFolder&& o) noexcept
      : dir_(std::move(o.dir_)), lock_(std::move(o.lock_)), created_(o.created_), unit_(std::move(o.unit_)) {
    o.created_ = false;
  }
  ~OutputFolder();

  const std::string& dir() const { return dir_; }
  // The folder's own unit (its top-level result files).
  Unit& unit() { return *unit_; }
  // A job folder (dir/<relative>) as a unit with its own exclusive lock, or nullopt when
  // another process (a shard) holds it.
  struct Job {
    FolderLock lock;
    Unit unit;
  };
  std::optional<Job> try_job(const std::string& relative) const;

 private:
  OutputFolder(std::string dir, FolderLock lock) : dir_(std::move(dir)), lock_(std::move(lock)) {}
  std::string dir_;
  FolderLock lock_;
  bool created_ = false;  // open() made the folder
  std::optional<Unit> unit_;
};

}  // namespace armtune::cli
