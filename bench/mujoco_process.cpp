// The whole-process peer of `armtune simulate` (issue 13, docs/benchmarks.md "Whole processes"):
// a plain MuJoCo program as a MuJoCo user writes one — load an MJCF file (written by
// `armtune export-mjcf --timestep 1e-4 --integrator rk4`), run a joint-space PD controller (gains
// scaled by the diagonal of MuJoCo's inertia) with MuJoCo's own bias-force compensation for the horizon, and (unless
// --no-output) log t, q, dq, q_ref, e, tau every `every` steps as CSV with fprintf, as armtune logs its time series.
//
//   armtune_mujoco_process MODEL.xml OUT.csv [--horizon S] [--every K] [--no-output]
//
// The reference is the paper scenario's q_d = 0.5 sin(pi t / 2) on every joint, the initial state
// q = 0.05, dq = 0.785 (configs/paper.toml); the gains are any stable pair (this program is timed,
// not scored). It prints the steps taken and the final joint-1 error, so a wrong model shows.
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

int usage() {
  std::fprintf(stderr, "usage: armtune_mujoco_process MODEL.xml OUT.csv [--horizon S] [--every K] [--no-output]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  const char* model_path = argv[1];
  const char* out_path = argv[2];
  double horizon = 20.0;
  long every = 10;
  bool output = true;
  for (int i = 3; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--horizon" && i + 1 < argc) {
      horizon = std::atof(argv[++i]);
    } else if (a == "--every" && i + 1 < argc) {
      every = std::atol(argv[++i]);
    } else if (a == "--no-output") {
      output = false;
    } else {
      return usage();
    }
  }
  if (!(horizon > 0.0) || every < 1) return usage();

  char error[1000] = "";
  mjModel* m = mj_loadXML(model_path, nullptr, error, sizeof(error));
  if (!m) {
    std::fprintf(stderr, "armtune_mujoco_process: %s: %s\n", model_path, error);
    return 1;
  }
  mjData* d = mj_makeData(m);
  const int n = m->nv;
  for (int i = 0; i < n; ++i) {
    d->qpos[i] = 0.05;
    d->qvel[i] = 0.785398163;
  }
  std::FILE* f = output ? std::fopen(out_path, "w") : nullptr;
  if (output && !f) {
    std::fprintf(stderr, "armtune_mujoco_process: cannot write %s\n", out_path);
    return 1;
  }
  if (f) {
    std::fprintf(f, "t");
    for (const char* s : {"q", "dq", "qref", "e", "tau"})
      for (int i = 0; i < n; ++i) std::fprintf(f, ",%s%d", s, i + 1);
    std::fprintf(f, "\n");
  }
  const double kp = 100.0, kd = 20.0, amp = 0.5, w = M_PI / 2.0;
  std::vector<double> qref(n), e(n), tau(n);
  const long steps = std::lround(horizon / m->opt.timestep);
  mj_forward(m, d);  // qfrc_bias of the initial state
  for (long k = 0; k <= steps; ++k) {
    const double t = d->time;
    for (int i = 0; i < n; ++i) {
      qref[i] = amp * std::sin(w * t);
      const double dqref = amp * w * std::cos(w * t);
      e[i] = qref[i] - d->qpos[i];
      const double m_ii = d->qM[m->dof_Madr[i]];  // gains scaled by the joint's own inertia
      tau[i] = d->qfrc_bias[i] + m_ii * (kp * e[i] + kd * (dqref - d->qvel[i]));
      d->qfrc_applied[i] = tau[i];
    }
    if (f && k % every == 0) {
      std::fprintf(f, "%.6f", t);
      for (int i = 0; i < n; ++i) std::fprintf(f, ",%.9g", d->qpos[i]);
      for (int i = 0; i < n; ++i) std::fprintf(f, ",%.9g", d->qvel[i]);
      for (int i = 0; i < n; ++i) std::fprintf(f, ",%.9g", qref[i]);
      for (int i = 0; i < n; ++i) std::fprintf(f, ",%.9g", e[i]);
      for (int i = 0; i < n; ++i) std::fprintf(f, ",%.9g", tau[i]);
      std::fprintf(f, "\n");
    }
    if (k == steps) break;
    mj_step(m, d);  // leaves qfrc_bias of its last RK4 stage: near enough for a timed (not scored) loop
  }
  if (f) std::fclose(f);
  std::printf("%ld steps of %g s, joint-1 error at the end %.3e rad\n", steps, m->opt.timestep, e[0]);
  mj_deleteData(d);
  mj_deleteModel(m);
  return 0;
}
