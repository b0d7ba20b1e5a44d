// URDFs the fuzz target fuzz_arm found (fuzz/corpus/arm/urdf-loop-*.urdf): joints that close a
// loop. urdfdom accepts them while one root link remains; armtune then hung walking the chain
// (a loop below the root) or silently dropped the links of a loop beside it. Both are refused now,
// naming the joint or link.
#include <gtest/gtest.h>

#include <string>

#include "armtune/config/error.hpp"
#include "armtune/plants/readers/urdf_reader.hpp"

namespace armtune {
namespace {

const char* kInertial =
    R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><limit lower=\"-1\" upper=\"1\" effort=\"5\" velocity=\"2\"/></joint>";
}

std::string robot(const std::string& joints) {
  return std::string("<robot name=\"loop\"><link name=\"base\"/><link name=\"a\">") + kInertial +
         "</link><link name=\"b\">" + kInertial + "</link>" + joints + "</robot>";
}

std::string refusal(const std::string& xml) {
  try {
    parse_urdf_arm(xml, "loop.urdf", std::nullopt);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(UrdfFuzzRegressions, ALoopBelowTheRootIsRefusedNotWalkedForEver) {
  for (const char* type : {"revolute", "fixed"}) {
    const std::string message = refusal(
        robot(joint("j1", "revolute", "base", "a") + joint("j2", type, "a", "b") + joint("j3", type, "b", "a")));
    EXPECT_NE(message.find("loop.urdf: joint 'j"), std::string::npos) << message;
    EXPECT_NE(message.find("closes a loop"), std::string::npos) << message;
  }
}

TEST(UrdfFuzzRegressions, ALinkThatIsItsOwnParentIsRefusedNotDropped) {
  const std::string message = refusal(robot(joint("j1", "revolute", "base", "a") + joint("j2", "revolute", "b", "b")));
  EXPECT_EQ(message,
            "loop.urdf: link 'b' is not connected to the root link 'base' (its joints form a loop; the links "
            "must form a tree)");
}

TEST(UrdfFuzzRegressions, TheTreeWithoutLoopsIsStillRead) {
  EXPECT_EQ(parse_urdf_arm(robot(joint("j1", "revolute", "base", "a") + joint("j2", "revolute", "a", "b")), "ok.urdf",
                           std::nullopt)
                .dof(),
            2);
}

}  // namespace
}  // namespace armtune
