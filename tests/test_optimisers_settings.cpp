// Settings validation and the factory (method.md §7, STYLE "Interfaces"): a bad value throws
// std::invalid_argument naming the field; unknown optimiser names list the allowed ones.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

#include "armtune/optimisers/optimizer.hpp"

namespace armtune {
namespace {

// Runs `build`, expects std::invalid_argument whose message contains `field`.
void expect_rejects(const std::function<void()>& build, const std::string& field) {
  try {
    build();
    ADD_FAILURE() << "no exception for " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos)
        << "message \"" << e.what() << "\" does not name " << field;
  }
}

template <class Edit>
void expect_aspso_rejects(Edit edit, const std::string& field) {
  OptimizerSettings s;
  edit(s.aspso);
  expect_rejects([&] { make_optimizer("aspso", s); }, field);
  expect_rejects([&] { s.aspso.validate(); }, field);
}

TEST(OptimiserSettings, DefaultsAreValid) {
  const OptimizerSettings s;
  EXPECT_NO_THROW(s.aspso.validate());
  EXPECT_NO_THROW(s.pso.validate());
  EXPECT_NO_THROW(s.nlopt.validate());
  EXPECT_NO_THROW(StopCriteria{}.validate());
  // method.md §7.3–§7.5 defaults.
  EXPECT_EQ(s.aspso.swarm_size, 60u);
  EXPECT_EQ(s.aspso.theta_hi, 0.3);
  EXPECT_EQ(s.aspso.theta_lo, 0.05);
  EXPECT_EQ(s.aspso.c_max, 3u);
  EXPECT_EQ(s.aspso.mutate_fraction, 0.4);
  EXPECT_EQ(s.aspso.de_F, 0.5);
  EXPECT_EQ(s.aspso.velocity_clamp, 0.2);
  EXPECT_EQ(s.pso.w_start, 0.9);
  EXPECT_EQ(s.pso.w_end, 0.4);
  EXPECT_EQ(s.pso.c1, 2.0);
}

TEST(OptimiserSettings, AspsoBadValuesNameTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_aspso_rejects([](AspsoSettings& a) { a.swarm_size = 3; }, "aspso.swarm_size");
  expect_aspso_rejects([](AspsoSettings& a) { a.theta_lo = 0.0; }, "aspso.theta_lo");
  expect_aspso_rejects([](AspsoSettings& a) { a.theta_lo = 0.4; }, "aspso.theta_lo");
  expect_aspso_rejects([nan](AspsoSettings& a) { a.theta_lo = nan; }, "aspso.theta_lo");
  expect_aspso_rejects([](AspsoSettings& a) { a.theta_hi = 1.5; }, "aspso.theta_hi");
  expect_aspso_rejects([](AspsoSettings& a) { a.c_max = 0; }, "aspso.c_max");
  expect_aspso_rejects([](AspsoSettings& a) { a.w_min = -0.1; }, "aspso.w_min");
  expect_aspso_rejects([](AspsoSettings& a) { a.w_max = 0.3; }, "aspso.w_max");
  expect_aspso_rejects([](AspsoSettings& a) { a.c1_min = -1.0; }, "aspso.c1_min");
  expect_aspso_rejects([](AspsoSettings& a) { a.c1_max = 0.1; }, "aspso.c1_max");
  expect_aspso_rejects([](AspsoSettings& a) { a.c2_min = -1.0; }, "aspso.c2_min");
  expect_aspso_rejects([](AspsoSettings& a) { a.c2_max = 0.1; }, "aspso.c2_max");
  expect_aspso_rejects([](AspsoSettings& a) { a.mutate_fraction = 0.0; }, "aspso.mutate_fraction");
  expect_aspso_rejects([](AspsoSettings& a) { a.mutate_fraction = 1.2; }, "aspso.mutate_fraction");
  expect_aspso_rejects([](AspsoSettings& a) { a.de_F = 0.0; }, "aspso.de_F");
  expect_aspso_rejects([](AspsoSettings& a) { a.velocity_clamp = 0.0; }, "aspso.velocity_clamp");
  // Outside the enum's table (only a cast can make one): rejected like any bad value.
  expect_aspso_rejects([](AspsoSettings& a) { a.bound_handling = static_cast<BoundHandling>(7); },
                       "aspso.bound_handling");
  BoundHandling h = BoundHandling::clamp;
  EXPECT_FALSE(string_to_bound_handling("wrap", &h));
  EXPECT_TRUE(string_to_bound_handling("reflect", &h));
  EXPECT_EQ(h, BoundHandling::reflect);
  EXPECT_STREQ(bound_handling_to_string(BoundHandling::clamp), "clamp");
  EXPECT_EQ(bound_handling_names(), (std::vector<std::string>{"clamp", "reflect"}));
}

TEST(OptimiserSettings, PsoNloptAndStopBadValuesNameTheField) {
  {
    OptimizerSettings s;
    s.pso.w_end = 1.5;
    expect_rejects([&] { make_optimizer("pso", s); }, "pso.w_end");
    s = OptimizerSettings{};
    s.pso.swarm_size = 0;
    expect_rejects([&] { make_optimizer("pso", s); }, "pso.swarm_size");
    s = OptimizerSettings{};
    s.pso.c2 = -2.0;
    expect_rejects([&] { make_optimizer("pso", s); }, "pso.c2");
    s = OptimizerSettings{};
    s.pso.bound_handling = static_cast<BoundHandling>(-1);
    expect_rejects([&] { make_optimizer("pso", s); }, "pso.bound_handling");
  }
  {
    OptimizerSettings s;
    s.nlopt.local_xtol_rel = 0.0;
    expect_rejects([&] { make_optimizer("nlopt:GN_MLSL_LDS", s); }, "nlopt.local_xtol_rel");
  }
  {
    StopCriteria stop;
    stop.max_evaluations = 0;
    expect_rejects([&] { stop.validate(); }, "stop.max_evaluations");
    stop = StopCriteria{};
    stop.max_wall_seconds = -1.0;
    expect_rejects([&] { stop.validate(); }, "stop.max_wall_seconds");
  }
}

TEST(OptimiserFactory, KnownNamesBuildAndUnknownNamesListTheAllowed) {
  for (const std::string& name : optimizer_names()) {
    const auto opt = make_optimizer(name, OptimizerSettings{});
    ASSERT_NE(opt, nullptr);
    EXPECT_EQ(opt->name(), name);
  }
  try {
    make_optimizer("nlopt:GN_NOPE", OptimizerSettings{});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const std::string& name : optimizer_names()) {
      EXPECT_NE(what.find(name), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace armtune
