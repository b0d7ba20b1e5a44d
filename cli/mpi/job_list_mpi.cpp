#include "job_list_mpi.hpp"

#include <dlfcn.h>
#include <signal.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../module_loader.hpp"
#include "../study_common.hpp"
#include "armtune/config/config.hpp"
#include "mpi_transport.hpp"

namespace armtune::cli {

namespace {

// Messages (all MPI_BYTE): worker -> 0: ready (empty), result (job, files, summary), failed (job,
// message); 0 -> worker: job (index), stop (empty).
enum Tag : int { kReady = 1, kResult = 2, kFailed = 3, kJob = 4, kStop = 5 };

// Time rank 0 sleeps between polls: a job takes seconds at least, and a busy MPI wait would take
// a core from the workers on a shared machine.
constexpr int kPollMs = 10;
// How often a rank that is done checks whether every other one is (finalize_quietly).
constexpr int kFinalizePollMs = 50;

void put_u64(std::string& b, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_str(std::string& b, const std::string& s) {
  put_u64(b, s.size());
  b += s;
}

// Reads a message back; throws std::runtime_error on a truncated one.
class Reader {
 public:
  explicit Reader(const std::string& b) : b_(b) {}
  std::uint64_t u64() {
    need(8);
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b_[at_ + i])) << (8 * i);
    at_ += 8;
    return v;
  }
  std::string str() {
    const std::uint64_t n = u64();
    need(n);
    std::string s = b_.substr(at_, n);
    at_ += n;
    return s;
  }

 private:
  void need(std::uint64_t n) const {
    if (at_ + n > b_.size()) throw std::runtime_error("--mpi: a truncated message between ranks");
  }
  const std::string& b_;
  std::size_t at_ = 0;
};

std::string encode_result(std::size_t k, const JobResult& r) {
  std::string b;
  put_u64(b, k);
  put_u64(b, r.files.size());
  for (const JobFile& f : r.files) {
    put_str(b, f.name);
    put_str(b, f.content);
  }
  put_str(b, r.summary);
  return b;
}

JobResult decode_result(const std::string& b, std::size_t& k) {
  Reader in(b);
  k = in.u64();
  JobResult r;
  const std::uint64_t n = in.u64();
  for (std::uint64_t i = 0; i < n; ++i) {
    JobFile f;
    f.name = in.str();
    f.content = in.str();
    r.files.push_back(std::move(f));
  }
  r.summary = in.str();
  return r;
}

// The MPI module (module_loader.hpp), opened on the first --mpi call. RTLD_GLOBAL: Open MPI's
// own components, which it opens in turn, look for its symbols there.
MpiTransport& mpi() {
  static MpiTransport* const transport = reinterpret_cast<MpiTransport* (*)()>(
      module_symbol("armtune_mpi.so", "armtune_mpi_transport", RTLD_NOW | RTLD_GLOBAL, "--mpi"))();
  return *transport;
}

void send(const std::string& b, int to, int tag) { mpi().send(b, to, tag); }

// ---- what rank 0 says when mpirun stops it (a worker died) -----------------------------------

char g_note[1 << 16];
volatile sig_atomic_t g_note_len = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_note_len > 0 && ::write(2, g_note, static_cast<std::size_t>(g_note_len)) < 0) {
    // Nothing more can be done in a signal handler.
  }
  ::_exit(128 + sig);
}

// Sets the text the handler prints (signals blocked meanwhile, so it never sees half a note).
void set_note(const std::string& text) {
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &old);
  const std::size_t n = std::min(text.size(), sizeof g_note);
  std::memcpy(g_note, text.data(), n);
  g_note_len = static_cast<sig_atomic_t>(n);
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

void install_stop_handler() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

// ---- rank 0 ----------------------------------------------------------------------------------------

struct Coordinator {
  const JobList& jobs;
  const JobFolder& folder;
  const OutputFolder& out;
  std::deque<std::size_t> queue;
  std::map<int, std::pair<std::size_t, OutputFolder::Job>> in_flight;  // by worker rank
  std::vector<std::size_t> failed, held;

  void update_note() {
    std::vector<std::size_t> missing;
    for (const auto& [rank, job] : in_flight) missing.push_back(job.first);
    missing.insert(missing.end(), queue.begin(), queue.end());
    set_note(folder.command + ": stopped (a rank died or mpirun was interrupted); " + std::to_string(missing.size()) +
             " " + jobs.noun() + " not finished: " + unfinished_labels(jobs, missing) +
             ". Every other job is complete on disk: run the same command again (with or without --mpi) to "
             "finish these.\n");
  }

  // Gives worker w its next job, or tells it to stop; returns false when it was told to stop.
  bool hand_out(int w, JobProgress& progress) {
    while (!queue.empty()) {
      const std::size_t k = queue.front();
      queue.pop_front();
      std::optional<OutputFolder::Job> lock = out.try_job(jobs.dir(k));
      if (!lock) {
        held.push_back(k);
        continue;
      }
      if (jobs.finished(k)) continue;
      std::string b;
      put_u64(b, k);
      in_flight.emplace(w, std::make_pair(k, std::move(*lock)));
      update_note();
      progress.started(k, " on rank " + std::to_string(w));
      send(b, w, kJob);
      return true;
    }
    send(std::string(), w, kStop);
    return false;
  }

