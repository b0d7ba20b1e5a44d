// What a URDF arm may not be (readers/urdf_reader.hpp): each refusal is one ConfigError line
// naming the file and the element (or side-table key) at fault.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/plants/readers/urdf_reader.hpp"

namespace armtune {
namespace {

using ::testing::HasSubstr;

const char* kInertial =
    R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
const char* kLimit = R"(<limit lower="-1" upper="1" effort="5" velocity="2"/>)";

std::string link(const std::string& name, const std::string& inside = kInertial) {
  return "<link name=\"" + name + "\">" + inside + "</link>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra = kLimit) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/>" + extra + "</joint>";
}

std::string robot(const std::string& body) { return "<robot name=\"bad\">" + body + "</robot>"; }

// A two-joint chain base -> a -> b, with `extra` elements appended inside <robot>.
std::string chain(const std::string& extra = "") {
  return robot("<link name=\"base\"/>" + link("a") + link("b") + joint("ja", "revolute", "base", "a") +
               joint("jb", "revolute", "a", "b") + extra);
}

// The message of the ConfigError that reading `xml` throws (empty if it does not throw).
std::string refusal(const std::string& xml, const std::string& side_toml = "") {
  std::shared_ptr<ConfigDoc> doc = ConfigDoc::parse(side_toml, "exp.toml");
  try {
    parse_urdf_arm(xml, "arm.urdf", doc->root().child_optional("urdf"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_refused(const std::string& message, const std::vector<std::string>& parts) {
  ASSERT_FALSE(message.empty()) << "accepted";
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;  // one line
  for (const std::string& p : parts) EXPECT_THAT(message, HasSubstr(p));
}

TEST(UrdfRefusals, TheValidChainIsAccepted) {
  EXPECT_EQ(refusal(chain()), "");
  EXPECT_EQ(parse_urdf_arm(chain(), "arm.urdf", std::nullopt).dof(), 2);
}

TEST(UrdfRefusals, UnreadableOrIllFormedFiles) {
  try {
    load_urdf_arm("/nonexistent/arm.urdf", std::nullopt);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    expect_refused(e.what(), {"/nonexistent/arm.urdf", "no such file"});
  }
  expect_refused(refusal("<robot name=\"x\"><link name=\"a\">"), {"arm.urdf: not a valid URDF (urdfdom: "});
  expect_refused(refusal("not xml"), {"arm.urdf: not a valid URDF (urdfdom: "});
  // urdfdom's own complaint is passed on: a revolute joint without <limit>
  expect_refused(refusal(robot("<link name=\"base\"/>" + link("a") + joint("ja", "revolute", "base", "a", ""))),
                 {"arm.urdf", "ja", "limits"});
  // an <inertial> without mass: urdfdom logs it but still returns a model
  expect_refused(refusal(robot("<link name=\"base\"/>" +
                               link("a",
                                    "<inertial><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" "
                                    "iyz=\"0\"/></inertial>") +
                               joint("ja", "revolute", "base", "a"))),
                 {"arm.urdf", "mass"});
}

TEST(UrdfRefusals, BranchingTrees) {
  expect_refused(refusal(chain(link("c") + joint("jc", "revolute", "a", "c"))),
                 {"arm.urdf", "'jb'", "'jc'", "link 'a'", "serial chain"});
  // a branch through a fixed joint is a branch of the same rigid body
  expect_refused(
      refusal(chain(link("f") + link("c") + joint("jf", "fixed", "a", "f", "") + joint("jc", "continuous", "f", "c"))),
      {"'jb'", "'jc'", "link 'a'"});
}

TEST(UrdfRefusals, JointTypesOtherThanRevoluteContinuousFixed) {
  for (const char* type : {"prismatic", "floating", "planar"}) {
    expect_refused(refusal(chain(link("c") + joint("jx", type, "b", "c"))), {"arm.urdf", "joint 'jx'", type});
  }
  expect_refused(
      refusal(chain(link("c") + joint("jm", "revolute", "b", "c", std::string(kLimit) + "<mimic joint=\"jb\"/>"))),
      {"arm.urdf", "joint 'jm'", "<mimic>"});
}

TEST(UrdfRefusals, MissingOrNonPhysicalInertials) {
  expect_refused(refusal(robot("<link name=\"base\"/>" + link("a", "") + joint("ja", "revolute", "base", "a"))),
                 {"arm.urdf", "link 'a'", "joint 'ja'", "no <inertial>"});
  const std::string triangle =
      R"(<inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial>)";
  expect_refused(refusal(robot("<link name=\"base\"/>" + link("a", triangle) + joint("ja", "revolute", "base", "a"))),
                 {"arm.urdf", "link 'a' <inertial>", "triangle inequality"});
  const std::string negative =
      R"(<inertial><mass value="1"/><inertia ixx="-0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
  expect_refused(refusal(robot("<link name=\"base\"/>" + link("a", negative) + joint("ja", "revolute", "base", "a"))),
                 {"link 'a' <inertial>", "positive definite"});
  const std::string massless =
      R"(<inertial><mass value="0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>)";
  // also on a link folded in through a fixed joint
  expect_refused(refusal(chain(link("f", massless) + joint("jf", "fixed", "b", "f", ""))),
                 {"link 'f' <inertial> mass", "> 0"});
}

TEST(UrdfRefusals, AxesLimitsAndDynamics) {
  expect_refused(refusal(robot("<link name=\"base\"/>" + link("a") +
                               joint("ja", "revolute", "base", "a", std::string(kLimit) + "<axis xyz=\"0 0 0\"/>"))),
                 {"arm.urdf", "joint 'ja'", "<axis>"});
  const std::string continuous =
      robot("<link name=\"base\"/>" + link("a") + joint("ja", "continuous", "base", "a", ""));
  expect_refused(refusal(continuous), {"arm.urdf", "joint 'ja'", "<limit effort velocity>", "urdf.limits"});
  EXPECT_EQ(refusal(continuous, "[urdf.limits]\neffort = 3.0\nvelocity = 1.0\n"), "");  // the side table fills in
  expect_refused(refusal(robot("<link name=\"base\"/>" + link("a") +
                               joint("ja", "revolute", "base", "a", R"(<limit effort="0" velocity="1"/>)"))),
                 {"joint 'ja'", "effort = 0", "> 0"});
  expect_refused(
      refusal(robot("<link name=\"base\"/>" + link("a") +
                    joint("ja", "revolute", "base", "a", std::string(kLimit) + "<dynamics damping=\"-0.1\"/>"))),
      {"joint 'ja'", "<dynamics> damping"});
  expect_refused(
      refusal(robot("<link name=\"base\"/>" + link("a") +
                    joint("ja", "revolute", "base", "a", R"(<limit lower="1" upper="-1" effort="1" velocity="1"/>)"))),
      {"joint 'ja'", "lower must be <= upper"});
  expect_refused(refusal(robot("<link name=\"base\"/>" + link("a") + joint("ja", "fixed", "base", "a", ""))),
                 {"arm.urdf", "no revolute or continuous joint"});
}

TEST(UrdfRefusals, SideTableValuesAreValidatedAndNamed) {
  expect_refused(refusal(chain(), "[urdf.friction]\nsmoothing = -1.0\n"), {"exp.toml", "urdf.friction.smoothing"});
  expect_refused(refusal(chain(), "[urdf]\ngravity = [0.0, -9.81]\n"), {"exp.toml", "urdf.gravity", "3"});
  expect_refused(refusal(chain(), "[urdf]\narmature = [0.1, 0.2, 0.3]\n"), {"exp.toml", "urdf.armature"});
  expect_refused(refusal(chain(), "[urdf.limits]\nvelocity = 0.0\n"), {"exp.toml", "urdf.limits.velocity"});
  expect_refused(refusal(chain(), "[urdf]\nroot_link = \"nowhere\"\n"), {"exp.toml", "urdf.root_link", "nowhere"});
  expect_refused(refusal(chain(), "[urdf]\ntip_link = \"a\"\n"),
                 {"exp.toml", "urdf.tip_link", "not rigidly attached", "'b'"});
  // a root below the URDF's root: the links above it are not part of the arm
  EXPECT_EQ(parse_urdf_arm(chain(), "arm.urdf",
                           ConfigDoc::parse("[urdf]\nroot_link = \"a\"\n", "exp.toml")->root().child_optional("urdf"))
                .dof(),
            1);
}

// --set on a URDF arm addresses its side table (arm_loader.hpp's load_arm).
TEST(UrdfRefusals, SetOverridesOnAUrdfArmAreTheSideTable) {
  const std::string ur3 = std::string(ARMTUNE_SOURCE_DIR) + "/configs/arms/ur3.urdf";
  EXPECT_EQ(load_arm(ur3, {"gravity=[0.0, 0.0, -1.62]"}).gravity.z(), -1.62);
  try {
    load_arm(ur3, {"friction.smoothing=0"});
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    expect_refused(e.what(), {"ur3.urdf", "friction.smoothing", "--set"});
  }
  EXPECT_THROW(load_arm(ur3, {"gravty=[0.0, 0.0, -1.62]"}), ConfigError);  // unknown key
}

}  // namespace
}  // namespace armtune
