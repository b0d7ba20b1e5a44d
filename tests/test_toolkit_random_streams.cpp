// The library-independent random streams (toolkit/random_streams.hpp): on libstdc++ they give
// exactly the numbers std::uniform_real_distribution / std::normal_distribution gave before (so
// no noisy result of earlier versions moves), and on every library the same fixed values — a
// table computed here once (libstdc++ 12, x86-64) that a libc++ or MSVC build must reproduce.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "armtune/toolkit/random_streams.hpp"

namespace armtune {
namespace {

TEST(RandomStreams, MatchLibstdcxxWhereItIsTheLibrary) {
#if defined(__GLIBCXX__)
  std::mt19937_64 a(42), b(42);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int i = 0; i < 100000; ++i) ASSERT_EQ(unit(a), uniform(b)) << "draw " << i;
  NormalStream normal(7);
  std::mt19937_64 g(7);
  std::normal_distribution<double> reference(0.0, 1.0);
  for (int i = 0; i < 100000; ++i) ASSERT_EQ(normal.next(), reference(g)) << "draw " << i;
#else
  GTEST_SKIP() << "not libstdc++: only the fixed table below applies";
#endif
}

TEST(RandomStreams, FixedValuesOnEveryLibrary) {
  NormalStream normal(0x9E3779B97F4A7C15ull + 1);  // the paper config's noise seed (seed 1)
  const double expected[4] = {-0x1.47c9a94257d37p-1, 0x1.34efd84886823p-1, 0x1.56be91c57e4ebp+0, -0x1.9da82092917b4p-3};
  for (double e : expected) EXPECT_EQ(normal.next(), e);
  std::mt19937_64 g(5);
  EXPECT_EQ(unit(g), 0x1.589bf68d490b4p-1);
}

TEST(RandomStreams, MomentsOfTheNormalStream) {
  NormalStream normal(3);
  double sum = 0.0, sum2 = 0.0;
  const int count = 200000;
  for (int i = 0; i < count; ++i) {
    const double x = normal.next();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_NEAR(sum / count, 0.0, 5.0 / std::sqrt(count));  // 5 standard errors
  EXPECT_NEAR(sum2 / count, 1.0, 5.0 * std::sqrt(2.0 / count));
}

}  // namespace
}  // namespace armtune
