// LaneBatch::run_recorded — what `armtune simulate` runs — against the scalar ClosedLoop recording
// the same run (RunOptions::record): the same rows, times and stop, every recorded signal and every
// per-joint metric within rounding of the scalar path, and J the very bits of an unrecorded lane
// run of the same θ (what a tuning run computed), for every law, a run stopped by a state bound,
// and a decimation that does not divide the ticks.
#include <gtest/gtest.h>

#include <cmath>

#include "armtune/plants/lanes/simd_target.hpp"
#include "armtune/toolkit/laws.hpp"
#include "lanes_support.hpp"
#include "metrics_compare.hpp"

namespace armtune {
namespace {

using test::load_short;
using test::rel_diff;

// Largest |a − b| / max(1, |b|) over two signal matrices of the same shape.
double worst(const SampleMatrix& a, const SampleMatrix& b) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  double w = 0.0;
  for (Eigen::Index r = 0; r < a.rows(); ++r)
    for (Eigen::Index c = 0; c < a.cols(); ++c) w = std::max(w, rel_diff(a(r, c), b(r, c)));
  return w;
}

RunResult scalar_recorded(const Experiment& x, const ControllerSpec& spec, int decimation) {
  ClosedLoop loop(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost);
  RunOptions options;
  options.record = true;
  options.full_rate = true;
  options.decimation = decimation;
  return loop.run(spec, options);
}

// The metrics a run computed while it went are the bits compute_metrics gives on its full-rate
// recording (the streaming accumulator against the whole-signal definition, inside a real run).
void expect_streamed_metrics(const Experiment& x, const RunResult& r) {
  test::expect_same_metrics(
      r.metrics,
      compute_metrics(SignalView(r.trace.dt, r.trace.e_full, r.trace.tau_full, x.true_model.effort_limit), x.metrics),
      "streamed against whole-recording metrics");
}

void expect_recorded_agrees(const Experiment& x, const ControllerSpec& spec, int decimation, double tol) {
  lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, spec);
  double progress_seen = -1.0;
  RunOptions options;
  options.decimation = decimation;
  options.full_rate = true;
  options.progress = [&](double f) {
    EXPECT_GE(f, progress_seen);
    progress_seen = f;
  };
  const RunResult lane = batch.run_recorded(spec, options);
  EXPECT_GE(progress_seen, 0.0) << "progress was never reported";
  const RunResult unrecorded = test::lane_runs(x, {spec}).front();
  EXPECT_EQ(lane.J, unrecorded.J) << "recording must not change the bits";
  EXPECT_EQ(lane.ticks, unrecorded.ticks);
  EXPECT_EQ(batch.busy_lanes(), 0);

