// The config layer: ranges, broadcast vectors, unknown keys, --set overrides and
// command-line vectors, each bad value stopping with one message naming file, key and range.
#include <gtest/gtest.h>

#include "armtune/config/config.hpp"

using namespace armtune;

TEST(ConfigReader, RangesAndBroadcast) {
  auto doc = ConfigDoc::parse("a = 0.5\nb = [1, 2, 3]\nc = 2\n[t]\nx = 1\n", "mem.toml");
  ConfigNode r = doc->root();
  EXPECT_DOUBLE_EQ(r.number("a", Range::open(0, 1)), 0.5);
  EXPECT_EQ(r.vector("b", 3, Range::positive())[2], 3.0);
  EXPECT_EQ(r.vector("c", 4, Range::positive())[3], 2.0);
  EXPECT_THROW(r.vector("b", 4, Range::positive()), ConfigError);
  EXPECT_THROW(r.number("a", Range::open(0.5, 1)), ConfigError);
  EXPECT_THROW(doc->check_unknown(), ConfigError);  // t.x not read
  r.child("t").number("x", Range::any());
  EXPECT_NO_THROW(doc->check_unknown());
}

TEST(ConfigReader, OverridesAreValidatedAndMarked) {
  auto doc = ConfigDoc::parse("[s]\nmu = 0.5\n", "mem.toml", {"s.mu=1.5", "s.new.deep=\"x\""});
  try {
    doc->root().child("s").number("mu", Range::open(0, 1));
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("mem.toml: s.mu (set with --set) = 1.5: must be in (0, 1)"), std::string::npos) << msg;
  }
  EXPECT_EQ(doc->root().child("s").child("new").string("deep"), "x");
  EXPECT_THROW(ConfigDoc::parse("a = 1\n", "m", {"novalue"}), ConfigError);
}

TEST(ConfigReader, ParseVector) {
  EXPECT_EQ(parse_vector("0.1,-0.5, 3", "--q").size(), 3);
  EXPECT_THROW(parse_vector("0.1,abc", "--q"), ConfigError);
  EXPECT_THROW(parse_vector("0.1,nan", "--q"), ConfigError);
}
