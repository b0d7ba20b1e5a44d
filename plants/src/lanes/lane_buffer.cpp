#include "armtune/plants/lanes/lane_buffer.hpp"

#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>

namespace armtune::lanes {

void LaneBuffer::Free::operator()(double* p) const { std::free(p); }

LaneBuffer::LaneBuffer(std::size_t slots, int width) : slots_(slots), width_(width) {
  if (width < 1) throw std::invalid_argument("LaneBuffer: width must be >= 1");
  const std::size_t bytes = (slots == 0 ? 1 : slots) * static_cast<std::size_t>(width) * sizeof(double);
  const std::size_t rounded = (bytes + 63) / 64 * 64;  // aligned_alloc wants a multiple of the alignment
  void* p = std::aligned_alloc(64, rounded);
  if (!p) throw std::bad_alloc();
  std::memset(p, 0, rounded);
  data_.reset(static_cast<double*>(p));
}

}  // namespace armtune::lanes
