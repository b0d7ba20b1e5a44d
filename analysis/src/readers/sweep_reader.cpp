#include "armtune/analysis/readers/sweep_reader.hpp"

#include "armtune/config/fields.hpp"

namespace armtune {

SweepBoundaryConfig read_sweep_boundary(const ConfigNode& node) {
  SweepBoundaryConfig c;
  boundary_sweep_fields().read(node, c.sweep);
  sweep_fit_fields().read(node.child("fit"), c.fit);
  return c;
}

}  // namespace armtune