  void run(int workers, JobProgress& progress) {
    int active = workers;
    while (active > 0) {
      std::string b;
      int w = 0;
      const int tag = mpi().receive(MpiTransport::kAnySource, kPollMs, b, w);
      if (tag == kResult) {
        std::size_t k = 0;
        const JobResult r = decode_result(b, k);
        const auto it = in_flight.find(w);
        if (it == in_flight.end() || it->second.first != k)
          throw std::runtime_error("--mpi: rank " + std::to_string(w) + " sent a job it was not given");
        commit_job(it->second.second.unit, r);
        in_flight.erase(it);  // releases the job's lock after its unit is committed
        progress.ended(k, r.summary);
      } else if (tag == kFailed) {
        Reader in(b);
        const std::size_t k = in.u64();
        std::fprintf(stderr, "%s: %s failed on rank %d: %s\n", folder.command.c_str(), jobs.label(k).c_str(), w,
                     in.str().c_str());
        failed.push_back(k);
        in_flight.erase(w);
      }
      update_note();
      if (!hand_out(w, progress)) --active;
    }
  }
};

// ---- the other ranks ---------------------------------------------------------------------------

void work(const JobList& jobs, int rank) {
  const char* hook = std::getenv("ARMTUNE_TEST_MPI_ABORT_RANK");
  const bool abort_after_first = hook && std::atoi(hook) == rank;
  send(std::string(), 0, kReady);
  for (;;) {
    std::string b;
    int from = 0;
    if (mpi().receive(0, /*poll_ms=*/0, b, from) == kStop) return;
    Reader in(b);
    const std::size_t k = in.u64();
    std::string reply;
    int tag = kResult;
    try {
      reply = encode_result(k, jobs.run(k));
    } catch (const std::exception& e) {
      tag = kFailed;
      reply.clear();
      put_u64(reply, k);
      put_str(reply, e.what());
    }
    if (abort_after_first) std::abort();
    send(reply, 0, tag);
  }
}

// Rank 0 opens the folder (shared: shards of the same run may work in it too) and lists the
// work; every rank compares its fingerprint and job count with rank 0's. Returns the error every
// rank stops on ("" when none) and fills `out` (rank 0) and `pending`.
std::string check_and_list(const JobList& jobs, const JobFolder& folder, int rank, int size,
                           std::optional<OutputFolder>& out, std::vector<std::size_t>& pending, std::size_t& finished) {
  const std::string mine = settings_fingerprint(folder.settings) + "/" + std::to_string(jobs.size());
  char word[64] = {0};
  std::snprintf(word, sizeof word, "%s", mine.c_str());
  std::vector<char> all(rank == 0 ? sizeof word * static_cast<std::size_t>(size) : 1);
  mpi().gather(word, sizeof word, all.data());
  std::string error;
  if (rank == 0) {
    for (int r = 1; r < size && error.empty(); ++r) {
      const std::string theirs(all.data() + sizeof word * static_cast<std::size_t>(r));
      if (theirs != mine)
        error = "--mpi: rank " + std::to_string(r) + " computed settings fingerprint/jobs " + theirs + ", rank 0 " +
                mine + ": every rank must read the same config files (same paths on every host) and options";
    }
    try {
      if (error.empty()) {
        out.emplace(open_job_folder(folder, FolderAccess::shared));
        pending = unfinished_jobs(jobs, 0, 0, finished);
      }
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  mpi().broadcast(error);
  return error;
}

// Rank 0's part once the folder is open: hands out `pending`; the exit code, or the folder.
JobListOutcome coordinate(const JobList& jobs, const JobFolder& folder, OutputFolder out, int size,
                          const std::vector<std::size_t>& pending, std::size_t finished) {
  if (!folder.header.empty()) std::fprintf(stderr, "%s\n", folder.header.c_str());
  if (finished > 0)
    std::fprintf(stderr, "%s: skipping %zu finished %s (of %zu); %zu to do on %d worker ranks\n",
                 folder.command.c_str(), finished, jobs.noun(), jobs.size(), pending.size(), size - 1);
  Coordinator c{jobs, folder, out, {pending.begin(), pending.end()}, {}, {}, {}};
  c.update_note();
  install_stop_handler();
  JobProgress progress(jobs, folder.command, finished, pending.size());
  try {
    c.run(size - 1, progress);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "armtune: error on rank 0: %s\n", e.what());
    mpi().abort(1);
  }
  mpi().finalize_quietly(kFinalizePollMs);
  std::size_t all_finished = 0;
  const std::vector<std::size_t> missing = unfinished_jobs(jobs, 0, 0, all_finished);
  if (missing.empty()) return {std::nullopt, std::move(out)};
  std::fprintf(stderr, "%s: not summarised: %zu %s not finished (%s); re-run the same command to complete them\n",
               folder.command.c_str(), missing.size(), jobs.noun(), unfinished_labels(jobs, missing).c_str());
  return {1, std::nullopt};
}

}  // namespace

JobListOutcome run_job_list_mpi(const JobList& jobs, const JobFolder& folder) {
  int rank = 0, size = 1;
  mpi().init(rank, size);
  if (size == 1) {  // nobody to hand jobs to: a plain run
    mpi().finalize();
    return run_job_list(jobs, folder, Distribution{});
  }
  std::optional<OutputFolder> out;
  std::vector<std::size_t> pending;
  std::size_t finished = 0;
  const std::string error = check_and_list(jobs, folder, rank, size, out, pending, finished);
  if (!error.empty()) {
    mpi().finalize();
    if (rank == 0) throw ConfigError(error);
    return {2, std::nullopt};
  }
  if (rank == 0) return coordinate(jobs, folder, std::move(*out), size, pending, finished);
  work(jobs, rank);
  mpi().finalize_quietly(kFinalizePollMs);
  return {0, std::nullopt};
}

}  // namespace armtune::cli
