// Random numbers whose values are fixed by armtune, not by the C++ library (method.md §4.2 sensor
// noise, §8.1 the bound checks' random points). std::mt19937_64's output is defined by the
// standard, but std::uniform_real_distribution and std::normal_distribution are not: libstdc++,
// libc++ and MSVC turn the same engine output into different numbers, so a noisy scenario's J
// would change with the standard library. These helpers fix the transformation:
//   unit(g):  the engine's next 64 bits x as x / 2^64, rounded to double, kept below 1 —
//             one engine call per number;
//   NormalStream: Marsaglia's polar method on 2u − 1 pairs from unit(), rejecting r² ∉ (0, 1),
//             each accepted pair giving two normals (the second one first).
// They are chosen to be the transformation libstdc++ applies, so every number armtune computed
// before (on Debian) is unchanged; tests/test_toolkit_random_streams.cpp checks both facts: the
// values equal libstdc++'s where the library is libstdc++, and a fixed table everywhere.
#pragma once

#include <cmath>
#include <cstdint>
#include <random>

namespace armtune {

// x / 2^64 in [0, 1) from the engine's next output.
inline double unit(std::mt19937_64& g) {
  const double u = static_cast<double>(g()) / 18446744073709551616.0;  // 2^64
  return u < 1.0 ? u : std::nextafter(1.0, 0.0);                       // x near 2^64 rounds up to 1
}

// Standard normal numbers from a seeded mt19937_64.
class NormalStream {
 public:
  explicit NormalStream(std::uint64_t seed) : g_(seed) {}
  double next() {
    if (has_saved_) {
      has_saved_ = false;
      return saved_;
    }
    double x, y, r2;
    do {
      x = 2.0 * unit(g_) - 1.0;
      y = 2.0 * unit(g_) - 1.0;
      r2 = x * x + y * y;
    } while (r2 > 1.0 || r2 == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(r2) / r2);
    saved_ = x * scale;
    has_saved_ = true;
    return y * scale;
  }

 private:
  std::mt19937_64 g_;
  double saved_ = 0.0;
  bool has_saved_ = false;
};

}  // namespace armtune
