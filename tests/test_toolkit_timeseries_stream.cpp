// TimeseriesStream (what `armtune simulate` writes timeseries.csv with): the text it formats on its
// own thread while a recorded run goes on must be byte for byte timeseries_csv of the run's final
// trace — on the scalar path and in the lane kernel, for a whole run and for one that diverges
// (its trace trimmed to the rows it reached), and without a sink call at all.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

#include "armtune/toolkit/laws.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "armtune/toolkit/timeseries_stream.hpp"
#include "lanes_support.hpp"

namespace armtune {
namespace {

using test::load_short;

using Rows = std::function<void(const Trace&, Eigen::Index, bool)>;

RunResult recorded(const Experiment& x, const ControllerSpec& spec, bool lanes, Rows rows, bool stream_only = false) {
  RunOptions ro;
  ro.record = true;
  ro.decimation = 3;
  ro.rows = std::move(rows);
  ro.stream_only = stream_only;
  if (lanes) {
    lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, spec);
    return batch.run_recorded(spec, ro);
  }
  ClosedLoop loop(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost);
  return loop.run(spec, ro);
}

// `check(spec, lanes, diverges)` on both paths, for a whole run (rbf-iitsmc) and one that
// diverges early (computed torque with a huge kp).
void on_both_paths_whole_and_diverged(const Experiment& x,
                                      const std::function<void(const ControllerSpec&, bool, bool)>& check) {
  ControllerSpec diverging = x.controllers.at(Law::computed_torque);
  std::get<ComputedTorqueParams>(diverging.params).kp *= 1e6;
  const ControllerSpec* const specs[] = {&x.controllers.at(Law::rbf_iitsmc), &diverging};
  for (bool lanes : {false, true})
    for (const ControllerSpec* spec : specs) {
      SCOPED_TRACE(std::string(lanes ? "lanes " : "scalar ") + law_to_string(spec->law()));
      check(*spec, lanes, spec == &diverging);
    }
}

TEST(TimeseriesStream, StreamsTheBytesOfTheFinalTrace) {
  const Experiment x = load_short("paper.toml", 0.4);
  on_both_paths_whole_and_diverged(x, [&](const ControllerSpec& spec, bool lanes, bool diverges) {
    TimeseriesStream stream;
    const RunResult r = recorded(x, spec, lanes, stream.sink());
    ASSERT_GT(r.trace.rows, 0);
    if (diverges) {
      EXPECT_TRUE(r.diverged()) << "the case must stop early";
    }
    EXPECT_EQ(stream.take(r.trace), timeseries_csv(r.trace));
  });
}

// With a writer (what simulate gives it: its staged file) each stretch is written while the run
// goes on. The run here waits at each of its 1 % marks until the writer has had the rows finished
// so far (at most 10 s: a stream that holds its text back fails the test, once), so the check does not depend on how
// the threads happen to be scheduled; the stretches arrive in order, and together are the text.
// A writer's error comes back from finish().
TEST(TimeseriesStream, AWriterGetsTheTextInStretches) {
  const Experiment x = load_short("paper.toml", 0.4);
  for (bool lanes : {false, true}) {
    SCOPED_TRACE(lanes ? "lanes" : "scalar");
    std::mutex m;
    std::condition_variable written;
    std::string got;
    int pieces = 0, stretches = 0;
    bool held_back = false;
    TimeseriesStream stream([&](const std::string& text) {
      const std::lock_guard<std::mutex> lock(m);
      got += text;
      ++pieces;
      written.notify_all();
    });
    const Rows sink = stream.sink();
    Eigen::Index offered = 0;
    const RunResult r =
        recorded(x, x.controllers.at(Law::rbf_iitsmc), lanes, [&](const Trace& trace, Eigen::Index rows, bool last) {
          sink(trace, rows, last);
          if (last || rows == offered || held_back) return;
          offered = rows;
          std::unique_lock<std::mutex> lock(m);
          held_back = !written.wait_for(lock, std::chrono::seconds(10), [&] { return pieces > stretches; });
          EXPECT_FALSE(held_back) << "rows " << rows << " were not written while the run went on";
          ++stretches;
        });
    stream.finish(r.trace);
    EXPECT_EQ(got, timeseries_csv(r.trace));
    EXPECT_GT(stretches, 10) << "the run must hand its rows on in stretches";
    EXPECT_GE(pieces, stretches);
  }
  TimeseriesStream failing([](const std::string&) { throw std::runtime_error("cannot write x: No space left"); });
  const RunResult r = recorded(x, x.controllers.at(Law::itsmc), true, failing.sink());
  EXPECT_THROW(failing.finish(r.trace), std::runtime_error);
}

// RunOptions::stream_only (what simulate runs): the run keeps a window of four stretches, not
// every row, and the text is still byte for byte what a run that kept them all gives. The writer
// here is slow (1 ms a stretch), so a stream that let the run write over rows it had not yet
// formatted would get other numbers. Without a sink the option is refused.
TEST(TimeseriesStream, AWindowedRunStreamsTheBytesOfTheWholeTrace) {
  const Experiment x = load_short("paper.toml", 0.4);
  const long ticks = std::lround(x.scenario.horizon / x.scenario.control_period);
  on_both_paths_whole_and_diverged(x, [&](const ControllerSpec& spec, bool lanes, bool) {
    TimeseriesStream whole;
    const RunResult full = recorded(x, spec, lanes, whole.sink());
    const std::string expected = whole.take(full.trace);
    std::string got;
    TimeseriesStream stream([&](const std::string& text) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      got += text;
    });
    const Rows sink = stream.sink();
    std::size_t largest = 0;
    const Rows watched = [&](const Trace& trace, Eigen::Index rows, bool last) {
      largest = std::max(largest, trace.t.size());
      sink(trace, rows, last);
    };
    const RunResult r = recorded(x, spec, lanes, watched, true);
    stream.finish(r.trace);
    EXPECT_EQ(got, expected);
    EXPECT_EQ(r.J, full.J);
    EXPECT_EQ(r.trace.rows, 0) << "a windowed trace lets go of its rows";
    EXPECT_TRUE(r.trace.t.empty() && r.trace.q.rows() == 0 && r.trace.tau.rows() == 0 && r.trace.s.rows() == 0)
        << "rows " << r.trace.q.rows() << ", times " << r.trace.t.size();
    EXPECT_EQ(largest, static_cast<std::size_t>(stream_window(ticks, 3)));
    EXPECT_LT(largest * 10, static_cast<std::size_t>((ticks + 2) / 3)) << "the window must be a few stretches";
  });
  EXPECT_THROW(recorded(x, x.controllers.at(Law::itsmc), false, nullptr, true), std::invalid_argument);
  EXPECT_THROW(recorded(x, x.controllers.at(Law::itsmc), true, nullptr, true), std::invalid_argument);
}

TEST(TimeseriesStream, WithoutRowsItFormatsTheTraceItIsGiven) {
  const Experiment x = load_short("paper.toml", 0.2);
  const RunResult r = recorded(x, x.controllers.at(Law::itsmc), false, nullptr);
  TimeseriesStream stream;
  EXPECT_EQ(stream.take(r.trace), timeseries_csv(r.trace));
}

}  // namespace
}  // namespace armtune