  const RunResult scalar = scalar_recorded(x, spec, decimation);
  test::expect_agrees(lane, scalar);
  expect_streamed_metrics(x, lane);
  expect_streamed_metrics(x, scalar);
  const Trace &a = lane.trace, &b = scalar.trace;
  ASSERT_EQ(a.rows, b.rows);
  ASSERT_GT(a.rows, 0);
  ASSERT_EQ(a.t.size(), static_cast<std::size_t>(a.rows));
  for (Eigen::Index r = 0; r < a.rows; ++r)
    ASSERT_EQ(a.t[static_cast<std::size_t>(r)], b.t[static_cast<std::size_t>(r)]);
  EXPECT_EQ(a.dt, b.dt);
  EXPECT_LE(worst(a.e_full, b.e_full), tol) << "e";
  EXPECT_LE(worst(a.tau_full, b.tau_full), tol) << "tau";
  const auto head = [&](const SampleMatrix& m) -> SampleMatrix { return m.topRows(a.rows); };
  EXPECT_LE(worst(head(a.q), head(b.q)), tol) << "q";
  EXPECT_LE(worst(head(a.dq), head(b.dq)), tol) << "dq";
  EXPECT_LE(worst(head(a.q_ref), head(b.q_ref)), 1e-15) << "q_ref: the same formula, the lanes' sin";
  EXPECT_LE(worst(head(a.e), head(b.e)), tol) << "decimated e";
  EXPECT_LE(worst(head(a.tau), head(b.tau)), tol) << "decimated tau";
  EXPECT_EQ(a.s.rows() > 0, b.s.rows() > 0);
  if (b.s.rows() > 0) {
    EXPECT_LE(worst(head(a.s), head(b.s)), tol) << "s";
  }
  ASSERT_EQ(lane.metrics.size(), scalar.metrics.size());
  for (std::size_t i = 0; i < lane.metrics.size(); ++i) {
    const JointMetrics &m = lane.metrics[i], &s = scalar.metrics[i];
    EXPECT_LE(rel_diff(m.mae_ss, s.mae_ss), tol) << "joint " << i + 1;
    EXPECT_LE(rel_diff(m.max_abs_e, s.max_abs_e), tol) << "joint " << i + 1;
    EXPECT_LE(rel_diff(m.chatter_pp, s.chatter_pp), 1e3 * tol) << "joint " << i + 1;
    EXPECT_LE(rel_diff(m.torque_tv, s.torque_tv), tol) << "joint " << i + 1;
    EXPECT_LE(rel_diff(m.max_abs_tau, s.max_abs_tau), tol) << "joint " << i + 1;
    EXPECT_EQ(m.saturated_time, s.saturated_time) << "joint " << i + 1;
  }
}

TEST(LanesRecorded, EveryLawAgreesWithTheScalarRecording) {
  const Experiment x =
      load_short("paper.toml", 0.3, {"scenario.impact=[{time=0.1, amplitude=[5,5,2,0.2,0.2,0.05], duration=0.0}]"});
  for (Law law : all_laws()) {
    SCOPED_TRACE(law_to_string(law));
    expect_recorded_agrees(x, x.controllers.at(law), 7, 1e-8);
  }
}

TEST(LanesRecorded, ARunStoppedByAStateBound) {
  // A gain far too high for the sampled loop: the state leaves its bounds within the horizon.
  Experiment x = load_short("paper.toml", 0.3);
  ControllerSpec spec = x.controllers.at(Law::computed_torque);
  std::get<ComputedTorqueParams>(spec.params).kp *= 1e6;
  const RunResult scalar = scalar_recorded(x, spec, 10);
  ASSERT_TRUE(scalar.diverged()) << "the case must diverge to test a stopped recording";
  ASSERT_LT(scalar.ticks, 3000);
  expect_recorded_agrees(x, spec, 10, 1e-8);
}

// LaneOptions::metrics (armtune evaluate): every lane of a refilled batch streams the metrics of
// its own run — the bits run_recorded computes for that θ alone in lane 0, whatever ran beside it
// and whichever lane it ran in — with the same J, status and stop; one run diverges.
TEST(LanesRecorded, EveryLaneStreamsTheMetricsOfItsOwnRun) {
  const Experiment x =
      load_short("paper.toml", 0.3, {"scenario.impact=[{time=0.1, amplitude=[5,5,2,0.2,0.2,0.05], duration=0.0}]"});
  const ControllerSpec base = x.controllers.at(Law::rbf_iitsmc);
  std::vector<ControllerSpec> specs;
  for (int k = 0; k < 11; ++k) {
    ControllerSpec s = base;
    auto& p = std::get<RbfIitsmcParams>(s.params);
    p.kp *= 0.5 + 0.15 * k;
    p.ki *= 1.5 - 0.1 * k;
    p.K *= 1.0 + 0.2 * (k % 3);
    if (k == 6) p.ki *= 1e9;  // diverges
    specs.push_back(s);
  }
  lanes::LaneOptions options;
  options.metrics = true;
  options.lanes = 4;  // fewer lanes than specs: lanes are refilled mid-batch
  lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, base, options);
  const std::vector<RunResult> got = lanes::run_all(batch, specs);
  ASSERT_EQ(got.size(), specs.size());
  int diverged = 0;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    SCOPED_TRACE("spec " + std::to_string(k));
    lanes::LaneBatch alone(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, base);
    RunOptions ro;
    ro.decimation = 10;
    const RunResult want = alone.run_recorded(specs[k], ro);
    EXPECT_EQ(got[k].J, want.J);
    EXPECT_EQ(got[k].status, want.status);
    EXPECT_EQ(got[k].ticks, want.ticks);
    ASSERT_FALSE(got[k].metrics.empty());
    test::expect_same_metrics(got[k].metrics, want.metrics, "lane stream against run_recorded");
    diverged += got[k].diverged() ? 1 : 0;
  }
  EXPECT_EQ(diverged, 1) << "spec 6 must diverge, the others not";
  // Without the option a lane's result carries no metrics.
  lanes::LaneBatch plain(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, base);
  EXPECT_TRUE(lanes::run_all(plain, {specs[0]}).front().metrics.empty());
}

