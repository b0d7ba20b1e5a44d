// DH table → placements; the mapping is documented in dh.hpp.
#include "armtune/plants/dh.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace armtune {

Placement dh_placement(double d, double a, double alpha) {
  const double c = std::cos(alpha), s = std::sin(alpha);
  Eigen::Matrix3d R;
  R << 1.0, 0.0, 0.0,  //
      0.0, c, -s,      //
      0.0, s, c;
  Placement p = make_placement(R, Eigen::Vector3d(a, 0.0, d));
  p.kind = RotationKind::x;  // also for alpha = 0: the x turn with cos 1, sin 0, as the DH recursion
  return p;
}

ArmModel dh_arm(const std::vector<DhLink>& table) {
  if (table.empty()) throw std::invalid_argument("dh_arm: the table has no rows");
  const int n = static_cast<int>(table.size());
  ArmModel m;
  Placement previous;  // F_{k-1}; the identity for the first joint
  for (int k = 0; k < n; ++k) {
    const DhLink& row = table[static_cast<std::size_t>(k)];
    const double values[] = {row.d, row.a, row.alpha, row.theta_offset, row.mass};
    for (double v : values)
      if (!std::isfinite(v)) throw std::invalid_argument("dh_arm: row " + std::to_string(k + 1) + " is not finite");
    const Placement F = dh_placement(row.d, row.a, row.alpha);
    m.joints.push_back(
        make_joint("joint" + std::to_string(k + 1), previous, Eigen::Vector3d::UnitZ(), row.theta_offset));
    Link link;
    link.name = "link" + std::to_string(k + 1);
    link.mass = row.mass;
    link.inertial_frame = F;
    link.inertial_at = InertialAt::next_joint;  // F is also the next joint's placement (or the tip)
    link.com = row.com;
    link.inertia = row.inertia;
    m.links.push_back(link);
    m.dh.push_back(DhParams{row.d, row.a, row.alpha, row.theta_offset});
    previous = F;
  }
  m.tip = previous;
  m.position_lower = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  m.position_upper = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  return m;
}

}  // namespace armtune
