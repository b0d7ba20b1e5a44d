// Opening an output folder (output_folder.hpp): the checks before any work, the lock, and the
// marker that binds the folder to one command and one run.
#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "armtune/config/error.hpp"
#include "folder_files.hpp"
#include "output_folder.hpp"

namespace armtune::cli {

namespace fs = std::filesystem;
using namespace detail;

namespace {

// Refuses a path that cannot hold results, with the reason (exit 2 before any work).
void check_writable(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw ConfigError("--out " + dir + ": is a file, not a folder");
  fs::create_directories(fs::path(dir) / kMeta, ec);
  if (ec) throw ConfigError("--out " + dir + ": cannot create the folder: " + ec.message());
  const std::string probe = meta(dir, "probe.tmp." + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw ConfigError("--out " + dir + ": cannot write into the folder: " + std::strerror(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

std::string short_json(const nlohmann::json& j) {
  std::string s = j.dump();
  return s.size() > 40 ? s.substr(0, 37) + "..." : s;
}

// " (config.scenario.horizon: 0.5 -> 1, ...)": up to five settings that differ, or "".
std::string settings_diff(const nlohmann::json& before, const nlohmann::json& now) {
  if (!before.is_object() || !now.is_object()) return "";
  std::string diffs;
  int shown = 0;
  for (const nlohmann::json& op : nlohmann::json::diff(before, now)) {
    if (shown == 5) {
      diffs += ", ...";
      break;
    }
    const std::string p = op.value("path", std::string());
    const nlohmann::json::json_pointer ptr(p);
    const std::string was = before.contains(ptr) ? short_json(before.at(ptr)) : "(absent)";
    const std::string is =
        op.value("op", std::string()) == "remove" ? "(absent)" : short_json(op.value("value", nlohmann::json()));
    std::string dotted = p.empty() ? p : p.substr(1);
    for (char& c : dotted)
      if (c == '/') c = '.';
    diffs += (shown ? ", " : "") + dotted + ": " + was + " -> " + is;
    ++shown;
  }
  return diffs.empty() ? "" : " (" + diffs + ")";
}

// The folder's marker: .armtune/folder.json, or the study.json of a folder written before
// output units (the same command and fingerprint fields); null when there is none.
nlohmann::json read_marker(const std::string& dir, std::string& path) {
  std::error_code ec;
  for (const std::string& p : {meta(dir, "folder.json"), dir + "/study.json"}) {
    if (!fs::is_regular_file(p, ec)) continue;
    path = p;
    try {
      return nlohmann::json::parse(read_all(p));
    } catch (const nlohmann::json::exception&) {
      throw ConfigError(p + ": not a valid marker; use --force to replace the folder's results");
    }
  }
  return nullptr;
}

// Throws ConfigError unless the marker is absent or names this claim.
void check_marker(const std::string& dir, const nlohmann::json& old, const std::string& path,
                  const FolderClaim& claim) {
  const std::string cmd = old.value("command", std::string()), fp = old.value("fingerprint", std::string());
  if (cmd != claim.command)
    throw ConfigError("--out " + dir + ": holds the results of `armtune " + cmd + "`, not of `armtune " +
                      claim.command + "`; use another --out, or --force to replace them");
  if (fp != claim.fingerprint)
    throw ConfigError("--out " + dir + ": holds the results of another `armtune " + cmd + "` run (fingerprint " + fp +
                      ", this run " + claim.fingerprint + ")" +
                      settings_diff(old.value("settings", nlohmann::json()), claim.settings) +
                      "; use another --out, or --force to replace them (marker " + path + ")");
}

// What --force removes of another run at once in a job list's folder: the folder's own result
// files (its manifest) and every job folder (a folder under dir with its own .armtune/).
void remove_previous_results(const std::string& dir) {
  std::error_code ec;
  for (const std::string& n : read_lines(meta(dir, "files"))) fs::remove(fs::path(dir) / n, ec);
  fs::remove(meta(dir, "files"), ec);
  fs::remove(fs::path(dir) / "study.json", ec);
  std::vector<fs::path> units;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    if (!it->is_directory(ec) || it->path().filename() == kMeta) {
      if (it->path().filename() == kMeta) it.disable_recursion_pending();
      continue;
    }
    if (fs::exists(it->path() / kMeta, ec)) {
      units.push_back(it->path());
      it.disable_recursion_pending();
    }
  }
  for (const fs::path& u : units) {
    fs::remove_all(u, ec);
    for (fs::path p = u.parent_path(); p != fs::path(dir) && fs::is_empty(p, ec); p = p.parent_path())
      fs::remove(p, ec);
  }
}

}  // namespace

OutputFolder OutputFolder::open(const std::string& dir, const FolderClaim& claim, FolderAccess access, bool force) {
  std::error_code ec;
  const bool existed = fs::exists(dir, ec);
  check_writable(dir);
  try {
    const FolderLock claiming = FolderLock::wait(meta(dir, "claim.lock"));
    bool alone = false;
    std::optional<FolderLock> lock = FolderLock::take(dir, access, claim.command, /*or_nullopt=*/false, &alone);
    OutputFolder f(dir, access, std::move(*lock));
    f.created_ = !existed;
    std::string marker_path;
    const nlohmann::json old = read_marker(dir, marker_path);
    const bool matches = old.is_object() && old.value("command", std::string()) == claim.command &&
                         old.value("fingerprint", std::string()) == claim.fingerprint;
    if (!old.is_null() && !matches) {
      if (force && !alone)
        throw ConfigError("--out " + dir + ": holds the results of another `armtune " +
                          old.value("command", std::string()) +
                          "` run that other processes (shards) still use; --force can replace them once they end");
      if (!force) check_marker(dir, old, marker_path, claim);  // throws
      if (claim.jobs) remove_previous_results(dir);
    }
    // A legacy folder (results without a marker) is claimed as it is: its files are not in a
    // manifest, so none is removed.
    if (!matches || marker_path != meta(dir, "folder.json")) {
      nlohmann::json j = {{"command", claim.command}, {"fingerprint", claim.fingerprint}};
      if (!claim.settings.is_null()) j["settings"] = claim.settings;
      try {
        write_durable(meta(dir, "folder.json"), j.dump(2) + "\n");
      } catch (const std::runtime_error& e) {
        throw ConfigError(std::string("--out ") + dir + ": " + e.what());
      }
    }
    if (access == FolderAccess::shared && alone) f.lock_.share();
    if (access == FolderAccess::exclusive) f.unit_.emplace(dir);
    return f;
  } catch (...) {
    if (!existed) fs::remove_all(dir, ec);
    throw;
  }
}

OutputFolder::~OutputFolder() {
  if (!created_ || dir_.empty()) return;
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir_, ec))
    if (e.path().filename() != kMeta) return;  // a result (or a job folder) is there: keep it
  fs::remove_all(dir_, ec);
}

Unit& OutputFolder::unit() {
  if (!unit_) {
    unit_lock_.emplace(FolderLock::wait(meta(dir_, "unit.lock")));
    unit_.emplace(dir_);
  }
  return *unit_;
}

std::optional<OutputFolder::Job> OutputFolder::try_job(const std::string& job_dir) const {
  std::optional<FolderLock> l = FolderLock::take(job_dir, FolderAccess::exclusive, "job", /*or_nullopt=*/true);
  if (!l) return std::nullopt;
  return Job{std::move(*l), Unit(job_dir)};
}

}  // namespace armtune::cli
