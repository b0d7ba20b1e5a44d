#include "armtune/toolkit/experiment.hpp"

namespace armtune {

ClosedLoop Experiment::make_loop() const { return ClosedLoop(nominal, true_model, scenario, plant, metrics, cost); }

}  // namespace armtune
