// TimeseriesStream (timeseries_stream.hpp): one formatting thread, fed the count of finished rows.
#include "armtune/toolkit/timeseries_stream.hpp"

#include "armtune/toolkit/run_record.hpp"

namespace armtune {

TimeseriesStream::TimeseriesStream() : worker_([this] { work(); }) {}

TimeseriesStream::~TimeseriesStream() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

std::function<void(const Trace&, Eigen::Index, bool)> TimeseriesStream::sink() {
  return [this](const Trace& trace, Eigen::Index rows, bool last) { offer(trace, rows, last); };
}

void TimeseriesStream::offer(const Trace& trace, Eigen::Index rows, bool last) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!trace_) {
    text_ = timeseries_csv_header(trace);
    // the rows of a whole run: about 6 columns per joint of up to 14 characters
    text_.reserve(text_.size() +
                  static_cast<std::size_t>(trace.t.size()) * static_cast<std::size_t>(trace.q.cols()) * 6 * 14);
  }
  trace_ = &trace;
  ready_ = rows;
  changed_.notify_all();
  if (last) changed_.wait(lock, [&] { return done_ >= ready_ || failed_; });
}

void TimeseriesStream::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || (!failed_ && ready_ > done_); });
    if (stop_) return;
    const Trace* trace = trace_;
    const Eigen::Index from = done_, to = ready_;
    lock.unlock();
    // rows [from, to) are final and the kernel writes only later rows; text_ is this thread's
    // until it reports them done
    std::exception_ptr error;
    try {
      append_timeseries_rows(*trace, from, to, text_);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error) {
      error_ = error;
      failed_ = true;
    } else {
      done_ = to;
    }
    changed_.notify_all();
  }
}

std::string TimeseriesStream::take(const Trace& final_trace) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  worker_.join();
  if (error_) std::rethrow_exception(error_);
  if (!trace_) return timeseries_csv(final_trace);
  return std::move(text_);
}

}  // namespace armtune
