// The parallel runner (toolkit/parallel.hpp): results by index at any worker count, worker
// indices in range, the lowest failing index rethrown after every worker stopped, one place that
// turns "0 = every core" into a count with a cap, and a thread that cannot be started giving a
// clean std::system_error instead of the deadlock the old pool had (NOTES.md) — both through
// the thread-start hook and for real, under a process limit in a forked child.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

#include "armtune/toolkit/parallel.hpp"

namespace armtune {
namespace {

TEST(Parallel, ResolveThreadsIsTheOnePlaceForEveryCore) {
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  EXPECT_EQ(resolve_threads(0), std::min(hw, kMaxThreads));
  EXPECT_EQ(resolve_threads(3), 3u);
  EXPECT_EQ(resolve_threads(3, 2), 2u);  // at most the limit (jobs, max workers)
  EXPECT_EQ(resolve_threads(0, 1), 1u);
  EXPECT_EQ(resolve_threads(5, 0), 1u);  // a limit of 0 counts as 1
  EXPECT_EQ(resolve_threads(kMaxThreads), kMaxThreads);
  EXPECT_THROW(resolve_threads(kMaxThreads + 1), std::invalid_argument);
  EXPECT_THROW(ParallelRunner(0), std::invalid_argument);
  EXPECT_THROW(ParallelRunner(kMaxThreads + 1), std::invalid_argument);
}

TEST(Parallel, ResultsByIndexAtAnyWorkerCount) {
  const std::size_t n = 101;
  std::vector<double> reference(n);
  for (std::size_t i = 0; i < n; ++i) reference[i] = 0.5 * static_cast<double>(i * i) - 3.0;
  for (std::size_t workers : {1, 2, 3, 8}) {
    ParallelRunner runner(workers);
    EXPECT_EQ(runner.workers(), workers);
    std::vector<std::set<std::thread::id>> ids(workers);
    std::vector<std::size_t> per_worker(workers, 0);
    for (int repeat = 0; repeat < 4; ++repeat) {
      std::vector<double> out(n, 0.0);
      std::atomic<bool> bad_worker{false};
      runner.run(n, [&](std::size_t i, std::size_t w) {
        if (w >= workers) {
          bad_worker = true;
          return;
        }
        ids[w].insert(std::this_thread::get_id());  // slot w: touched by worker w only
        ++per_worker[w];
        out[i] = 0.5 * static_cast<double>(i * i) - 3.0;
      });
      EXPECT_FALSE(bad_worker);
      EXPECT_EQ(out, reference) << workers << " workers";
    }
    std::size_t total = 0;
    for (std::size_t w = 0; w < workers; ++w) {
      EXPECT_LE(ids[w].size(), 1u) << "worker " << w << " ran on several threads: the pool is not persistent";
      total += per_worker[w];
    }
    EXPECT_EQ(total, 4 * n);
    // The caller is worker 0 (it may get no index when the pool threads take them all).
    EXPECT_TRUE(ids[0].empty() || ids[0].count(std::this_thread::get_id()) == 1u);
    if (workers == 1) EXPECT_EQ(per_worker[0], 4 * n);
    runner.run(0, [](std::size_t, std::size_t) { ADD_FAILURE() << "a job of an empty run"; });
  }
}

TEST(Parallel, LowestFailingIndexIsRethrownAndTheRunnerSurvives) {
  for (std::size_t workers : {1, 3}) {
    ParallelRunner runner(workers);
    std::atomic<std::size_t> started{0};
    try {
      runner.run(40, [&](std::size_t i, std::size_t) {
        ++started;
        if (i == 7 || i == 9 || i == 30) throw std::out_of_range(std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::out_of_range& e) {
      // 7 is the lowest failing index any schedule reaches (indices are handed out in order).
      EXPECT_STREQ(e.what(), "7");
    }
    EXPECT_LT(started.load(), 40u) << "indices after a failure were still started";
    std::vector<int> out(10, 0);
    runner.run(10, [&](std::size_t i, std::size_t) { out[i] = static_cast<int>(i); });
    for (int i = 0; i < 10; ++i) EXPECT_EQ(out[static_cast<std::size_t>(i)], i);
  }
}

TEST(Parallel, AThreadThatCannotStartIsACleanError) {
  // The hook refuses the third thread: the two running ones must be stopped and joined.
  int started = 0;
  auto refuse_third = [&](std::function<void()> body) {
    if (++started == 3) throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
    return std::thread(std::move(body));
  };
  try {
    ParallelRunner runner(6, refuse_third);
    FAIL() << "no exception";
  } catch (const std::system_error& e) {
    EXPECT_EQ(e.code(), std::make_error_code(std::errc::resource_unavailable_try_again));
    EXPECT_NE(std::string(e.what()).find("cannot start worker thread 3 of 5"), std::string::npos) << e.what();
  }
  EXPECT_EQ(started, 3);
}

// In a forked child limited to its own process (RLIMIT_NPROC counts threads per user; root is
// exempt, so the child first becomes `nobody`), asking for 8 workers must throw, not hang.
TEST(Parallel, ProcessLimitGivesSystemErrorNotADeadlock) {
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    alarm(20);  // a deadlock kills the child with SIGALRM
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(3);
    const rlimit one{1, 1};
    if (setrlimit(RLIMIT_NPROC, &one) != 0) _exit(4);
    try {
      ParallelRunner runner(8);
      _exit(5);  // every thread started: the limit did not bite
    } catch (const std::system_error&) {
      _exit(0);
    } catch (...) {
      _exit(6);
    }
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  if (WIFEXITED(status) && (WEXITSTATUS(status) == 3 || WEXITSTATUS(status) == 5))
    GTEST_SKIP() << "cannot limit threads here (exit " << WEXITSTATUS(status) << ")";
  ASSERT_TRUE(WIFEXITED(status)) << "child killed by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0)
                                 << " (SIGALRM = " << SIGALRM << ": the runner deadlocked)";
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
}  // namespace armtune
