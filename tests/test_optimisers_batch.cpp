// BatchEvaluator (method.md §7.6): results by point index whatever the thread
// count, worker indices within range, a persistent pool, and exceptions reaching the caller.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "armtune/optimisers/batch_evaluator.hpp"

namespace armtune {
namespace {

// Cost = 3 x0 − x1², known per point.
class Probe : public Objective {
 public:
  // workers: max_workers(); wait_for: hold calls until this many distinct workers were seen
  // (0 = never hold); points with x0 > fail_above throw.
  Probe(std::size_t workers, std::size_t wait_for, double fail_above = 2.0)
      : workers_(workers), wait_for_(wait_for), fail_above_(fail_above) {}
  std::size_t dimension() const override { return 2; }
  std::size_t max_workers() const override { return workers_; }
  Evaluation evaluate(const double* x, double bound, std::size_t worker) const override {
    if (worker >= workers_) bad_worker_ = true;
    {
      // Until every worker has shown up, hold each call: the others must then take the next
      // points, so all workers take part whatever the scheduling (a pool that never starts
      // its threads times out here and fails the checks below).
      std::unique_lock<std::mutex> lock(mutex_);
      thread_ids_.insert(std::this_thread::get_id());
      worker_ids_.insert(worker);
      all_seen_.notify_all();
      if (!started_) {  // one deadline for the whole probe, so a broken pool fails in 5 s
        started_ = true;
        deadline_ = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      }
      all_seen_.wait_until(lock, deadline_, [&] { return worker_ids_.size() >= wait_for_; });
    }
    if (x[0] > fail_above_) throw std::out_of_range("probe failure");
    return {3.0 * x[0] - x[1] * x[1] + bound * 0.0, false};
  }
  std::set<std::thread::id> thread_ids() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return thread_ids_;
  }
  std::set<std::size_t> worker_ids() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return worker_ids_;
  }
  bool bad_worker() const { return bad_worker_; }

 private:
  std::size_t workers_;
  std::size_t wait_for_;
  double fail_above_;
  mutable std::mutex mutex_;
  mutable std::condition_variable all_seen_;
  mutable bool started_ = false;
  mutable std::chrono::steady_clock::time_point deadline_;
  mutable std::set<std::thread::id> thread_ids_;
  mutable std::set<std::size_t> worker_ids_;
  mutable std::atomic<bool> bad_worker_{false};
};

std::vector<double> points(std::size_t n) {
  std::vector<double> p(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    p[2 * i] = static_cast<double>(i) / static_cast<double>(n);
    p[2 * i + 1] = 1.0 - static_cast<double>(i) / static_cast<double>(n);
  }
  return p;
}

TEST(BatchEvaluator, ResultsByIndexAtAnyThreadCount) {
  const std::size_t n = 37;
  const std::vector<double> p = points(n);
  const std::vector<double> bounds(n, 1.0);
  for (std::size_t threads : {1, 2, 3, 4}) {
    Probe probe(4, threads);
    BatchEvaluator pool(probe, threads);
    EXPECT_EQ(pool.threads(), threads);
    std::vector<Evaluation> out(n);
    for (int batch = 0; batch < 5; ++batch) {
      pool.evaluate(p.data(), bounds.data(), n, out.data());
      for (std::size_t i = 0; i < n; ++i) {
        EXPECT_EQ(out[i].value, 3.0 * p[2 * i] - p[2 * i + 1] * p[2 * i + 1]) << i;
      }
    }
    EXPECT_FALSE(probe.bad_worker());
    EXPECT_EQ(probe.worker_ids().size(), threads);
    // Persistent pool: over 5 batches no more distinct threads than workers.
    EXPECT_EQ(probe.thread_ids().size(), threads);
  }
}

TEST(BatchEvaluator, ThreadCountIsClampedToTheObjective) {
  Probe two(2, 0);
  EXPECT_EQ(BatchEvaluator(two, 8).threads(), 2u);
  Probe one(1, 0);
  EXPECT_EQ(BatchEvaluator(one, 0).threads(), 1u);
  Probe many(1000, 0);
  const std::size_t hw = std::max(1u, std::thread::hardware_concurrency());
  EXPECT_EQ(BatchEvaluator(many, 0).threads(), hw);
}

TEST(BatchEvaluator, ExceptionReachesTheCallerAndThePoolSurvives) {
  const std::size_t n = 20;
  const std::vector<double> p = points(n);
  const std::vector<double> bounds(n, 0.0);
  Probe probe(3, 0, 0.5);  // points 10..19 fail
  BatchEvaluator pool(probe, 3);
  std::vector<Evaluation> out(n);
  EXPECT_THROW(pool.evaluate(p.data(), bounds.data(), n, out.data()), std::out_of_range);
  // The same pool still works for a batch that does not fail.
  pool.evaluate(p.data(), bounds.data(), 10, out.data());
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(out[i].value, 3.0 * p[2 * i] - p[2 * i + 1] * p[2 * i + 1]);
  }
  pool.evaluate(p.data(), bounds.data(), 0, out.data());  // empty batch is a no-op
}

}  // namespace
}  // namespace armtune
