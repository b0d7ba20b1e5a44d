// The time-series writer (toolkit/src/run_record.cpp) against printf, its former implementation
// and the definition it must match byte for byte: "%.6f" for t, "%.9g" for every signal —
// including the values where shortest-form printing and printf part ways (exponents, -0, 1e-300,
// rounding to nine digits, non-finite values of a diverged run's last rows).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/run_record.hpp"

namespace armtune {
namespace {

std::string printf_csv(const Trace& tr) {
  const Eigen::Index n = tr.q.cols();
  std::string out = "t";
  for (const char* name : {"q", "dq", "qref", "e", "tau", "s"})
    for (Eigen::Index i = 0; i < n; ++i) out += std::string(",") + name + std::to_string(i + 1);
  out += "\n";
  char buf[64];
  for (Eigen::Index r = 0; r < tr.rows; ++r) {
    std::snprintf(buf, sizeof(buf), "%.6f", tr.t[static_cast<std::size_t>(r)]);
    out += buf;
    for (const SampleMatrix* m : {&tr.q, &tr.dq, &tr.q_ref, &tr.e, &tr.tau, &tr.s})
      for (Eigen::Index i = 0; i < n; ++i) {
        std::snprintf(buf, sizeof(buf), ",%.9g", (*m)(r, i));
        out += buf;
      }
    out += "\n";
  }
  return out;
}

TEST(RunRecord, TimeSeriesMatchesPrintfByteForByte) {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> special = {0.0,
                                       -0.0,
                                       1.0,
                                       -1.0,
                                       0.1,
                                       1.0 / 3.0,
                                       123456789.5,
                                       999999999.6,
                                       1e-300,
                                       -4.9e-324,
                                       1.7976931348623157e308,
                                       0.000123456789012,
                                       1e16,
                                       12345.678949999,
                                       inf,
                                       -inf,
                                       nan,
                                       -nan,
                                       2.5e-5,
                                       1e9,
                                       99999.99999,
                                       0.785398163397};
  const Eigen::Index n = 3, rows = static_cast<Eigen::Index>(special.size());
  Trace tr;
  tr.rows = rows;
  for (SampleMatrix* m : {&tr.q, &tr.dq, &tr.q_ref, &tr.e, &tr.tau, &tr.s}) m->setZero(rows, n);
  std::size_t k = 0;
  for (Eigen::Index r = 0; r < rows; ++r) {
    tr.t.push_back(r == 1 ? 19.9999995 : 1e-3 * static_cast<double>(r) + (r == 2 ? 5e-7 : 0.0));
    for (SampleMatrix* m : {&tr.q, &tr.dq, &tr.q_ref, &tr.e, &tr.tau, &tr.s})
      for (Eigen::Index i = 0; i < n; ++i) (*m)(r, i) = special[(k++ * 7) % special.size()] * (i + 1 == 2 ? -3.0 : 1.0);
  }
  EXPECT_EQ(timeseries_csv(tr), printf_csv(tr));
}

}  // namespace
}  // namespace armtune
