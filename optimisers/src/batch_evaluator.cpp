#include "armtune/optimisers/batch_evaluator.hpp"

#include <algorithm>

namespace armtune {

BatchEvaluator::BatchEvaluator(const Objective& objective, std::size_t threads)
    : objective_(objective), dimension_(objective.dimension()) {
  if (threads == 0) threads = std::max<std::size_t>(1, std::thread::hardware_concurrency());
  threads_ = std::clamp<std::size_t>(threads, 1, std::max<std::size_t>(1, objective.max_workers()));
  pool_.reserve(threads_ - 1);
  for (std::size_t w = 1; w < threads_; ++w) pool_.emplace_back([this, w] { worker_loop(w); });
}

BatchEvaluator::~BatchEvaluator() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
  }
  start_cv_.notify_all();
  for (auto& t : pool_) t.join();
}

void BatchEvaluator::run_share(std::size_t worker) {
  for (;;) {
    std::size_t i;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (failed_ || next_ >= count_) return;
      i = next_++;
    }
    try {
      out_[i] = objective_.evaluate(points_ + i * dimension_, bounds_[i], worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      // Keep the lowest failing index so the reported error is as stable as scheduling allows.
      if (!failed_ || i < failed_index_) {
        failed_index_ = i;
        error_ = std::current_exception();
      }
      failed_ = true;
      return;
    }
  }
}

void BatchEvaluator::worker_loop(std::size_t worker) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return shutdown_ || generation_ != seen; });
      if (shutdown_) return;
      seen = generation_;
    }
    run_share(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_cv_.notify_one();
  }
}

void BatchEvaluator::evaluate(const double* points, const double* bounds, std::size_t count,
                              Evaluation* out) {
  if (count == 0) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    points_ = points;
    bounds_ = bounds;
    out_ = out;
    count_ = count;
    next_ = 0;
    failed_ = false;
    failed_index_ = 0;
    error_ = nullptr;
    busy_ = pool_.size();
    ++generation_;
  }
  start_cv_.notify_all();
  run_share(0);  // the caller is worker 0
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return busy_ == 0; });
    error = error_;
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace armtune
