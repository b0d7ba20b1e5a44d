// timeseries.csv formatted while the run goes on (docs/lanes.md "One run", simulate): a second
// thread turns the rows a recorded run has finished into text — and, given a writer, hands each
// stretch on at once (simulate writes it to its staged file) — so that the file costs the run
// almost no time. The text is exactly timeseries_csv(the run's final trace) — or, with
// RunOptions::stream_only (the run keeps a window of rows, not all of them), what that text would
// have been had the run kept every row.
//
//   TimeseriesStream stream([&](const std::string& text) { file.write(text.data(), text.size()); });
//   RunOptions ro;  ro.record = true;  ro.rows = stream.sink();  ro.stream_only = true;
//   RunResult r = loop.run(spec, ro);
//   stream.finish(r.trace);   // the file now holds the run's rows
#pragma once

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "armtune/toolkit/closed_loop.hpp"

namespace armtune {

class TimeseriesStream {
 public:
  using Writer = std::function<void(const std::string& text)>;
  // Keeps the text (take()).
  TimeseriesStream();
  // Hands each formatted stretch to `write`, in order, on the formatting thread.
  explicit TimeseriesStream(Writer write);
  ~TimeseriesStream();
  TimeseriesStream(const TimeseriesStream&) = delete;
  TimeseriesStream& operator=(const TimeseriesStream&) = delete;

  // RunOptions::rows for the run: hands the finished rows to the formatting thread; with
  // last = true it waits until they are formatted (the trace may move after that call), and for
  // a windowed trace until the rows offered in the call before are (they may then be overwritten).
  std::function<void(const Trace&, Eigen::Index, bool)> sink();

  // After the run, with its final trace: stops the thread and completes the text — the streamed
  // rows, or timeseries_csv(final_trace) when the run never called the sink (not recorded).
  // Rethrows what the thread threw (a writer's error). Call once; take() calls it.
  void finish(const Trace& final_trace);
  // finish() and the whole text (the constructor without a writer).
  std::string take(const Trace& final_trace);

 private:
  void offer(const Trace& trace, Eigen::Index rows, bool last);
  void work();
  void flush();  // hands text_ to the writer (formatting thread, or after it ended)

  Writer write_;
  std::mutex mutex_;
  std::condition_variable changed_;
  const Trace* trace_ = nullptr;
  Eigen::Index ready_ = 0, done_ = 0;  // rows final / rows formatted
  bool stop_ = false, failed_ = false;
  std::exception_ptr error_;
  std::string text_;
  std::thread worker_;
};

}  // namespace armtune
