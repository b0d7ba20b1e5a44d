// The storage of a LaneBatch (lane_batch.hpp): the lane-invariant scenario as a LoopView, and
// one vector of lanes with its state slots, workspaces and bookkeeping (a GroupView onto them).
// Private to toolkit/src/lanes.
#pragma once

#include <memory>
#include <vector>

#include "armtune/plants/lanes/lane_arm.hpp"
#include "armtune/plants/lanes/lane_dynamics.hpp"
#include "armtune/plants/lanes/lane_plant.hpp"
#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/lanes/loop_views.hpp"
#include "armtune/toolkit/scenario.hpp"

namespace armtune::lanes {

// Everything the LoopView points to, built once from the batch's settings (validated as
// ClosedLoop does). Not movable: the view points into it.
struct LoopData {
  LoopData(const ArmModel& nominal, const ArmModel& true_model, const Scenario& scenario, const PlantSettings& plant,
           const MetricsSettings& metrics, const CostSettings& cost, const ControllerSpec& prototype,
           int bound_check_ticks);
  LoopData(const LoopData&) = delete;
  LoopData& operator=(const LoopData&) = delete;

  LoopView view;
  double penalty = 0.0;

 private:
  void set_reference(const Scenario& scenario);
  void set_practical(const Scenario& scenario, const ArmModel& true_model);
  void set_cost(const MetricsSettings& metrics, const CostSettings& cost, int bound_check_ticks);

  LaneArm nominal_;
  std::unique_ptr<LanePlantModel> plant_;
  std::vector<double> ref_offset_, ref_amplitude_, ref_omega_, ref_phase_, ref_wave_omega_, ref_wave_phase_;
  std::vector<int> ref_wave_of_;
  std::vector<double> e0_, de0_, effort_, noise_, rate_bound_, impact_times_, abs_e0_, sign_e0_, settle_band_;
};

// One vector of lanes: its state slots, workspaces and bookkeeping.
struct Group {
  LaneBuffer state;
  DynamicsWork dynamics;
  LanePlantWork plant;
  std::vector<long> tick;
  std::vector<int> loaded;
  std::vector<StopRecord> stop;
  long group_tick = 0;
  GroupView view;
  Group(const LoopView& loop, int width);
  Group(const Group&) = delete;
  Group& operator=(const Group&) = delete;
};

}  // namespace armtune::lanes
