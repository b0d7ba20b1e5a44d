// TimeseriesStream (what `armtune simulate` writes timeseries.csv with): the text it formats on its
// own thread while a recorded run goes on must be byte for byte timeseries_csv of the run's final
// trace — on the scalar path and in the lane kernel, for a whole run and for one that diverges
// (its trace trimmed to the rows it reached), and without a sink call at all.
#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>

#include "armtune/toolkit/laws.hpp"
#include "armtune/toolkit/run_record.hpp"
#include "armtune/toolkit/timeseries_stream.hpp"
#include "lanes_support.hpp"

namespace armtune {
namespace {

using test::load_short;

using Rows = std::function<void(const Trace&, Eigen::Index, bool)>;

RunResult recorded(const Experiment& x, const ControllerSpec& spec, bool lanes, Rows rows) {
  RunOptions ro;
  ro.record = true;
  ro.decimation = 3;
  ro.rows = std::move(rows);
  if (lanes) {
    lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, spec);
    return batch.run_recorded(spec, ro);
  }
  ClosedLoop loop(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost);
  return loop.run(spec, ro);
}

TEST(TimeseriesStream, StreamsTheBytesOfTheFinalTrace) {
  const Experiment x = load_short("paper.toml", 0.4);
  ControllerSpec diverging = x.controllers.at(Law::computed_torque);
  std::get<ComputedTorqueParams>(diverging.params).kp *= 1e6;
  const ControllerSpec* const specs[] = {&x.controllers.at(Law::rbf_iitsmc), &diverging};
  for (bool lanes : {false, true}) {
    for (const ControllerSpec* spec : specs) {
      SCOPED_TRACE(std::string(lanes ? "lanes " : "scalar ") + law_to_string(spec->law()));
      TimeseriesStream stream;
      const RunResult r = recorded(x, *spec, lanes, stream.sink());
      ASSERT_GT(r.trace.rows, 0);
      if (spec == &diverging) {
        EXPECT_TRUE(r.diverged()) << "the case must stop early";
      }
      EXPECT_EQ(stream.take(r.trace), timeseries_csv(r.trace));
    }
  }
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

TEST(TimeseriesStream, WithoutRowsItFormatsTheTraceItIsGiven) {
  const Experiment x = load_short("paper.toml", 0.2);
  const RunResult r = recorded(x, x.controllers.at(Law::itsmc), false, nullptr);
  TimeseriesStream stream;
  EXPECT_EQ(stream.take(r.trace), timeseries_csv(r.trace));
}

}  // namespace
}  // namespace armtune
