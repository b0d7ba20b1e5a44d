// Bit-for-bit comparison of two metric lists (method.md §5), for the tests of the streamed metrics.
#pragma once

#include <gtest/gtest.h>

#include <string>
#include <tuple>
#include <vector>

#include "armtune/toolkit/metrics.hpp"

namespace armtune::test {

inline void expect_same_metrics(const std::vector<JointMetrics>& got, const std::vector<JointMetrics>& want,
                                const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i) {
    const JointMetrics &a = got[i], &b = want[i];
    for (auto [x, y, name] : {std::tuple{a.mae_ss, b.mae_ss, "mae_ss"}, {a.mae_ss_excl, b.mae_ss_excl, "mae_ss_excl"},
                              {a.max_abs_e, b.max_abs_e, "max_abs_e"}, {a.max_abs_e_ss, b.max_abs_e_ss, "max_abs_e_ss"},
                              {a.rms_e, b.rms_e, "rms_e"}, {a.chatter_pp, b.chatter_pp, "chatter_pp"},
                              {a.torque_tv, b.torque_tv, "torque_tv"}, {a.max_abs_tau, b.max_abs_tau, "max_abs_tau"},
                              {a.max_tau_ratio, b.max_tau_ratio, "max_tau_ratio"},
                              {a.saturated_time, b.saturated_time, "saturated_time"},
                              {a.impact_peak, b.impact_peak, "impact_peak"},
                              {a.recovery_time, b.recovery_time, "recovery_time"},
                              {a.settling_time, b.settling_time, "settling_time"},
                              {a.overshoot, b.overshoot, "overshoot"}})
      EXPECT_EQ(x, y) << what << ": " << name << ", joint " << i + 1;
  }
}

}  // namespace armtune::test
