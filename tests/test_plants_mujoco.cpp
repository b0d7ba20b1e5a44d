// MuJoCo (2.2, built only where it is found) as the independent oracle of the arm import and
// export: its own URDF import (mj_loadXML on the URDF) and the MJCF that arm_to_mjcf writes, each
// against armtune's M(q) (mj_fullM) and C(q,q̇)q̇ + G(q) (qfrc_bias) at random states.
// MuJoCo keeps a URDF's fixed-joint links as bodies welded to their parents (fusestatic off) and
// folds them in its own tree algorithms: independent of armtune's fixed-joint folding. Its URDF
// import also reads <dynamics> and <limit>, which act through passive forces and constraints,
// not through M or qfrc_bias; it adds no armature, and balanceinertia stays off. Inertials are
// handed to it in principal axes (principal_inertials below).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <tinyxml.h>

#include <Eigen/Dense>
#include <cstring>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

#include "arm_fixtures.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/plants/exporters/mjcf_writer.hpp"

namespace armtune {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;
const std::string kSource = ARMTUNE_SOURCE_DIR;

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A MuJoCo model compiled from XML text (MJCF or URDF, told apart by MuJoCo by the root element).
class MjModel {
 public:
  explicit MjModel(const std::string& xml) {
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
    mj_defaultVFS(vfs.get());
    const char* name = "armtune_test_model.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
      throw std::runtime_error("mj_makeEmptyFileVFS failed");
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
    char error[1000] = "";
    m_ = mj_loadXML(name, vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    if (!m_) throw std::runtime_error(std::string("MuJoCo rejected the model: ") + error);
    d_ = mj_makeData(m_);
  }
  ~MjModel() {
    mj_deleteData(d_);
    mj_deleteModel(m_);
  }
  MjModel(const MjModel&) = delete;
  MjModel& operator=(const MjModel&) = delete;

  int nv() const { return m_->nv; }
  // M and C q̇ + G at (q, dq).
  void dynamics(const VectorXd& q, const VectorXd& dq, MatrixXd& M, VectorXd& bias) {
    for (int i = 0; i < m_->nv; ++i) {
      d_->qpos[i] = q[i];
      d_->qvel[i] = dq[i];
    }
    mj_forward(m_, d_);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> full(m_->nv, m_->nv);
    mj_fullM(m_, full.data(), d_->qM);
    M = full;
    bias = Eigen::Map<const VectorXd>(d_->qfrc_bias, m_->nv);
  }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
};

std::string text(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

Eigen::Vector3d read_triple(const TiXmlElement* e, const char* attribute) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (const char* a = e ? e->Attribute(attribute) : nullptr) std::istringstream(a) >> v[0] >> v[1] >> v[2];
  return v;
}

// URDF rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation away from pitch = ±π/2.
Eigen::Vector3d rpy_of(const Eigen::Matrix3d& R) {
  return {std::atan2(R(2, 1), R(2, 2)), std::asin(-R(2, 0)), std::atan2(R(1, 0), R(0, 0))};
}

// The URDF with every <inertial> rewritten in principal axes: the tensor's rotation moved into the
// origin's rpy, the tensor diagonal. The same inertia, but MuJoCo 2.2 need not diagonalise it:
// its Jacobi iteration stops early and rebuilds a full tensor only to ~1e-9 relative (measured:
// 7e-10 for placed_arm's l4, independent of the mass scale), which would be the comparison's floor.
std::string principal_inertials(const std::string& urdf) {
  TiXmlDocument doc;
  doc.Parse(urdf.c_str());
  TiXmlElement* robot = doc.FirstChildElement("robot");
  for (TiXmlElement* link = robot->FirstChildElement("link"); link; link = link->NextSiblingElement("link")) {
    TiXmlElement* in = link->FirstChildElement("inertial");
    if (!in) continue;
    TiXmlElement* origin = in->FirstChildElement("origin");
    if (!origin) origin = in->InsertEndChild(TiXmlElement("origin"))->ToElement();
    TiXmlElement* tensor = in->FirstChildElement("inertia");
    const auto get = [&](const char* name) { return std::stod(tensor->Attribute(name)); };
    Eigen::Matrix3d I;
    I << get("ixx"), get("ixy"), get("ixz"), get("ixy"), get("iyy"), get("iyz"), get("ixz"), get("iyz"), get("izz");
    const Eigen::Vector3d rpy = read_triple(origin, "rpy");
    const Eigen::Matrix3d R =
        (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(I);
    Eigen::Matrix3d V = es.eigenvectors();
    Eigen::Vector3d D = es.eigenvalues();
    if (V.determinant() < 0) V.col(0) = -V.col(0);
    Eigen::Matrix3d Rp = R * V;
    for (int turn = 0; turn < 3 && std::abs(Rp(2, 0)) > 0.9; ++turn) {  // keep clear of pitch = ±π/2
      Eigen::PermutationMatrix<3> cycle;
      cycle.indices() << 1, 2, 0;
      V = V * cycle;
      D = cycle.transpose() * D;
      Rp = R * V;
    }
    const Eigen::Vector3d p = rpy_of(Rp);
    origin->SetAttribute("rpy", (text(p[0]) + " " + text(p[1]) + " " + text(p[2])).c_str());
    for (const char* off : {"ixy", "ixz", "iyz"}) tensor->SetAttribute(off, "0");
    tensor->SetAttribute("ixx", text(D[0]).c_str());
    tensor->SetAttribute("iyy", text(D[1]).c_str());
    tensor->SetAttribute("izz", text(D[2]).c_str());
  }
  TiXmlPrinter printer;
  doc.Accept(&printer);
  return printer.CStr();
}

// The URDF as MuJoCo should read it: inertials in principal axes (above) and compiler options that
// keep what the file says: no inertia balancing or bounding, visual geometry dropped, and fixed-joint
// links kept as welded bodies (fusestatic off: MuJoCo 2.2's fusion re-diagonalises the merged
// inertia, with the same early stop), so that MuJoCo's tree algorithms fold them, exactly.
std::string urdf_for_mujoco(const std::string& urdf) {
  const std::string xml = principal_inertials(urdf);
  const std::size_t robot = xml.find("<robot");
  const std::size_t end = xml.find('>', robot);
  return xml.substr(0, end + 1) +
         "<mujoco><compiler angle=\"radian\" balanceinertia=\"false\" discardvisual=\"true\" "
         "fusestatic=\"false\" boundmass=\"0\" boundinertia=\"0\"/></mujoco>" +
         xml.substr(end + 1);
}

struct Worst {
  double M = 0.0, bias = 0.0;
};

// Max relative differences of M and C q̇ + G between MuJoCo and armtune over random states.
Worst compare(MjModel& mj, const ArmModel& arm, unsigned seed, int states = 30) {
  const int n = arm.dof();
  EXPECT_EQ(mj.nv(), n);
  ArmData data(arm);
  std::mt19937 gen(seed);
  Worst w;
  MatrixXd M;
  VectorXd bias;
  for (int s = 0; s < states; ++s) {
    const VectorXd q = test::random_vector(gen, n, kPi), dq = test::random_vector(gen, n, 2.0);
    mj.dynamics(q, dq, M, bias);
    const MatrixXd M_ref = mass_matrix(arm, data, q);
    const VectorXd b_ref = coriolis_times(arm, data, q, dq, dq) + gravity(arm, data, q);
    w.M = std::max(w.M, (M - M_ref).cwiseAbs().maxCoeff() / M_ref.cwiseAbs().maxCoeff());
    w.bias = std::max(w.bias, (bias - b_ref).cwiseAbs().maxCoeff() / b_ref.cwiseAbs().maxCoeff());
  }
  return w;
}

void report(const std::string& what, const Worst& w) {
  std::cout << "[" << what << "] max rel diff vs MuJoCo: M " << w.M << ", C dq + G " << w.bias << "\n";
  EXPECT_LT(w.M, 1e-9) << what;
  EXPECT_LT(w.bias, 1e-9) << what;
}

TEST(MujocoUrdfImport, Ur3UrdfMatchesArmtune) {
  const std::string path = kSource + "/configs/arms/ur3.urdf";
  MjModel mj(urdf_for_mujoco(read_file(path)));
  report("ur3.urdf, MuJoCo's URDF import", compare(mj, load_arm(path), 31));
}

TEST(MujocoUrdfImport, NonDhArmWithFixedJointsMatchesArmtune) {
  const std::string path = kSource + "/tests/data/placed_arm.urdf";
  MjModel mj(urdf_for_mujoco(read_file(path)));
  report("placed_arm.urdf, MuJoCo's URDF import", compare(mj, load_arm(path), 32));
}

// export-mjcf's model, every optional part on (friction, limits, motors, inertia boxes): the
// dynamics MuJoCo compiles from it are armtune's (armature included).
TEST(MjcfExport, WrittenModelsMatchArmtune) {
  MjcfOptions all;
  all.timestep = 1e-3;
  all.integrator = MjcfIntegrator::rk4;
  all.joint_friction = all.joint_limits = all.motors = all.inertia_boxes = true;
  ArmModel ur3_armature = load_arm(kSource + "/configs/arms/ur3.toml");
  ur3_armature.armature << 0.02, 0.02, 0.01, 0.003, 0.003, 0.001;
  const std::pair<std::string, ArmModel> arms[] = {
      {"ur3.toml", load_arm(kSource + "/configs/arms/ur3.toml")},
      {"ur3.toml with armature", ur3_armature},
      {"ur3.urdf", load_arm(kSource + "/configs/arms/ur3.urdf")},
      {"placed_arm.urdf", load_arm(kSource + "/tests/data/placed_arm.urdf")},
      {"random placed arm", test::random_placed_arm(6, 5u)},
      {"random DH arm", test::random_arm(5, 6u)},
  };
  unsigned seed = 40;
  for (const auto& [name, arm] : arms) {
    MjModel mj(arm_to_mjcf(arm, all));
    report(name + ", exported MJCF", compare(mj, arm, seed++));
  }
  // the bench's variant (no geoms, limits or friction; constraints off) compiles too
  MjcfOptions bench;
  bench.timestep = 1e-4;
  bench.disable_constraints = true;
  MjModel mj(arm_to_mjcf(arms[0].second, bench));
  report("ur3.toml, bench MJCF", compare(mj, arms[0].second, 50, 5));
}

}  // namespace
}  // namespace armtune
