// DH table → joint placements (lane_arm.hpp, method.md §1.1).
#include "armtune/plants/lanes/lane_arm.hpp"

#include <cmath>
#include <stdexcept>

namespace armtune::lanes {

LaneArmView LaneArm::view() const {
  LaneArmView v;
  v.n = n;
  v.rotation = rotation.data();
  v.translation = translation.data();
  v.theta_offset = theta_offset.data();
  v.mass = mass.data();
  v.com = com.data();
  v.inertia = inertia.data();
  v.armature = armature.data();
  for (int i = 0; i < 3; ++i) v.gravity[i] = gravity[i];
  return v;
}

LaneArm lane_arm(const ArmModel& model) {
  const int n = model.dof();
  if (n < 1) throw std::invalid_argument("lane_arm: the model has no links");
  if (model.armature.size() != 0 && model.armature.size() != n)
    throw std::invalid_argument("lane_arm: model.armature must have 0 or n entries");
  LaneArm a;
  a.n = n;
  const std::size_t un = static_cast<std::size_t>(n);
  a.rotation.assign(9 * un, 0.0);
  a.translation.assign(3 * un, 0.0);
  a.theta_offset.resize(un);
  a.mass.resize(un);
  a.com.resize(3 * un);
  a.inertia.resize(6 * un);
  a.armature.assign(un, 0.0);
  for (int i = 0; i < 3; ++i) a.gravity[i] = model.gravity[i];
  for (int k = 0; k < n; ++k) {
    const LinkParams& link = model.links[static_cast<std::size_t>(k)];
    const std::size_t uk = static_cast<std::size_t>(k);
    a.theta_offset[uk] = link.theta_offset;
    a.mass[uk] = link.mass;
    if (model.armature.size() == n) a.armature[uk] = model.armature[k];
    // Joint k+1's placement in link k's frame: Trans_z(d) Trans_x(a) Rot_x(α); joint 0 sits at
    // the base frame (identity).
    if (k == 0) a.rotation[0] = a.rotation[4] = a.rotation[8] = 1.0;
    const double ca = std::cos(link.alpha), sa = std::sin(link.alpha);
    if (k + 1 < n) {
      double* R = &a.rotation[9 * (uk + 1)];
      R[0] = 1.0;
      R[4] = ca;
      R[5] = -sa;
      R[7] = sa;
      R[8] = ca;
      double* p = &a.translation[3 * (uk + 1)];
      p[0] = link.a;
      p[2] = link.d;
    }
    // Mass properties: DH gives them in frame k+1 = link frame · Trans_z(d) Trans_x(a) Rot_x(α).
    const double Rx[3][3] = {{1.0, 0.0, 0.0}, {0.0, ca, -sa}, {0.0, sa, ca}};
    const double offset[3] = {link.a, 0.0, link.d};
    for (int i = 0; i < 3; ++i) {
      double c = offset[i];
      for (int j = 0; j < 3; ++j) c += Rx[i][j] * link.com[j];
      a.com[3 * uk + static_cast<std::size_t>(i)] = c;
    }
    double I[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        double s = 0.0;
        for (int l = 0; l < 3; ++l)
          for (int m = 0; m < 3; ++m) s += Rx[i][l] * link.inertia(l, m) * Rx[j][m];
        I[i][j] = s;
      }
    const double upper[6] = {I[0][0], I[0][1], I[0][2], I[1][1], I[1][2], I[2][2]};
    for (int i = 0; i < 6; ++i) a.inertia[6 * uk + static_cast<std::size_t>(i)] = upper[i];
  }
  return a;
}

}  // namespace armtune::lanes
