// Closed-loop metrics per joint on recorded, uniformly sampled signals (method.md §5).
//
// Sampling convention used by every function here and by CostAccumulator (cost_terms.hpp):
//   sample k (k = 0 … N−1) is taken at t_k = k·dt and is held over [t_k, t_k + dt) — the
//   zero-order hold of the sampled-data loop (method.md §4.1) — so the run covers [0, T), T = N·dt.
// Two kinds of window membership follow from it:
//   * integrals (mae_ss, mae_ss_excl and J_ss) weight sample k by the length of its hold interval
//     inside the window (the rectangle rule with the tick period, exact for the held signal, so
//     ∫_{t_ss}^{T} |e| dt = mae_ss·(T − t_ss) for any t_ss, on the grid or not);
//   * pointwise quantities (maxima, peak-to-peak, band checks) take sample k as inside [a, b) when
//     a ≤ t_k + ε < b, with ε = kSampleTimeTolerance·dt, which absorbs the rounding of k·dt or of
//     a clock accumulated tick by tick.
// A quantity whose window holds no sample is 0, never NaN. Signals must be finite (checked).
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

namespace armtune {

// ε of the pointwise window membership above, as a fraction of dt.
inline constexpr double kSampleTimeTolerance = 1e-6;

// Metric settings (method.md §5.1). The initialisers mirror the documented defaults of the config
// (method.md §5.1: t_ss = 2 s, chattering window 20 ms, recovery window 0.5 s, band 2 % of |e(0)|);
// the config loader fills every field. All times are s from the start of the run.
struct MetricsSettings {
  double t_ss = 2.0;                  // s, start of the steady-state window [t_ss, T), >= 0
  double recovery_window = 0.5;       // s after each impact left out of mae_ss_excl and
                                      // chatter_pp, and the window of impact_peak, > 0
  double chatter_window = 0.02;       // s, full width of the centred moving average, > 0
  double settling_fraction = 0.02;    // settling band as a fraction of |e_i(0)|, in (0, 1)
  double settling_floor = 1e-4;       // rad, absolute minimum of the settling and recovery bands,
                                      // > 0
  double pre_impact_window = 0.5;     // s before an impact whose max |e| defines its band, > 0
  double recovery_band_factor = 1.0;  // recovery band = factor · pre-impact level, >= 1
  std::vector<double> impact_times;   // s, impact instants, finite, >= 0, strictly increasing

  // Throws std::invalid_argument naming the field and its allowed range.
  void validate() const;
};

// Per-joint metrics (method.md §5.2–§5.5). Units: e in rad, τ in N·m, times in s.
struct JointMetrics {
  double mae_ss = 0.0;          // rad, (1/(T − t_ss)) ∫_{t_ss}^{T} |e| dt (held signal); 0 if T <= t_ss
  double mae_ss_excl = 0.0;     // rad, the same mean over [t_ss, T) minus ∪_i [t_i, t_i +
                                // recovery_window); 0 if that set has zero length
  double max_abs_e = 0.0;       // rad, max |e| over all samples
  double max_abs_e_ss = 0.0;    // rad, max |e| over the samples in [t_ss, T)
  double rms_e = 0.0;           // rad, sqrt(mean e²) over all samples
  double chatter_pp = 0.0;      // N·m, max − min of r = τ − MA(τ) over the samples k in
                                // [t_ss, T) outside every [t_i − chatter_window/2, t_i +
                                // recovery_window) whose window fits in the run (h <= k <=
                                // N−1−h). MA(k): mean of samples k−h … k+h, h = round(
                                // chatter_window/(2 dt)). Ends: not truncated but left out (the
                                // last h samples, 10 ms by default): a one-sided mean lags a
                                // sloped τ and a shrunk one does not remove a fast oscillation,
                                // both would show as chattering. The exclusion starts half a
                                // window before an impact, where the centred mean sees the step.
  double torque_tv = 0.0;       // N·m, Σ_{k>=1} |τ(k) − τ(k−1)| (method.md §6.1, the J_tv term)
  double max_abs_tau = 0.0;     // N·m, max |τ| over all samples
  double max_tau_ratio = 0.0;   // max |τ| / effort limit (> 1: the command exceeds the limit); 0 without limits
  double saturated_time = 0.0;  // s, dt · #{k : |τ(k)| >= limit·(1 − 1e-9)}; 0 without limits
  double impact_peak = 0.0;     // rad, max over impacts of max |e| over the samples in
                                // [t_i, min(t_i + recovery_window, t_{i+1})); 0 without impacts
  double recovery_time = 0.0;   // s, max over impacts of the recovery time (below); 0 without
                                // impacts
  double settling_time = 0.0;   // s, see below
  double overshoot = 0.0;       // fraction of |e(0)|, see below
};

// Definitions where the paper is silent (ours; method.md §5.4–§5.5):
//   Segment of impact i: the samples in [t_i, t_{i+1}) (the last one up to T). Impacts at or after
//   T are ignored.
//   Recovery band of impact i: b_i = recovery_band_factor · max(max |e| over the samples in
//   [t_i − pre_impact_window, t_i), settling_floor) (no such sample: the floor alone).
//   Recovery time of impact i: let k* be the last sample of the segment with |e| > b_i; then
//   t_{k*} + dt − t_i (the error re-enters the band with the next sample and stays until the next
//   impact or the end); 0 if no sample of the segment leaves the band. If it never re-enters this
//   is the rest of the segment — up to T for the last impact, the remaining time to the end.
//   Settling band: s = max(settling_fraction·|e(0)|, settling_floor). Settling time: t_k + dt for
//   the last sample k with |e(k)| > s that is not inside a recovery interval, 0 if there is none;
//   T if the last sample is outside. Recovery interval of impact i: the samples of its segment
//   up to and including k* (i.e. [t_i, t_i + recovery time)). The error after the recovery still
//   counts, so an impact the loop does not recover from to within s does move the settling time.
//   Overshoot: with s0 = sign(e(0)), max over the samples in [0, t_1) (all samples without
//   impacts) of max(0, −s0·e(k)) / |e(0)|: how far e crosses zero against its initial sign.
//   It is 0 when |e(0)| <= settling_floor: a run that starts inside the band has no initial
//   error to overshoot (its later excursions show in settling time and MAE instead).

// Row-major matrix: one row per sample, one column per joint, the layout of a run recorded one
// control tick at a time (row k is contiguous).
using SampleMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A non-owning view of a recorded run; the memory must outlive the view.
struct SignalView {
  double dt;                                        // s, sample period (> 0); start t0 = 0
  Eigen::Map<const SampleMatrix> e;                 // rad, samples × n, e = q − q_d (method.md (3.1))
  Eigen::Map<const SampleMatrix> tau;               // N·m, samples × n, applied torque
  Eigen::Map<const Eigen::VectorXd> effort_limits;  // N·m, n (> 0, +inf allowed) or empty

