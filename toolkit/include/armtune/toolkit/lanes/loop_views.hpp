// The plain data of the lane-batched closed loop (method.md §3, §4.1–4.3, §6.2–6.4): where one vector of
// lanes keeps its law parameters, states and cost accumulator, the lane-invariant scenario, and
// the per-target kernels' declarations. Like plants/lanes/lane_views.hpp this header includes no
// Eigen and no std container, because the per-target translation units include it.
#pragma once

#include "armtune/plants/lanes/lane_views.hpp"

namespace armtune::lanes {

enum LawKind : int { kComputedTorque = 0, kItsmc = 1, kStItsmc = 2, kRbfIitsmc = 3 };

// Slot offsets of one vector of lanes' law parameters inside its parameter block (−1: unused by
// the law). The raw parameters are written by write_lane_parameters (lane_laws.hpp) from a
// ControllerSpec; the derived coefficients by the kernel when a lane is loaded.
struct LawLayout {
  int law = kComputedTorque;
  int n = 0;
  int sections = 0;  // fractional cascade length S (rbf-iitsmc)
  int nodes = 0;     // RBF nodes m (rbf-iitsmc)
  bool first_order_hold = true;
  bool refined = false;  // refined Oustaloup (else Oustaloup)
  int order = 0;         // Oustaloup N: 2N + 1 sections
  long history = 0;      // samples of constant input before t = 0 (method.md §2.2.6)
  // raw, n slots each
  int kp = -1, kd = -1, ki = -1, K1 = -1, K2 = -1, K = -1, eta = -1, Phi = -1, k1 = -1, k2 = -1, gamma = -1;
  // raw, one slot each
  int mu = -1, alpha = -1, delta = -1, sigma = -1, omega_b = -1, omega_h = -1, refined_b = -1, refined_d = -1;
  int centres = -1;  // m·n: node i, joint j at centres + i n + j
  int widths = -1;   // m
  // derived: filter gain (1), per section (S each) e^{−pT}, g0, g1, c, d, p; RBF 1/(2b²) (m),
  // e^{−γσT} and the weight drive (n each)
  int gain = -1, sec_decay = -1, sec_prev = -1, sec_now = -1, sec_c = -1, sec_d = -1, sec_pole = -1;
  int inv_two_b2 = -1, rbf_decay = -1, rbf_drive = -1;
  int slots = 0;
};

// How a lane stopped (the order of the checks in ClosedLoop::run).
enum StopKind : int {
  kRunning = 0,
  kNonFiniteTorque = 1,  // ticks = k (this tick not counted), cost = lower bound before it
  kCeiling = 2,          // lower bound passed the ceiling at a check tick: diverged
  kBound = 3,            // lower bound passed the lane's bound: truncated
  kNonFiniteState = 4,
  kStateBound = 5,  // |e| or |dq| of the state reached at t_k (k > 0, or the horizon) out of bounds
  kFinished = 6,    // the whole horizon; cost = the final cost
};

struct StopRecord {
  int kind = kRunning;
  long ticks = 0;
  double J = 0.0, J_ss = 0.0, J_tv = 0.0, J_os = 0.0, J_ts = 0.0;
  // kStateBound: the first joint out of bounds in ClosedLoop's order (|e| before |dq|, joint by
  // joint), the value and the bound
  int joint = -1;
  bool error_bound = false;  // |e| (else |dq|)
  double value = 0.0, limit = 0.0;
};

// Lane-invariant data of one batch (pointers into a LaneBatch).
struct LoopView {
  int n = 0;
  double period = 0.0;  // T_c, s
  long ticks = 0;       // horizon / T_c
  LaneArmView nominal;  // the controller's model
  LanePlantView plant;  // the true arm, loads, integrator
  // No sensor noise and the same geometry in both arms: the law's kinematics at q serve the
  // plant's first stage (LoopData, law_tick, lane_plant_advance_at_kinematics).
  bool share_kinematics = false;
  LawLayout law;
  // reference q_d,i = offset_i + Σ_c A_ci sin(ω_ci t + φ_ci)
  int components = 0;
  const double* ref_offset = nullptr;                                                 // n
  const double *ref_amplitude = nullptr, *ref_omega = nullptr, *ref_phase = nullptr;  // components × n
  // the distinct (ω, φ) pairs (group_waves in plants/lanes/lane_plant.hpp), evaluated once a tick
  int ref_waves = 0;
  const double *ref_wave_omega = nullptr, *ref_wave_phase = nullptr;     // ref_waves
  const int* ref_wave_of = nullptr;                                      // components × n
  const double *initial_error = nullptr, *initial_rate_error = nullptr;  // n
  // practical effects
  bool saturation = false;
  const double* effort_limit = nullptr;  // n
  int delay = 0;
  double noise_q_std = 0.0, noise_dq_std = 0.0;
  const double* noise = nullptr;  // ticks × 2n standard normals (q, dq per joint), or null
  // divergence bounds
  double max_abs_error = 0.0;
  const double* rate_bound = nullptr;  // n
  // cost (cost_terms.hpp)
  double w_ss = 0.0, w_tv = 0.0, w_os = 0.0, w_ts = 0.0, ceiling = 0.0;
  int bound_check_ticks = 64;
  double t_ss = 0.0, eps = 0.0, settling_floor = 0.0, recovery_band_factor = 0.0, pre_impact_window = 0.0;
  int impacts = 0;
  const double* impact_times = nullptr;                                        // impacts
  const double *abs_e0 = nullptr, *sign_e0 = nullptr, *settle_band = nullptr;  // n
};

// One vector of lanes (pointers into a LaneBatch): slots of `width` doubles unless noted.
// The signals of one lane as ClosedLoop records them (RunOptions::record, closed_loop.hpp): e and
// the applied τ every tick to `take` (the metrics accumulator's push, called with e_row and
// tau_row: n each; a function pointer, so that the per-target kernels include no Eigen code) and,
// with full_rate, into e_full and tau_full (ticks × n, else null); the state, reference, error, τ
// and surface every `decimation` ticks (rows × n; s null without a surface), row-major.
// A recorder without the decimated columns (t null) streams the lane's metrics only (a batch's
// LaneOptions::metrics).
struct LaneRecorder {
  long decimation = 1;
  void (*take)(void* sink, const double* e, const double* tau) = nullptr;
  void* sink = nullptr;
  double *e_row = nullptr, *tau_row = nullptr;
  double *e_full = nullptr, *tau_full = nullptr;
  double *t = nullptr, *q = nullptr, *dq = nullptr, *q_ref = nullptr, *e = nullptr, *tau = nullptr, *s = nullptr;
  long rows = 0;    // decimated rows written
  long window = 0;  // > 0: the row arrays hold this many rows, row r in r % window (Trace::window)
};

struct GroupView {
  double* params = nullptr;                                                             // LawLayout::slots
  double *q = nullptr, *dq = nullptr, *q_meas = nullptr, *dq_meas = nullptr;            // n
  double *q_d = nullptr, *dq_d = nullptr, *ddq_d = nullptr;                             // n
  double *tau_cmd = nullptr, *tau = nullptr, *e = nullptr;                              // n
  double *a = nullptr, *s = nullptr, *v_ref = nullptr, *z = nullptr, *v = nullptr;      // n
  double *u = nullptr, *du = nullptr, *sig = nullptr, *rate = nullptr;                  // n: fractional input/work
  double *x = nullptr, *prev = nullptr;                                                 // S·n: section states, inputs
  double *weights = nullptr, *hidden = nullptr;                                         // m·n, m
  double* delay = nullptr;                                                              // (delay + 1)·n
  double *int_ss = nullptr, *tv = nullptr, *prev_tau = nullptr, *overshoot = nullptr;   // n
  double *committed = nullptr, *pending = nullptr, *recovery_band = nullptr;            // n
  double* pre_level = nullptr;                                                          // impacts·n
  double *next_impact = nullptr, *segment = nullptr, *time = nullptr, *step = nullptr;  // 1
  double *bound = nullptr, *mask = nullptr, *scratch = nullptr;                         // 1, 1, 8
  double *ref_sin = nullptr, *ref_cos = nullptr;  // ref_waves each: this tick's reference sines
  DynamicsView dyn;                               // the controller's Newton–Euler
  LanePlantWorkView plant;                        // the plant's stages
  // plain arrays of `width` entries
  long* tick = nullptr;        // ticks done since the lane was loaded
  int* loaded = nullptr;       // 1 while the lane's result is wanted
  StopRecord* stop = nullptr;  // set when a loaded lane stops
  long* group_tick = nullptr;  // one counter: ticks this vector has run (the delay line's clock)
  // null, or `width` entries: lane l's recorder, null when lane l is not recorded (simulate's
  // lane 0, every lane of a batch streaming metrics)
  LaneRecorder* const* recorders = nullptr;
};

// Loads the derived coefficients of lane `lane` from its raw parameters and starts it at t = 0.
template <class Tag>
void lane_setup(const LoopView& loop, const GroupView& g, int lane);
// Starts lane `lane` again at t = 0 with the parameters it has.
template <class Tag>
void lane_restart(const LoopView& loop, const GroupView& g, int lane);
// Runs up to max_ticks ticks, stopping after the first tick in which a loaded lane stopped;
// returns how many did (their StopRecords are set and they stay frozen until restarted).
// A lane that is not loaded and stops is restarted silently (it only keeps its slot busy).
template <class Tag>
int lane_run(const LoopView& loop, const GroupView& g, long max_ticks);

struct LoopKernels {
  int width = 0;
  void (*setup)(const LoopView&, const GroupView&, int) = nullptr;
  void (*restart)(const LoopView&, const GroupView&, int) = nullptr;
  int (*run)(const LoopView&, const GroupView&, long) = nullptr;
};

}  // namespace armtune::lanes
