// TimeseriesStream (timeseries_stream.hpp): one formatting thread, fed the count of finished rows.
#include "armtune/toolkit/timeseries_stream.hpp"

#include <algorithm>

#include "armtune/toolkit/run_record.hpp"

namespace armtune {

TimeseriesStream::TimeseriesStream() : TimeseriesStream(Writer()) {}

TimeseriesStream::TimeseriesStream(Writer write) : write_(std::move(write)), worker_([this] { work(); }) {}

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

void TimeseriesStream::flush() {
  if (!write_ || text_.empty()) return;
  write_(text_);
  text_.clear();
}

void TimeseriesStream::offer(const Trace& trace, Eigen::Index rows, bool last) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!trace_) {
    text_ = timeseries_csv_header(trace);
    // about 6 columns per joint of up to 14 characters: every row kept, or a stretch written on
    // (a windowed trace holds a few stretches)
    const std::size_t rows = trace.t.size(), stretch = trace.window > 0 ? rows / 4 : rows / 50;
    const std::size_t kept = write_ ? std::max<std::size_t>(1, stretch) : rows;
    text_.reserve(text_.size() + kept * static_cast<std::size_t>(trace.q.cols()) * 6 * 14);
  }
  trace_ = &trace;
  const Eigen::Index before = ready_;
  ready_ = rows;
  changed_.notify_all();
  // last: the trace may move when this returns. A windowed trace (RunOptions::stream_only): the
  // run writes its next stretch over the oldest rows, so the stretch offered before must be done.
  const Eigen::Index need = last ? ready_ : (trace.window > 0 ? before : 0);
  if (need > done_) changed_.wait(lock, [&] { return done_ >= need || failed_; });
}

void TimeseriesStream::work() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return stop_ || (!failed_ && ready_ > done_); });
    if (stop_) return;
    const Trace* trace = trace_;
    const Eigen::Index from = done_, to = ready_;
    lock.unlock();
    // rows [from, to) are final and the kernel writes only later rows; text_ and the writer are
    // this thread's until it reports them done
    std::exception_ptr error;
    try {
      append_timeseries_rows(*trace, from, to, text_);
      flush();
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

void TimeseriesStream::finish(const Trace& final_trace) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
  if (error_) std::rethrow_exception(error_);
  if (!trace_) text_ = timeseries_csv(final_trace);
  flush();
}

std::string TimeseriesStream::take(const Trace& final_trace) {
  finish(final_trace);
  return std::move(text_);
}

}  // namespace armtune
