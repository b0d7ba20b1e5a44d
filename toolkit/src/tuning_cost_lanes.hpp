// A worker's lane state of TuningCost (tuning_cost_lanes.cpp), complete where TuningCost is
// constructed and destroyed.
#pragma once

#include <memory>
#include <vector>

#include "armtune/toolkit/lanes/lane_batch.hpp"
#include "armtune/toolkit/tuning_cost.hpp"

namespace armtune {

struct TuningCost::WorkerLanes {
  struct Point {
    std::size_t index = 0;  // in the queue
    double bound = 0.0;
    Progress progress;
    ControllerSpec spec;
  };
  std::vector<std::unique_ptr<lanes::LaneBatch>> batch;  // [member]; null = the scalar path
  std::vector<Point> points;                             // points in flight (slots)
  std::vector<std::size_t> free;                         // free slots
  std::vector<std::vector<std::size_t>> pending;         // [member]: slots waiting for it
  std::vector<std::vector<std::size_t>> owner;           // [member][lane]: the slot it runs
};

}  // namespace armtune
