#include "job_list.hpp"

#include <chrono>
#include <cstdio>

#include "armtune/config/config.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "study_common.hpp"
#include "tune_signals.hpp"
#ifdef ARMTUNE_WITH_MPI
#include "mpi/job_list_mpi.hpp"
#endif

namespace armtune::cli {

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Runs `pending` in this process; returns the jobs another process held.
std::vector<std::size_t> run_here(const JobList& jobs, const OutputFolder& out, const std::vector<std::size_t>& pending,
                                  JobProgress& progress) {
  std::vector<std::size_t> held;
  for (std::size_t k : pending) {
    if (const int sig = InterruptGuard::signal(); sig != 0)  // the last job ended after the signal
      throw JobInterrupted(sig, "before " + jobs.label(k));
    std::optional<OutputFolder::Job> job = out.try_job(jobs.dir(k));
    if (!job) {
      held.push_back(k);
      continue;
    }
    if (jobs.finished(k)) continue;  // finished by another process since we listed it (or rolled forward)
    progress.started(k);
    const JobResult r = jobs.run(k);
    commit_job(job->unit, r);
    progress.ended(k, r.summary);
  }
  return held;
}

}  // namespace

void add_distribution_options(CLI::App* sub, Distribution& d) {
  sub->add_flag("--mpi", d.mpi,
                "Spread the jobs over MPI ranks (mpirun -np P armtune ... --mpi): rank 0 hands them out "
                "and writes every file");
  sub->add_option("--shard", d.shard_text,
                  "Run only slice k of N of the jobs (k in 1..N; job j goes to slice j mod N + 1) into the same "
                  "--out, e.g. one Slurm array task each; a plain re-run then writes the summary")
      ->type_name("K/N")
      ->each([&d](const std::string&) { d.shard_given = true; });
}

