// Storage of lane-batched quantities (method.md §4.1): a block of doubles laid out as
// [slot][lane], one SIMD vector of `width` lanes per slot, 64-byte aligned, zeroed. A lane-varying
// scalar takes one slot, an n-vector n slots (slot i = component i of every lane). Sized once;
// nothing here allocates after construction.
#pragma once

#include <cstddef>
#include <memory>

namespace armtune::lanes {

class LaneBuffer {
 public:
  LaneBuffer() = default;
  // slots: number of vectors; width: lanes per vector (>= 1).
  LaneBuffer(std::size_t slots, int width);
  double* data() { return data_.get(); }
  const double* data() const { return data_.get(); }
  // Start of slot i.
  double* slot(std::size_t i) { return data_.get() + i * static_cast<std::size_t>(width_); }
  const double* slot(std::size_t i) const { return data_.get() + i * static_cast<std::size_t>(width_); }
  std::size_t slots() const { return slots_; }
  int width() const { return width_; }
  // Lane `lane` of slot i.
  double& at(std::size_t i, int lane) { return slot(i)[lane]; }
  double at(std::size_t i, int lane) const { return slot(i)[lane]; }

 private:
  struct Free {
    void operator()(double* p) const;
  };
  std::unique_ptr<double[], Free> data_;
  std::size_t slots_ = 0;
  int width_ = 0;
};

// Hands out consecutive slot ranges of one LaneBuffer: count the slots first, then allocate once.
class SlotPlan {
 public:
  // Reserves `slots` slots and returns the index of the first.
  std::size_t take(std::size_t slots) {
    const std::size_t first = used_;
    used_ += slots;
    return first;
  }
  std::size_t used() const { return used_; }

 private:
  std::size_t used_ = 0;
};

}  // namespace armtune::lanes