// A recorded run fills every lane of its vector with its θ and packs the element-wise math of its
// joints into one vector (DynamicsView::uniform, docs/lanes.md "One run"). On every target — sse2
// and avx2 vectors hold fewer lanes than the arm has joints, so the joints take several vectors —
// its J, stop and decimated signals must be the bits of the same θ run among other θ in a batch,
// with Stribeck friction, sensor noise and a delay on; and the batch must then run other θ as before.
TEST(LanesRecorded, ARecordedRunPacksItsJointsWithTheBitsOfABatchLane) {
  Experiment x = load_short("paper.toml", 0.3,
                            {"scenario.impact=[{time=0.1, amplitude=[5,5,2,0.2,0.2,0.05], duration=0.0}, "
                             "{time=0.15, amplitude=[-3,2,1,0.1,-0.1,0.02], duration=0.05}]",
                             "scenario.practical.noise_q_std=1e-4", "scenario.practical.delay_ticks=2"});
  x.true_model.friction.stribeck = true;
  const ControllerSpec base = x.controllers.at(Law::rbf_iitsmc);
  std::vector<ControllerSpec> specs;
  for (int k = 0; k < 5; ++k) {
    ControllerSpec s = base;
    auto& p = std::get<RbfIitsmcParams>(s.params);
    p.kp *= 0.6 + 0.2 * k;
    p.alpha = 0.3 + 0.1 * k;
    specs.push_back(s);
  }
  for (lanes::SimdTarget target : lanes::supported_simd_targets()) {
    SCOPED_TRACE(lanes::simd_target_name(target));
    lanes::LaneOptions options;
    options.target = lanes::simd_target_name(target);
    options.lanes = 8;
    // the θ of interest (specs[2]) beside the others, in lane 2 of the first vector
    lanes::LaneBatch mixed(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, base, options);
    const std::vector<RunResult> in_batch = lanes::run_all(mixed, specs);
    lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, base, options);
    RunOptions ro;
    ro.decimation = 3;
    const RunResult one = batch.run_recorded(specs[2], ro);
    EXPECT_EQ(one.J, in_batch[2].J);
    EXPECT_EQ(one.ticks, in_batch[2].ticks);
    EXPECT_EQ(one.status, in_batch[2].status);
    ASSERT_GT(one.trace.rows, 0);
    // the decimated signals against the scalar recording, as above
    const RunResult scalar = scalar_recorded(x, specs[2], 3);
    EXPECT_LE(worst(one.trace.e.topRows(one.trace.rows), scalar.trace.e.topRows(one.trace.rows)), 1e-8);
    // the same run again (the idle lanes were given back their prototype in between), and the batch's
    // next runs give the bits of a fresh batch
    EXPECT_EQ(batch.run_recorded(specs[2], ro).J, one.J);
    const std::vector<RunResult> after = lanes::run_all(batch, specs);
    for (std::size_t k = 0; k < specs.size(); ++k) EXPECT_EQ(after[k].J, in_batch[k].J) << "spec " << k;
  }
}

}  // namespace
}  // namespace armtune
