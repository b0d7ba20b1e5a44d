// Nominal → true model (SPEC §1 "nominal vs true"): the plant's arm differs from the
// controller's by per-link mass and inertia factors and optional CoM offsets.
#include <cmath>
#include <stdexcept>
#include <string>

#include "armtune/plants/arm_model.hpp"

namespace armtune {
namespace {

void check_factors(const Eigen::VectorXd& f, int n, const char* field) {
  if (f.size() != n) {
    throw std::invalid_argument(std::string("perturbed: Perturbation.") + field + " has " +
                                std::to_string(f.size()) + " entries, expected " + std::to_string(n));
  }
  for (int i = 0; i < n; ++i) {
    if (!(std::isfinite(f[i]) && f[i] > 0.0)) {
      throw std::invalid_argument(std::string("perturbed: Perturbation.") + field + "[" + std::to_string(i) +
                                  "] must be finite and > 0");
    }
  }
}

}  // namespace

ArmModel perturbed(const ArmModel& nominal, const Perturbation& p) {
  const int n = nominal.dof();
  check_factors(p.mass_factor, n, "mass_factor");
  check_factors(p.inertia_factor, n, "inertia_factor");
  if (!p.com_offset.empty() && static_cast<int>(p.com_offset.size()) != n) {
    throw std::invalid_argument("perturbed: Perturbation.com_offset has " + std::to_string(p.com_offset.size()) +
                                " entries, expected 0 or " + std::to_string(n));
  }
  ArmModel out = nominal;
  for (int i = 0; i < n; ++i) {
    LinkParams& link = out.links[static_cast<std::size_t>(i)];
    link.mass *= p.mass_factor[i];
    link.inertia *= p.inertia_factor[i];
    if (!p.com_offset.empty()) {
      const Eigen::Vector3d& off = p.com_offset[static_cast<std::size_t>(i)];
      if (!off.allFinite()) {
        throw std::invalid_argument("perturbed: Perturbation.com_offset[" + std::to_string(i) + "] is not finite");
      }
      link.com += off;
    }
  }
  return out;
}

}  // namespace armtune
