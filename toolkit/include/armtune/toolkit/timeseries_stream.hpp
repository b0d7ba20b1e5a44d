// timeseries.csv formatted while the run goes on (docs/cli.md, simulate): a second thread turns
// the rows a recorded run has finished into text, so that writing the file costs the run almost
// no time. The text is exactly timeseries_csv(the run's trace).
//
//   TimeseriesStream stream;
//   RunOptions ro;  ro.record = true;  ro.rows = stream.sink();
//   RunResult r = loop.run(spec, ro);
//   std::string csv = stream.take(r.trace);   // timeseries_csv(r.trace)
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
  TimeseriesStream();
  ~TimeseriesStream();
  TimeseriesStream(const TimeseriesStream&) = delete;
  TimeseriesStream& operator=(const TimeseriesStream&) = delete;

  // RunOptions::rows for the run: hands the finished rows to the formatting thread; with
  // last = true it waits until they are formatted (the trace may move after that call).
  std::function<void(const Trace&, Eigen::Index, bool)> sink();

  // The whole text for `final_trace` (the run's trace after it returned): the streamed rows, or —
  // when the run never called the sink (it was not recorded) — timeseries_csv(final_trace).
  // Rethrows what the formatting thread threw. Call once.
  std::string take(const Trace& final_trace);

 private:
  void offer(const Trace& trace, Eigen::Index rows, bool last);
  void work();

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
