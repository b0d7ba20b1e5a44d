#include "output_folder.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "armtune/config/error.hpp"
#include "folder_files.hpp"

namespace armtune::cli {

namespace fs = std::filesystem;

namespace detail {

std::string meta(const std::string& dir, const std::string& name) { return dir + "/" + kMeta + "/" + name; }

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> out;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

DurableFile::DurableFile(std::string path)
    : path_(std::move(path)), tmp_(path_ + ".tmp." + std::to_string(::getpid())) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail(errno);
}

DurableFile::DurableFile(DurableFile&& o) noexcept
    : path_(std::move(o.path_)), tmp_(std::move(o.tmp_)), fd_(o.fd_), written_(o.written_), handed_(o.handed_) {
  o.fd_ = -1;
  o.tmp_.clear();
}

DurableFile::~DurableFile() {
  if (fd_ >= 0) ::close(fd_);
  if (!tmp_.empty()) ::unlink(tmp_.c_str());
}

void DurableFile::fail(int err) const { throw std::runtime_error("cannot write " + path_ + ": " + std::strerror(err)); }

void DurableFile::write(const char* data, std::size_t size) {
  if (fd_ < 0) throw std::logic_error("DurableFile::write after commit");
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd_, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      fail(errno);
    }
    done += static_cast<std::size_t>(n);
  }
  written_ += static_cast<long long>(size);
}

void DurableFile::start_writeback() {
  if (fd_ < 0) throw std::logic_error("DurableFile::start_writeback after commit");
  if (written_ == handed_) return;
  if (::sync_file_range(fd_, handed_, written_ - handed_, SYNC_FILE_RANGE_WRITE) != 0) {
    // EINVAL, ESPIPE, ENOSYS, EOPNOTSUPP: no early writeback here; commit()'s fsync does it all
    if (errno != EINVAL && errno != ESPIPE && errno != ENOSYS && errno != EOPNOTSUPP) fail(errno);
  }
  handed_ = written_;
}

void DurableFile::commit() {
  if (fd_ < 0) throw std::logic_error("DurableFile::commit twice");
  const int fd = fd_;
  fd_ = -1;
  int err = ::fsync(fd) != 0 ? errno : 0;
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err == 0 && ::rename(tmp_.c_str(), path_.c_str()) != 0) err = errno;
  if (err != 0) fail(err);
  tmp_.clear();
}

void write_durable(const std::string& path, const std::string& content) {
  DurableFile f(path);
  f.write(content.data(), content.size());
  f.commit();
}

}  // namespace detail

using namespace detail;

namespace {

const char* kRecord = "record.json";

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += n + "\n";
  return s;
}

// The fault-injection hook of the crash tests: ARMTUNE_FAULT_COMMIT=N ends the process (as
// kill -9 would) after N files of a commit are moved.
int fault_after() {
  const char* v = std::getenv("ARMTUNE_FAULT_COMMIT");
  return v ? std::atoi(v) : -1;
}

// Removes `*.tmp.<pid>` of processes that no longer run (a crashed writer's leftovers).
void remove_orphans(const std::string& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    const std::size_t at = name.rfind(".tmp.");
    if (at == std::string::npos || !e.is_regular_file(ec)) continue;
    const std::string pid = name.substr(at + 5);
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH) fs::remove(e.path(), ec);
  }
}

}  // namespace

// ---- FolderLock ---------------------------------------------------------------------------------

