#include "armtune/optimisers/settings.hpp"

#include <cmath>
#include <stdexcept>

#include "armtune/optimisers/swarm_core.hpp"

namespace armtune {

namespace {

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

bool in_unit_range(double x) { return std::isfinite(x) && x >= 0.0 && x <= 1.0; }

}  // namespace

void AspsoSettings::validate() const {
  require(swarm_size >= 4, "aspso.swarm_size must be >= 4 (DE/rand/1 needs three other particles)");
  require(std::isfinite(theta_lo) && theta_lo > 0.0 && theta_lo < theta_hi,
          "aspso.theta_lo must be in (0, theta_hi)");
  require(std::isfinite(theta_hi) && theta_hi > theta_lo && theta_hi <= 1.0,
          "aspso.theta_hi must be in (theta_lo, 1]");
  require(c_max >= 1, "aspso.c_max must be >= 1");
  require(in_unit_range(w_min), "aspso.w_min must be in [0, 1]");
  require(in_unit_range(w_max) && w_max >= w_min, "aspso.w_max must be in [w_min, 1]");
  require(std::isfinite(c1_min) && c1_min >= 0.0, "aspso.c1_min must be >= 0");
  require(std::isfinite(c1_max) && c1_max >= c1_min, "aspso.c1_max must be finite and >= c1_min");
  require(std::isfinite(c2_min) && c2_min >= 0.0, "aspso.c2_min must be >= 0");
  require(std::isfinite(c2_max) && c2_max >= c2_min, "aspso.c2_max must be finite and >= c2_min");
  require(std::isfinite(mutate_fraction) && mutate_fraction > 0.0 && mutate_fraction <= 1.0,
          "aspso.mutate_fraction must be in (0, 1]");
  require(std::isfinite(de_F) && de_F > 0.0 && de_F <= 2.0, "aspso.de_F must be in (0, 2]");
  require(std::isfinite(velocity_clamp) && velocity_clamp > 0.0 && velocity_clamp <= 1.0,
          "aspso.velocity_clamp must be in (0, 1]");
  parse_bound_handling(bound_handling, "aspso.bound_handling");
}

void PsoSettings::validate() const {
  require(swarm_size >= 1, "pso.swarm_size must be >= 1");
  require(in_unit_range(w_start), "pso.w_start must be in [0, 1]");
  require(in_unit_range(w_end), "pso.w_end must be in [0, 1]");
  require(std::isfinite(c1) && c1 >= 0.0, "pso.c1 must be finite and >= 0");
  require(std::isfinite(c2) && c2 >= 0.0, "pso.c2 must be finite and >= 0");
  require(std::isfinite(velocity_clamp) && velocity_clamp > 0.0 && velocity_clamp <= 1.0,
          "pso.velocity_clamp must be in (0, 1]");
  parse_bound_handling(bound_handling, "pso.bound_handling");
}

void NloptSettings::validate() const {
  require(record_every >= 1, "nlopt.record_every must be >= 1");
  require(std::isfinite(local_xtol_rel) && local_xtol_rel > 0.0,
          "nlopt.local_xtol_rel must be finite and > 0");
}

}  // namespace armtune
