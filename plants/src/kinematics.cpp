// Forward kinematics (method.md §1.3–§1.4): each joint frame placed in base coordinates from the
// joint placements (a branch-free loop when the chain is DH-shaped), each link's inertia rotated
// into the base once, so the dynamics in dynamics.cpp need no backward frame transforms.
#include <Eigen/Geometry>
#include <cmath>

#include "armtune/plants/dynamics.hpp"
#include "dynamics_detail.hpp"

namespace armtune {
namespace {

using namespace dynamics_detail;  // NOLINT: the shared helpers
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

// Turns frame F's axes by the elementary rotation of `kind` with cosine c and sine s about its
// own x, y or z axis: [x y z] ← [x y z] · Rot(kind, c, s).
inline void turn(RotationKind kind, double c, double s, Frame& F) {
  switch (kind) {
    case RotationKind::x: {
      const V3 y = c * F.y + s * F.z;
      F.z = c * F.z - s * F.y;
      F.y = y;
      break;
    }
    case RotationKind::y: {
      const V3 x = c * F.x - s * F.z;
      F.z = s * F.x + c * F.z;
      F.x = x;
      break;
    }
    case RotationKind::z: {
      const V3 x = c * F.x + s * F.y;
      F.y = c * F.y - s * F.x;
      F.x = x;
      break;
    }
    case RotationKind::identity:
    case RotationKind::general:
      break;
  }
}

// [x y z] ← [x y z] · R for a general rotation R.
inline void turn_general(const Matrix3d& R, Frame& F) {
  const V3 x = R(0, 0) * F.x + R(1, 0) * F.y + R(2, 0) * F.z;
  const V3 y = R(0, 1) * F.x + R(1, 1) * F.y + R(2, 1) * F.z;
  const V3 z = R(0, 2) * F.x + R(1, 2) * F.y + R(2, 2) * F.z;
  F.x = x;
  F.y = y;
  F.z = z;
}

// The origin of F · P: F's origin moved by P's translation along F's axes.
inline void translate(const Placement& P, Frame& F) {
  const Vector3d& t = P.translation;
  F.o = F.o + t[0] * F.x + t[1] * F.y + t[2] * F.z;
}

// F ← F · P: the origin moves by P's translation along F's axes, then the axes turn.
inline void apply(const Placement& P, Frame& F) {
  translate(P, F);
  switch (P.kind) {
    case RotationKind::identity:
      break;
    case RotationKind::x:
      turn(RotationKind::x, P.rotation(1, 1), P.rotation(2, 1), F);
      break;
    case RotationKind::y:
      turn(RotationKind::y, P.rotation(0, 0), P.rotation(0, 2), F);
      break;
    case RotationKind::z:
      turn(RotationKind::z, P.rotation(0, 0), P.rotation(1, 0), F);
      break;
    case RotationKind::general:
      turn_general(P.rotation, F);
      break;
  }
}

// The joint's axis in base coordinates, from its joint frame J.
inline V3 world_axis(const Joint& joint, const Frame& J) {
  switch (joint.axis_kind) {
    case RotationKind::x:
      return J.x;
    case RotationKind::y:
      return J.y;
    case RotationKind::z:
      return J.z;
    default:
      return joint.axis[0] * J.x + joint.axis[1] * J.y + joint.axis[2] * J.z;
  }
}

// F ← F · Rot(axis, θ) given c = cos θ, s = sin θ: an elementary turn for an axis-aligned joint,
// Rodrigues' formula R = c 1 + s [u]× + (1 − c) u uᵀ otherwise.
inline void turn_by_joint(const Joint& joint, double c, double s, Frame& F) {
  if (joint.axis_kind != RotationKind::general) {
    turn(joint.axis_kind, c, s, F);
    return;
  }
  const Vector3d& u = joint.axis;
  const double v = 1.0 - c;
  Matrix3d R;
  R << c + v * u[0] * u[0], v * u[0] * u[1] - s * u[2], v * u[0] * u[2] + s * u[1],  //
      v * u[1] * u[0] + s * u[2], c + v * u[1] * u[1], v * u[1] * u[2] - s * u[0],   //
      v * u[2] * u[0] - s * u[1], v * u[2] * u[1] + s * u[0], c + v * u[2] * u[2];
  turn_general(R, F);
}

// Link k's inertial frame F (base coordinates) into d: its axes, the CoM and the inertia in base
// axes, R I Rᵀ (symmetric: T = R I, then the upper triangle of T Rᵀ, mirrored).
inline void store_inertial(const Link& link, const Frame& F, int k, ArmData& d) {
  const double R[3][3] = {{F.x.x, F.y.x, F.z.x}, {F.x.y, F.y.y, F.z.y}, {F.x.z, F.y.z, F.z.z}};
  Matrix3d& Rk = d.rotation[k];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) Rk(i, j) = R[i][j];
  const Vector3d& lc = link.com;
  store(d.com[k], F.o + (lc[0] * F.x + lc[1] * F.y + lc[2] * F.z));
  const Matrix3d& I = link.inertia;
  double T[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) T[i][j] = R[i][0] * I(0, j) + R[i][1] * I(1, j) + R[i][2] * I(2, j);
  Matrix3d& W = d.inertia_world[k];
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      const double w = T[i][0] * R[j][0] + T[i][1] * R[j][1] + T[i][2] * R[j][2];
      W(i, j) = w;
      W(j, i) = w;
    }
  }
}