void validate(Distribution& d) {
  if (d.shard_given) {
    const std::string& s = d.shard_text;
    const std::size_t slash = s.find('/');
    std::size_t k = 0, n = 0, used_k = 0, used_n = 0;
    bool ok = slash != std::string::npos && slash > 0 && slash + 1 < s.size() && s[0] != '-' && s[slash + 1] != '-';
    if (ok) {
      try {
        k = std::stoul(s.substr(0, slash), &used_k);
        n = std::stoul(s.substr(slash + 1), &used_n);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    ok = ok && used_k == slash && used_n == s.size() - slash - 1 && n >= 1 && n <= 100000 && k >= 1 && k <= n;
    if (!ok) throw ConfigError("--shard = " + s + ": must be K/N with 1 <= K <= N <= 100000 (e.g. 2/8)");
    d.shard = k;
    d.shards = n;
  }
  if (d.mpi && d.shard_given)
    throw ConfigError("--shard = " + d.shard_text +
                      ": cannot be combined with --mpi (rank 0 already spreads the jobs)");
#ifndef ARMTUNE_WITH_MPI
  if (d.mpi)
    throw ConfigError(
        "--mpi: this armtune was built without MPI (install libopenmpi-dev and configure with -DARMTUNE_MPI=ON), "
        "or use --shard k/N");
#endif
}

OutputFolder open_job_folder(const JobFolder& folder, FolderAccess access) {
  FolderClaim claim{folder.command, settings_fingerprint(folder.settings), folder.settings, /*jobs=*/true};
  return OutputFolder::open(folder.dir, claim, access, folder.force);
}

std::vector<std::size_t> unfinished_jobs(const JobList& jobs, std::size_t shard, std::size_t shards,
                                         std::size_t& finished) {
  std::vector<std::size_t> pending;
  finished = 0;
  for (std::size_t k = 0; k < jobs.size(); ++k) {
    if (shards > 0 && k % shards != shard - 1) continue;
    if (jobs.finished(k))
      ++finished;
    else
      pending.push_back(k);
  }
  return pending;
}

void commit_job(Unit& unit, const JobResult& result) {
  if (result.files.empty()) throw std::logic_error("a job without files cannot be committed");
  for (const JobFile& f : result.files) unit.stage(f.name, f.content);
  unit.commit({}, result.files.back().name);
}

std::string unfinished_labels(const JobList& jobs, const std::vector<std::size_t>& which) {
  std::string s;
  for (std::size_t k : which) s += (s.empty() ? "" : ", ") + jobs.label(k);
  return s;
}

JobProgress::JobProgress(const JobList& jobs, std::string command, std::size_t finished, std::size_t to_do)
    : jobs_(jobs), command_(std::move(command)), finished_(finished), to_do_(to_do), start_(now_seconds()) {}

void JobProgress::started(std::size_t k, const std::string& where) {
  ++started_;
  std::fprintf(stderr, "%s: %s%s (%zu of %zu to do)%s\n", command_.c_str(), jobs_.label(k).c_str(),
               jobs_.start_note(k).c_str(), started_, to_do_, where.c_str());
}

void JobProgress::ended(std::size_t k, const std::string& summary) {
  ++ended_;
  const double el = now_seconds() - start_;
  const double left = el / static_cast<double>(ended_) * static_cast<double>(to_do_ - ended_);
  std::fprintf(stderr, "%s: %s: %s; %zu/%zu %s done, %.0f s elapsed, ~%.0f s left\n", command_.c_str(),
               jobs_.label(k).c_str(), summary.c_str(), finished_ + ended_, finished_ + to_do_, jobs_.noun(), el, left);
}

JobListOutcome run_job_list(const JobList& jobs, const JobFolder& folder, const Distribution& d) {
#ifdef ARMTUNE_WITH_MPI
  if (d.mpi) return run_job_list_mpi(jobs, folder);
#endif
  OutputFolder out = open_job_folder(folder, d.shards > 0 ? FolderAccess::shared : FolderAccess::exclusive);
  if (!folder.header.empty()) std::fprintf(stderr, "%s\n", folder.header.c_str());
  std::size_t finished = 0;
  const std::vector<std::size_t> pending = unfinished_jobs(jobs, d.shard, d.shards, finished);
  const std::string slice = d.shards ? " of shard " + d.shard_text : "";
  if (finished > 0)
    std::fprintf(stderr, "%s: skipping %zu finished %s%s (of %zu); %zu to do\n", folder.command.c_str(), finished,
                 jobs.noun(), slice.c_str(), finished + pending.size(), pending.size());
  JobProgress progress(jobs, folder.command, finished, pending.size());
  std::vector<std::size_t> held;
  {
    std::optional<InterruptGuard> guard;
    if (jobs.interruptible()) guard.emplace();
    try {
      held = run_here(jobs, out, pending, progress);
    } catch (const JobInterrupted& e) {
      std::size_t done = 0;
      const std::size_t left = unfinished_jobs(jobs, 0, 0, done).size();
      std::fprintf(stderr,
                   "%s: interrupted by %s %s; %zu of %zu %s finished; run the same command again to continue "
                   "(no summary yet)\n",
                   folder.command.c_str(), signal_name(e.signal), e.where.c_str(), done, done + left, jobs.noun());
      return {128 + e.signal, std::nullopt};
    }
  }
  if (!held.empty())
    std::fprintf(stderr, "%s: %zu %s held by another process, left to it: %s\n", folder.command.c_str(), held.size(),
                 jobs.noun(), unfinished_labels(jobs, held).c_str());
  std::size_t all_finished = 0;
  const std::vector<std::size_t> missing = unfinished_jobs(jobs, 0, 0, all_finished);
  if (missing.empty()) return {std::nullopt, std::move(out)};
  if (d.shards > 0 && held.empty()) {
    std::fprintf(stderr,
                 "%s: shard %s done; %zu %s of other shards still missing, so no summary yet (re-run without "
                 "--shard once they are finished: it only summarises)\n",
                 folder.command.c_str(), d.shard_text.c_str(), missing.size(), jobs.noun());
    return {0, std::nullopt};
  }
  std::fprintf(stderr, "%s: not summarised: %zu %s not finished (%s); re-run the same command to complete them\n",
               folder.command.c_str(), missing.size(), jobs.noun(), unfinished_labels(jobs, missing).c_str());
  return {1, std::nullopt};
}

}  // namespace armtune::cli
