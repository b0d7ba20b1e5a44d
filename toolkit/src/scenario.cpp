#include "armtune/toolkit/scenario.hpp"

#include <cmath>

namespace armtune {

std::vector<double> Scenario::impact_times() const {
  std::vector<double> t;
  for (const auto& i : loads.disturbance.impacts) t.push_back(i.time);
  return t;
}

}  // namespace armtune
