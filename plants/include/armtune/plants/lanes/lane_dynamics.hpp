// Lane-batched rigid-body dynamics of a serial arm (method.md §1.1, §1.5–1.9): the algorithms of
// dynamics.hpp — forward kinematics, Newton–Euler (one and two rates), CRBA, forward dynamics by
// an LDLᵀ factorisation — evaluated for one SIMD vector of `width` lanes at once, each lane with
// its own state. Everything is in base coordinates as in dynamics.cpp, but the kinematics work
// from joint placements (lane_arm.hpp) and Newton–Euler carries the acceleration of each joint's
// origin. Lanes never mix: each lane's outputs depend only on its own inputs (simd_math.hpp).
//
// The kernels (declared in lane_views.hpp) are function templates on a target tag, explicitly
// instantiated in one translation unit per target compiled with that target's flags;
// dynamics_kernels(target) gives them as a table for run-time selection.
#pragma once

#include "armtune/plants/lanes/lane_buffer.hpp"
#include "armtune/plants/lanes/lane_views.hpp"
#include "armtune/plants/lanes/simd_target.hpp"

namespace armtune::lanes {

// Owns the slots of a DynamicsView for n joints and `width` lanes.
class DynamicsWork {
 public:
  DynamicsWork(int n, int width);
  const DynamicsView& view() const { return view_; }
  int width() const { return buffer_.width(); }

 private:
  LaneBuffer buffer_;
  DynamicsView view_;
};

// Throws std::invalid_argument if this CPU cannot run `target`.
const DynamicsKernels& dynamics_kernels(SimdTarget target);

}  // namespace armtune::lanes