  // e, tau: N × n row-major; effort_limits: n values or empty (no saturation time).
  SignalView(double dt, const SampleMatrix& e, const SampleMatrix& tau, const Eigen::VectorXd& effort_limits);
  SignalView(double dt, const SampleMatrix& e, const SampleMatrix& tau);
  // Raw row-major buffers of samples × n doubles; limits: n_limits (n or 0) doubles or nullptr.
  SignalView(double dt, const double* e, const double* tau, Eigen::Index samples, Eigen::Index n, const double* limits,
             Eigen::Index n_limits);
};

// The metrics of each joint (n entries). Throws std::invalid_argument on bad settings, dt <= 0,
// mismatched shapes, non-finite samples, or limits of the wrong size or <= 0. Feeds the samples to
// a MetricsAccumulator: the two give the same bits.
std::vector<JointMetrics> compute_metrics(const SignalView& s, const MetricsSettings& settings);

// The same metrics computed while a run goes, one sample at a time (method.md §5.1), so that a
// recorded run keeps only what its outputs need: O(n·(chattering window + impacts)) memory
// instead of every tick's e and τ. finish() returns, bit for bit, what compute_metrics returns on
// the samples pushed so far (the definitions above hold with N = the number of samples pushed):
// every sum runs in sample order, and the two quantities that depend on whether a later sample
// exists (the held-signal weight of a sample next to an impact, the chattering residual next to
// an impact's window) are committed one sample late. The constructor allocates; reset(), push()
// and finish() up to its returned vector do not.
class MetricsAccumulator {
 public:
  // n joints; effort_limits: n values (> 0, +inf allowed) or empty; at most max_samples samples
  // a run (bounds the chattering ring buffer; std::logic_error beyond). Throws
  // std::invalid_argument as compute_metrics does.
  MetricsAccumulator(const MetricsSettings& settings, double dt, Eigen::Index n, const Eigen::VectorXd& effort_limits,
                     Eigen::Index max_samples);
  MetricsAccumulator(MetricsAccumulator&&) noexcept;
  MetricsAccumulator& operator=(MetricsAccumulator&&) noexcept;
  ~MetricsAccumulator();

  void reset();  // a new run: no samples
  // Sample k = samples(): n errors (rad) and n applied torques (N·m). Throws std::invalid_argument
  // on a non-finite value (the sample is not taken).
  void push(const double* e, const double* tau);
  Eigen::Index samples() const;
  // The metrics of the samples pushed so far (n entries; zeros without samples). Pushing more
  // samples afterwards continues the same run.
  std::vector<JointMetrics> finish() const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace armtune
