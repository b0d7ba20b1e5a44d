// Advisory locks (flock(2)) that leave no file behind: the lock file is created when taken and
// unlinked when released. A process that opened the file just before it was unlinked finds,
// after flock, that the path no longer names the inode it locked, and retries — so at most one
// process holds a path at a time, and a finished run's folder holds no lock files.
//
// Used by the job-list drivers (job_list.hpp): one lock per job (<job dir>.lock) so that shards,
// an MPI rank 0 and plain runs can work in one output folder at once without running a job
// twice, and a claim lock (<out>/study.json.lock) around the check-or-write of the folder's
// fingerprint marker, so that two processes starting at once cannot bind the folder to two
// different runs. The kernel drops a lock when its holder dies (kill -9 included); a stale lock
// file left by a killed holder is taken over by the next process.
//
// Merge note (issue 14): the output-folder unit (lock, marker, staging) of the hardening work
// may replace the claim lock; the per-job lock is what lets several writers share one folder.
#pragma once

#include <optional>
#include <string>

namespace armtune::cli {

class FileLock {
 public:
  // Takes the lock on `path` (creating it and its parent folders). wait = false: returns
  // std::nullopt at once when another process holds it; wait = true: blocks until it is free.
  // Throws std::runtime_error naming the path when the file cannot be created.
  static std::optional<FileLock> acquire(const std::string& path, bool wait);

  FileLock(FileLock&& other) noexcept;
  FileLock& operator=(FileLock&& other) noexcept;
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;
  ~FileLock();  // unlinks the file, then releases the lock

  const std::string& path() const { return path_; }

 private:
  FileLock(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  void release() noexcept;
  std::string path_;
  int fd_ = -1;
};

// "pid 1234 on host h" as written into a lock file by its holder, or "" when unreadable.
std::string lock_holder(const std::string& path);

}  // namespace armtune::cli