std::optional<FolderLock> FolderLock::take(const std::string& dir, FolderAccess access, const std::string& command,
                                           bool or_nullopt, bool* alone) {
  std::error_code ec;
  fs::create_directories(fs::path(dir) / kMeta, ec);
  const std::string path = meta(dir, "folder.lock");
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw ConfigError("--out " + dir + ": cannot lock the folder: " + std::strerror(errno));
  // Shared: exclusive first, so the one who finds the folder free may (re)write its marker.
  int rc = ::flock(fd, LOCK_EX | LOCK_NB);
  if (alone) *alone = rc == 0;
  if (rc != 0 && errno == EWOULDBLOCK && access == FolderAccess::shared) rc = ::flock(fd, LOCK_SH | LOCK_NB);
  if (rc != 0) {
    const int err = errno;
    std::string holder = read_all(path);
    while (!holder.empty() && holder.back() == '\n') holder.pop_back();
    ::close(fd);
    if (or_nullopt && err == EWOULDBLOCK) return std::nullopt;
    if (err == EWOULDBLOCK)
      throw ConfigError("--out " + dir + ": in use by another armtune (" + (holder.empty() ? "unknown" : holder) +
                        "); wait for it to end or use another --out");
    throw ConfigError("--out " + dir + ": cannot lock the folder: " + std::strerror(err));
  }
  // The holder's name, for the message a second writer gets (informational: not the lock).
  const std::string me = "pid " + std::to_string(::getpid()) + ", armtune " + command + "\n";
  if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, me.data(), me.size(), 0);
  return FolderLock(fd);
}

FolderLock FolderLock::wait(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw ConfigError("cannot lock " + path + ": " + std::strerror(errno));
  int rc;
  do rc = ::flock(fd, LOCK_EX);
  while (rc != 0 && errno == EINTR);
  if (rc != 0) {
    const int err = errno;
    ::close(fd);
    throw ConfigError("cannot lock " + path + ": " + std::strerror(err));
  }
  return FolderLock(fd);
}

void FolderLock::share() {
  if (fd_ >= 0) (void)::flock(fd_, LOCK_SH);  // a conversion never conflicts with shared holders
}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the descriptor releases the flock
}

// ---- Unit ---------------------------------------------------------------------------------------

Unit::Unit(std::string dir) : dir_(std::move(dir)) {
  std::error_code ec;
  fs::create_directories(fs::path(dir_) / kMeta, ec);
  recover();
}

void Unit::recover() {
  std::error_code ec;
  const std::string journal = meta(dir_, "commit"), staging = meta(dir_, "staging");
  if (fs::exists(journal, ec)) {
    // Committed but not finished: roll forward (each move is idempotent).
    std::vector<std::string> names = read_lines(journal);
    const std::vector<std::string> old = files();
    for (const std::string& n : names)
      if (fs::exists(staging + "/" + n, ec)) fs::rename(staging + "/" + n, dir_ + "/" + n, ec);
    const std::set<std::string> now(names.begin(), names.end());
    for (const std::string& n : old)
      if (!now.count(n)) fs::remove(dir_ + "/" + n, ec);
    write_durable(meta(dir_, "files"), joined(names));
    fs::remove(journal, ec);
  }
  fs::remove_all(staging, ec);  // an uncommitted stage: the previous result stays
  remove_orphans(dir_);
  remove_orphans(dir_ + "/" + kMeta);
}

bool Unit::committed(const std::string& dir, const std::string& name) {
  std::error_code ec;
  if (!fs::exists(fs::path(dir) / kMeta, ec)) return fs::exists(fs::path(dir) / name, ec);
  const std::vector<std::string> names = read_lines(meta(dir, "files"));
  // Listed and present: a marker file removed by hand (to recompute the job) is not committed.
  return std::find(names.begin(), names.end(), name) != names.end() && fs::exists(fs::path(dir) / name, ec);
}

void Unit::stage(const std::string& name, const std::string& content) {
  const fs::path p = fs::path(meta(dir_, "staging")) / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  try {
    if (ec) throw std::runtime_error("cannot write " + p.string() + ": " + ec.message());
    write_durable(p.string(), content);
  } catch (...) {
    fs::remove_all(meta(dir_, "staging"), ec);
    staged_.clear();
    throw;
  }
  add_staged(name);
}

void Unit::add_staged(const std::string& name) {
  if (std::find(staged_.begin(), staged_.end(), name) == staged_.end()) staged_.push_back(name);
}