// Whether every link is DH-shaped: a z-axis joint, the next placement an x turn with no y
// translation (Trans(a, 0, d) · Rot_x(α)), the inertial frame that next joint's frame. Such a
// chain takes the loop with those kinds fixed at compile time: the general loop's operations for
// them without its branches and without the "+ 0 y" (exact anyway, see below), so the DH
// recursion's operations one for one.
bool dh_shaped(const ArmModel& m) {
  const int n = m.dof();
  for (int k = 0; k < n; ++k) {
    const Placement& next = k + 1 < n ? m.joints[k + 1].placement : m.tip;
    if (m.joints[k].axis_kind != RotationKind::z || next.kind != RotationKind::x || next.translation[1] != 0.0 ||
        m.links[k].inertial_at != InertialAt::next_joint)
      return false;
  }
  return true;
}

// The forward-kinematics loop (method.md §1.1): per joint k, J_k = L_{k-1} · placement_k,
// L_k = J_k · Rot(axis_k, q_k + offset_k), then link k's inertial frame and the next joint frame
// (or the tip) from L_k. One frame is carried in registers and turned in place. For a DH-built
// model these are exactly the DH recursion's operations (dh.hpp): the z turn of the joint, then
// o + a x + 0 y + d z and the x turn of F_k, whose "+ 0 y" is exact because an origin coordinate
// is never −0 (it starts at +0 and a sum that cancels rounds to +0); the inertial frame is that
// same frame.
template <bool kDh>
void forward_kinematics_loop(const ArmModel& model, ArmData& d, const double* q) {
  const Placement& p0 = model.joints[0].placement;
  Frame F{load_col(p0.rotation, 0), load_col(p0.rotation, 1), load_col(p0.rotation, 2), load(p0.translation)};
  for (int k = 0; k < d.n; ++k) {
    const Joint& joint = model.joints[k];
    const Link& link = model.links[k];
    const V3 axis = kDh ? F.z : world_axis(joint, F);
    store(d.joint_axis[k], axis);
    store(d.joint_origin[k], F.o);
    store(d.plucker[k], cross(F.o, axis));
    const double theta = q[k] + joint.offset;
    const double c = std::cos(theta), s = std::sin(theta);
    if constexpr (kDh) {
      turn(RotationKind::z, c, s, F);  // F = L_k
    } else {
      turn_by_joint(joint, c, s, F);
    }
    const Placement& next = k + 1 < d.n ? model.joints[k + 1].placement : model.tip;
    if constexpr (kDh) {
      F.o = F.o + next.translation[0] * F.x + next.translation[2] * F.z;
      turn(RotationKind::x, next.rotation(1, 1), next.rotation(2, 1), F);
      store_inertial(link, F, k, d);
    } else if (link.inertial_at == InertialAt::next_joint) {
      apply(next, F);
      store_inertial(link, F, k, d);
    } else {
      Frame In = F;
      if (link.inertial_at == InertialAt::placed) apply(link.inertial_frame, In);
      store_inertial(link, In, k, d);
      apply(next, F);
    }
    store(d.origin[k], F.o);  // F = J_{k+1}
  }
}

}  // namespace

void forward_kinematics(const ArmModel& model, ArmData& d, const Eigen::Ref<const VectorXd>& q) {
  check_model(model, d);
  check_size(d, q.size(), "q");
  if (dh_shaped(model)) {
    forward_kinematics_loop<true>(model, d, q.data());
  } else {
    forward_kinematics_loop<false>(model, d, q.data());
  }
}

}  // namespace armtune
