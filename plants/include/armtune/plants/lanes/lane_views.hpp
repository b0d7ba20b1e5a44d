// The plain data the per-target lane kernels work on (method.md §1, §4.1): views of the arm, the
// workspaces and the plant as raw pointers, the target tags, and the kernels' declarations.
// This header includes nothing but <cstddef> on purpose: the per-target translation units
// (compiled with AVX2 or AVX-512 flags) include it, and any inline function they shared with the
// rest of the program (a std container's, Eigen's) could be emitted there and picked by the
// linker for a baseline caller, which would then fault on a CPU without those instructions.
//
// Layout: every lane-varying quantity is a run of slots of `width` doubles ([slot][lane],
// LaneBuffer); an n-vector is n slots, a 3-vector per joint 3n slots (slot 3k + c), an n×n
// matrix n² slots (column-major, slot i + j n).
#pragma once

#include <cstddef>

namespace armtune::lanes {

// Target tags of the per-target instantiations (simd_math.hpp maps them to xsimd architectures).
struct Sse2Tag {};
struct Avx2Tag {};
struct Avx512Tag {};

// The workspace of one vector of lanes (pointers into a DynamicsWork).
struct DynamicsView {
  int n = 0;
  // forward kinematics, base coordinates
  double* axis = nullptr;     // 3n: unit axis z_k of joint k
  double* point = nullptr;    // 3n: origin of joint k's frame (a point on its axis), m
  double* plucker = nullptr;  // 3n: point × axis, m
  double* com = nullptr;      // 3n: centre of mass of link k, m
  double* inertia = nullptr;  // 6n: link k's inertia about its CoM, base axes (xx xy xz yy yz zz)
  double* trig = nullptr;     // 2n: sin and cos of q_k + offset_k
  // Newton–Euler temporaries
  double* force = nullptr;   // 3n: net force on link k, N
  double* moment = nullptr;  // 3n: net moment of link k about the base origin, N·m
  // outputs
  double* tau = nullptr;    // n: inverse dynamics, or the bias C dq + G in forward dynamics, N·m
  double* M = nullptr;      // n²: mass matrix, kg·m²
  double* ldlt = nullptr;   // n²: L below the diagonal, D on it
  double* inv_d = nullptr;  // n: 1 / D_kk
  double* ddq = nullptr;    // n: forward dynamics, rad/s²
  // Every lane of these vectors carries the same run (a single recorded run, docs/lanes.md):
  // the element-wise vector math then runs once over the joints packed into one vector.
  bool uniform = false;
};

// A LaneArm (lane_arm.hpp) as plain pointers.
struct LaneArmView {
  int n = 0;
  const double* rotation = nullptr;      // 9n: R_k row-major, columns = joint-frame axes in link k−1's frame
  const double* translation = nullptr;   // 3n: joint frame origin in link k−1's frame, m
  const double* theta_offset = nullptr;  // n: added to q_k, rad
  const double* mass = nullptr;          // n, kg
  const double* com = nullptr;           // 3n: centre of mass in the link frame, m
  const double* inertia = nullptr;       // 6n: xx xy xz yy yz zz about the CoM, link-frame axes, kg·m²
  const double* armature = nullptr;      // n, kg·m² (zeros when the model has none)
  double gravity[3] = {0.0, 0.0, 0.0};   // base frame, m/s²
};

// True when b has a's geometry (n, rotation, translation, theta_offset, com: the same bits), so
// that one forward-kinematics pass serves both (lane_forward_kinematics_twin).
bool same_geometry(const LaneArmView& a, const LaneArmView& b);

struct LanePlantView {
  LaneArmView arm;
  // friction F(dq) = Fc tanh(dq/ε) + Fv dq [+ (Fs − Fc) exp(−(dq/vs)²) tanh(dq/ε)]
  bool friction = false, stribeck = false;
  const double* coulomb = nullptr;                  // n, N·m
  const double* viscous = nullptr;                  // n, N·m·s/rad
  const double* stribeck_gap = nullptr;             // n: Fs − Fc, N·m
  double smoothing = 0.0, stribeck_velocity = 0.0;  // rad/s
  // tau_d(t) = A sin(ω t + φ) + active impacts
  bool disturbance = false;
  const double* amplitude = nullptr;  // n, N·m
  const double* omega = nullptr;      // n, rad/s
  const double* phase = nullptr;      // n, rad
  // the distinct (ω, φ) pairs: joints that share one share its sine (same argument, same bits)
  int waves = 0;
  const double* wave_omega = nullptr;  // waves, rad/s
  const double* wave_phase = nullptr;  // waves, rad
  const int* wave_of = nullptr;        // n: the wave of joint i
  int impacts = 0;
  const double* impact_time = nullptr;       // impacts, s
  const double* impact_duration = nullptr;   // impacts, s (0 = a lasting step)
  const double* impact_amplitude = nullptr;  // impacts × n, N·m
  bool rk4 = false;                          // else ode3
  double h = 0.0;                            // step, s
  int steps_per_tick = 1;                    // plant steps per control period
};

struct LanePlantWorkView {
  DynamicsView dyn;
  double* tau_net = nullptr;                             // n
  double* q_stage = nullptr;                             // n
  double* dq_stage = nullptr;                            // n
  double* kq[4] = {nullptr, nullptr, nullptr, nullptr};  // n each
  double* kv[4] = {nullptr, nullptr, nullptr, nullptr};  // n each
  double* waves = nullptr;                               // n slots: the disturbance's sines
};

// Inputs and outputs are lane arrays of n slots (q rad, dq and v rad/s, ddq and a rad/s², tau
// N·m); every algorithm first computes the forward kinematics at q, except the *_at_kinematics
// variant, which uses what the last forward_kinematics left in the workspace.
template <class Tag>
void lane_forward_kinematics(const LaneArmView& arm, const DynamicsView& w, const double* q);
// The kinematics at q of `arm` into w and of `twin` into twin_w, the frames computed once: twin
// has arm's geometry (rotation, translation, theta_offset, com, n; same_geometry) and its own
// inertias — the bits of lane_forward_kinematics(twin, twin_w, q).
template <class Tag>
void lane_forward_kinematics_twin(const LaneArmView& arm, const DynamicsView& w, const LaneArmView& twin,
                                  const DynamicsView& twin_w, const double* q);
// tau = M(q) ddq + C(q,dq) dq + G(q) (armature included) -> w.tau
template <class Tag>
void lane_inverse_dynamics(const LaneArmView& arm, const DynamicsView& w, const double* q, const double* dq,
                           const double* ddq);
// tau = M(q) a + C(q,dq) v + G(q), the Christoffel C of dynamics.hpp -> w.tau
template <class Tag>
void lane_inverse_dynamics_two_rate(const LaneArmView& arm, const DynamicsView& w, const double* q, const double* dq,
                                    const double* v, const double* a);
template <class Tag>
void lane_inverse_dynamics_at_kinematics(const LaneArmView& arm, const DynamicsView& w, const double* dq,
                                         const double* ddq);
template <class Tag>
void lane_inverse_dynamics_two_rate_at_kinematics(const LaneArmView& arm, const DynamicsView& w, const double* dq,
                                                  const double* v, const double* a);
// M(q) -> w.M
template <class Tag>
void lane_mass_matrix(const LaneArmView& arm, const DynamicsView& w, const double* q);
// ddq = M⁻¹ (tau − C dq − G) -> w.ddq (also w.M, w.tau = bias); q null: at the kinematics w holds. No
// positive-definiteness check: the mass matrix of a valid model is positive definite for every q, and a non-finite
// state propagates as NaN (the closed loop stops the lane).
template <class Tag>
void lane_forward_dynamics(const LaneArmView& arm, const DynamicsView& w, const double* q, const double* dq,
                           const double* tau);

// The dynamics instantiations of one target, for callers that choose the target at run time.
struct DynamicsKernels {
  int width = 0;
  void (*forward_kinematics)(const LaneArmView&, const DynamicsView&, const double*) = nullptr;
  void (*inverse_dynamics)(const LaneArmView&, const DynamicsView&, const double*, const double*,
                           const double*) = nullptr;
  void (*inverse_dynamics_two_rate)(const LaneArmView&, const DynamicsView&, const double*, const double*,
                                    const double*, const double*) = nullptr;
  void (*mass_matrix)(const LaneArmView&, const DynamicsView&, const double*) = nullptr;
  void (*forward_dynamics)(const LaneArmView&, const DynamicsView&, const double*, const double*,
                           const double*) = nullptr;
};

// One control period (steps_per_tick steps) of every lane under the held torque tau (n slots):
// q (rad), dq (rad/s) are advanced in place; first_step (1 slot) holds each lane's plant-step
// count at the start of the period, so that step s of lane l starts at (first_step_l + s) h.
template <class Tag>
void lane_plant_advance(const LanePlantView& plant, const LanePlantWorkView& w, double* q, double* dq,
                        const double* tau, const double* first_step);
// The same when w.dyn already holds the kinematics at q (lane_forward_kinematics_twin): the first
// stage does not recompute them.
template <class Tag>
void lane_plant_advance_at_kinematics(const LanePlantView& plant, const LanePlantWorkView& w, double* q, double* dq,
                                      const double* tau, const double* first_step);
// tau_ext = F(dq) + tau_d(t) at per-lane times t (1 slot) -> out (n slots); scratch: n slots.
template <class Tag>
void lane_external_torque(const LanePlantView& plant, const double* t, const double* dq, double* out, double* scratch);

// The plant instantiations of one target.
struct PlantKernels {
  int width = 0;
  void (*advance)(const LanePlantView&, const LanePlantWorkView&, double*, double*, const double*,
                  const double*) = nullptr;
  void (*external_torque)(const LanePlantView&, const double*, const double*, double*, double*) = nullptr;
};

}  // namespace armtune::lanes