StagedStream Unit::stage_stream(const std::string& name) {
  const fs::path p = fs::path(meta(dir_, "staging")) / name;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error("cannot write " + p.string() + ": " + ec.message());
  return StagedStream(*this, name, p.string());
}

StagedStream::StagedStream(Unit& unit, std::string name, std::string path)
    : unit_(&unit), name_(std::move(name)), file_(std::move(path)) {}

StagedStream::StagedStream(StagedStream&& o) noexcept
    : unit_(o.unit_), name_(std::move(o.name_)), file_(std::move(o.file_)), committed_(o.committed_) {
  o.committed_ = true;  // the moved-from object owns nothing
}

StagedStream::~StagedStream() {
  if (committed_) return;
  // not committed (a failed write, a failed run): the unit's staging goes, as after a failed stage()
  std::error_code ec;
  fs::remove_all(meta(unit_->dir_, "staging"), ec);
  unit_->staged_.clear();
}

void StagedStream::write(const char* data, std::size_t size) {
  file_.write(data, size);
  file_.start_writeback();
}

void StagedStream::commit() {
  file_.commit();
  committed_ = true;
  unit_->add_staged(name_);
}

void Unit::commit(const std::vector<std::string>& keep, const std::string& last) {
  std::error_code ec;
  const fs::path staging = meta(dir_, "staging");
  for (auto it = fs::recursive_directory_iterator(staging, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string rel = it->path().lexically_relative(staging).string();
    if (it->is_regular_file() && rel.find(".tmp.") == std::string::npos &&
        std::find(staged_.begin(), staged_.end(), rel) == staged_.end())
      staged_.push_back(rel);
  }
  ec.clear();
  std::vector<std::string> order = staged_;
  // The marker (record.json) last: a reader that finds it finds every other file of the run.
  const std::string marker = last.empty() ? kRecord : last;
  std::stable_partition(order.begin(), order.end(), [&](const std::string& n) { return n != marker; });
  std::vector<std::string> names = order;
  const std::vector<std::string> old = files();
  for (const std::string& k : keep)
    if (std::find(names.begin(), names.end(), k) == names.end() && std::find(old.begin(), old.end(), k) != old.end())
      names.push_back(k);
  write_durable(meta(dir_, "commit"), joined(names));  // the commit point
  const int crash = fault_after();
  int moved = 0;
  for (const std::string& n : order) {
    fs::create_directories((fs::path(dir_) / n).parent_path(), ec);
    fs::rename(meta(dir_, "staging") + "/" + n, dir_ + "/" + n, ec);
    if (ec) throw std::runtime_error("cannot move " + n + " into " + dir_ + ": " + ec.message());
    if (++moved == crash) ::_exit(137);
  }
  const std::set<std::string> now(names.begin(), names.end());
  for (const std::string& n : old)
    if (!now.count(n)) fs::remove(dir_ + "/" + n, ec);
  write_durable(meta(dir_, "files"), joined(names));
  fs::remove(meta(dir_, "commit"), ec);
  fs::remove_all(meta(dir_, "staging"), ec);
  staged_.clear();
}

void Unit::adopt(const std::vector<std::string>& names) {
  std::vector<std::string> all = files();
  for (const std::string& n : names)
    if (std::find(all.begin(), all.end(), n) == all.end()) all.push_back(n);
  write_durable(meta(dir_, "files"), joined(all));
}

void Unit::adopt_figures(const std::vector<std::string>& pngs) {
  std::vector<std::string> names;
  for (const std::string& p : pngs) {
    const std::string rel = fs::path(p).lexically_relative(dir_).string();
    names.push_back(rel);
    if (rel.size() > 4 && rel.compare(rel.size() - 4, 4, ".png") == 0)
      names.push_back(rel.substr(0, rel.size() - 4) + ".gp");
  }
  adopt(names);
}

std::vector<std::string> Unit::files() const { return read_lines(meta(dir_, "files")); }

}  // namespace armtune::cli
