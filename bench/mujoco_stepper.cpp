// MuJoCo Stepper; see mujoco_stepper.hpp.
#include "mujoco_stepper.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <memory>
#include <stdexcept>

namespace armtune::bench {
namespace {

// mjcb_passive is one global function pointer: the stepper currently inside mj_step.
thread_local MujocoStepper* g_active = nullptr;
thread_local const ArmModel* g_model = nullptr;
thread_local const PlantLoads* g_loads = nullptr;
thread_local Eigen::VectorXd* g_ext = nullptr;

}  // namespace

MujocoStepper::MujocoStepper(const ArmModel& true_model, const PlantLoads& loads, double h,
                             MjcfIntegrator integrator)
    : model_(true_model), loads_(loads), h_(h) {
  const int n = model_.dof();
  q_.setZero(n);
  dq_.setZero(n);
  ext_.setZero(n);
  MjcfOptions options;
  options.timestep = h_;
  options.integrator = integrator;
  options.disable_constraints = true;
  const std::string xml = arm_to_mjcf(model_, options);
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "armtune_arm.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MujocoStepper: mj_makeEmptyFileVFS failed");
  const int index = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1000] = "";
  m_ = mj_loadXML(name, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m_) throw std::runtime_error(std::string("MujocoStepper: MJCF rejected: ") + error);
  if (m_->nv != n || m_->nq != n) throw std::runtime_error("MujocoStepper: expected one hinge per link");
  d_ = mj_makeData(m_);
  mjcb_passive = &MujocoStepper::passive_callback;
}

MujocoStepper::~MujocoStepper() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MujocoStepper::passive_callback(const mjModel_* m, mjData_* d) {
  if (!g_active) return;
  const int n = m->nv;
  const Eigen::Map<const Eigen::VectorXd> qvel(d->qvel, n);
  external_torque(*g_model, *g_loads, d->time, qvel, *g_ext);
  for (int i = 0; i < n; ++i) d->qfrc_passive[i] -= (*g_ext)[i];
}

void MujocoStepper::reset(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, double t) {
  const int n = model_.dof();
  mj_resetData(m_, d_);
  for (int i = 0; i < n; ++i) {
    d_->qpos[i] = q[i];
    d_->qvel[i] = dq[i];
  }
  d_->time = t;
  q_ = q;
  dq_ = dq;
}

void MujocoStepper::step(const Eigen::VectorXd& tau) {
  const int n = model_.dof();
  for (int i = 0; i < n; ++i) d_->qfrc_applied[i] = tau[i];
  g_active = this;
  g_model = &model_;
  g_loads = &loads_;
  g_ext = &ext_;
  mj_step(m_, d_);
  g_active = nullptr;
  for (int i = 0; i < n; ++i) {
    q_[i] = d_->qpos[i];
    dq_[i] = d_->qvel[i];
  }
}

Eigen::MatrixXd MujocoStepper::mass_matrix() {
  const int n = model_.dof();
  mj_forward(m_, d_);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(n, n);
  mj_fullM(m_, M.data(), d_->qM);
  return M;
}

}  // namespace armtune::bench
