// Arm loading: every bad value stops with one message naming file, key and
// the allowed range; the shipped UR3 file equals the method.md §1.1 numbers (tests/arm_fixtures.hpp).
#include <gtest/gtest.h>

#include <fstream>

#include "arm_fixtures.hpp"
#include "armtune/plants/readers/arm_reader.hpp"

using namespace armtune;

namespace {
const std::string kUr3 = std::string(ARMTUNE_SOURCE_DIR) + "/configs/arms/ur3.toml";

std::string error_of(const std::string& path, const std::vector<std::string>& sets) {
  try {
    load_arm(path, sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ArmLoader, ShippedUr3MatchesSpecNumbers) {
  const ArmModel m = load_arm(kUr3);
  const ArmModel ref = test::ur3_nominal();
  ASSERT_EQ(m.dof(), 6);
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(m.dh[i].d, ref.dh[i].d) << i;
    EXPECT_DOUBLE_EQ(m.dh[i].a, ref.dh[i].a) << i;
    EXPECT_DOUBLE_EQ(m.dh[i].alpha, ref.dh[i].alpha) << i;
    EXPECT_DOUBLE_EQ(m.links[i].mass, ref.links[i].mass) << i;
    EXPECT_TRUE(m.links[i].com.isApprox(ref.links[i].com)) << i;
    EXPECT_LT((m.links[i].inertia - ref.links[i].inertia).norm(), 1e-10) << i;
  }
  EXPECT_TRUE(m.effort_limit.isApprox(ref.effort_limit));
  EXPECT_TRUE(m.velocity_limit.isApprox(ref.velocity_limit));
  EXPECT_TRUE(m.friction.coulomb.isApprox(ref.friction.coulomb));
  EXPECT_DOUBLE_EQ(m.gravity.z(), -9.81);
}

TEST(ArmLoader, BadValuesNameFileKeyAndRange) {
  struct Case {
    std::string set, expect;
  };
  const std::vector<Case> cases = {
      {"link[1].mass=-1", "link[1].mass"},
      {"limits.effort=[1,2,3]", "must have 6"},
      {"gravity=[0,0]", "gravity"},
      {"link[0].inertia=[1,1,3,0,0,0]", "triangle inequality"},
      {"link[0].inertia=[1,-1,1,0,0,0]", "not positive definite"},
      {"friction.smoothing=nan", "friction.smoothing"},
      {"friction.bogus=1", "unknown key"},
      {"limits.velocity=\"fast\"", "limits.velocity"},
  };
  for (const auto& c : cases) {
    // link[i] is not a dotted path: emulate by writing a modified copy of the file.
    std::string err;
    if (c.set.rfind("link[", 0) == 0) {
      std::ifstream in(kUr3);
      std::string text((std::istreambuf_iterator<char>(in)), {});
      const auto eq = c.set.find('=');
      const std::string key = c.set.substr(c.set.find('.') + 1, eq - c.set.find('.') - 1);
      const int idx = c.set[5] - '0';
      std::size_t pos = 0;
      for (int k = 0; k <= idx; ++k) pos = text.find("[[link]]", pos + 1);
      pos = text.find("\n" + key + " =", pos);
      const std::size_t end = text.find('\n', pos + 1);
      text.replace(pos, end - pos, "\n" + key + " = " + c.set.substr(eq + 1));
      const std::string tmp = ::testing::TempDir() + "/bad_arm.toml";
      std::ofstream(tmp) << text;
      err = error_of(tmp, {});
      EXPECT_NE(err.find(tmp), std::string::npos) << err;
    } else {
      err = error_of(kUr3, {c.set});
      EXPECT_NE(err.find("ur3.toml"), std::string::npos) << err;
    }
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.set << " -> " << err;
  }
}
