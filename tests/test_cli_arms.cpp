// The command line with URDF arms (issue 12): `dynamics --json` and `--set` on a URDF,
// `export-mjcf`, and experiments whose `arm` is a URDF (configs/ur3-urdf.toml, `--set arm=…`),
// which must run the same arm as the DH table; bad input stops with exit 2 and writes nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_helpers.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSource = ARMTUNE_SOURCE_DIR;
const std::string kUr3Urdf = kSource + "/configs/arms/ur3.urdf";
const std::string kUr3Toml = kSource + "/configs/arms/ur3.toml";
const std::string kState = " --q 0.1,-0.5,0.3,0.2,-0.1,0.4 --dq 0.5,-0.2,0.1,0.3,-0.4,0.2 --ddq 1,0.5,-0.5,2,-1,0.3";
// 1.5 s on the analytic plant, steady state from 0.5 s.
const std::string kShort = " --plant analytic --set scenario.horizon=1.5 --set metrics.t_ss=0.5";

[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_arms_cli_");

double max_rel(const json& a, const json& b) {
  double diff = 0.0, scale = 0.0;
  const auto walk = [&](const auto& self, const json& x, const json& y) -> void {
    if (x.is_array()) {
      ASSERT_EQ(x.size(), y.size());
      for (std::size_t i = 0; i < x.size(); ++i) self(self, x[i], y[i]);
      return;
    }
    diff = std::max(diff, std::abs(x.get<double>() - y.get<double>()));
    scale = std::max(scale, std::abs(y.get<double>()));
  };
  walk(walk, a, b);
  return diff / scale;
}

TEST(CliArms, DynamicsJsonOfTheUr3UrdfEqualsTheDhTable) {
  const test::CliOutput u = test::run_cli("dynamics --arm '" + kUr3Urdf + "'" + kState + " --json", "dyn_urdf");
  const test::CliOutput t = test::run_cli("dynamics --arm '" + kUr3Toml + "'" + kState + " --json", "dyn_toml");
  ASSERT_EQ(u.code, 0) << u.err;
  ASSERT_EQ(t.code, 0) << t.err;
  const json ju = json::parse(u.out), jt = json::parse(t.out);
  for (const char* key : {"M", "c", "g", "tau"}) EXPECT_LT(max_rel(ju[key], jt[key]), 1e-12) << key;
  // a URDF arm lists its joints (name, placement, axis) and named links instead of a DH table
  ASSERT_EQ(ju["model"]["joints"].size(), 6u);
  EXPECT_EQ(ju["model"]["joints"][1]["name"], "shoulder_lift_joint");
  EXPECT_DOUBLE_EQ(ju["model"]["joints"][1]["origin"][2].get<double>(), 0.1519);
  EXPECT_EQ(ju["model"]["links"][5]["name"], "wrist_3_link");
  EXPECT_FALSE(ju["model"]["links"][0].contains("alpha"));
  EXPECT_FALSE(jt["model"].contains("joints"));
}

TEST(CliArms, SetOnAUrdfArmAddressesItsSideTable) {
  const test::CliOutput moon = test::run_cli(
      "dynamics --arm '" + kUr3Urdf + "' --q 0,-1,0,0,0,0 --set 'gravity=[0.0, 0.0, -1.62]' --json", "moon");
  const test::CliOutput earth = test::run_cli("dynamics --arm '" + kUr3Urdf + "' --q 0,-1,0,0,0,0 --json", "earth");
  ASSERT_EQ(moon.code, 0) << moon.err;
  ASSERT_EQ(earth.code, 0) << earth.err;
  const double g_moon = json::parse(moon.out)["g"][1].get<double>(),
               g_earth = json::parse(earth.out)["g"][1].get<double>();
  EXPECT_NEAR(g_moon / g_earth, 1.62 / 9.81, 1e-12);
  const test::CliOutput bad = test::run_cli("dynamics --arm '" + kUr3Urdf + "' --q 0,0,0,0,0,0 --set gravty=1", "typo");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("gravty"), std::string::npos) << bad.err;
}

TEST(CliArms, ExportMjcfWritesTheArmAndRefusesBadInput) {
  for (const std::string& arm : {kUr3Urdf, kUr3Toml}) {
    const fs::path out = test::scratch_dir() / "export" / "arm.xml";
    fs::remove_all(out.parent_path());
    const test::CliOutput o = test::run_cli(
        "export-mjcf --arm '" + arm + "' --out '" + out.string() + "' --timestep 0.001 --integrator rk4", "mj");
    ASSERT_EQ(o.code, 0) << o.err;
    const std::string xml = test::read_text(out);
    EXPECT_NE(xml.find("<mujoco model=\"ur3\">"), std::string::npos);
    EXPECT_NE(xml.find("timestep=\"0.001\" integrator=\"RK4\""), std::string::npos);
    std::size_t joints = 0, motors = 0;
    for (std::size_t at = xml.find("<joint "); at != std::string::npos; at = xml.find("<joint ", at + 1)) ++joints;
    for (std::size_t at = xml.find("<motor "); at != std::string::npos; at = xml.find("<motor ", at + 1)) ++motors;
    EXPECT_EQ(joints, 6u);
    EXPECT_EQ(motors, 6u);
    EXPECT_NE(xml.find("<site name=\"tip\""), std::string::npos);
  }
  const fs::path out = test::scratch_dir() / "refused" / "arm.xml";
  const auto refused = [&](const std::string& args, const std::string& needle) {
    const test::CliOutput o = test::run_cli("export-mjcf --out '" + out.string() + "' " + args, "mj_bad");
    EXPECT_EQ(o.code, 2) << args;
    EXPECT_NE(o.err.find(needle), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out.parent_path())) << "written for " << args;
  };
  refused("--arm '" + kSource + "/tests/data/no_such_arm.urdf'", "no such file");
  refused("--arm '" + kUr3Urdf + "' --set friction.smoothing=-1", "friction.smoothing");
  refused("--arm '" + kUr3Urdf + "' --integrator implicit", "--integrator");
  refused("--arm '" + kUr3Urdf + "' --timestep -1", "--timestep");
}

// configs/ur3-urdf.toml is paper.toml with the UR3 read from its URDF: the same run to rounding.
TEST(CliArms, AnExperimentOnTheUr3UrdfRunsTheSameArmAsTheDhTable) {
  const fs::path a = test::scratch_dir() / "sim_urdf", b = test::scratch_dir() / "sim_toml",
                 c = test::scratch_dir() / "sim_set";
  const test::CliOutput u = test::run_cli(
      "simulate --config '" + kSource + "/configs/ur3-urdf.toml'" + kShort + " --out '" + a.string() + "'", "su");
  const test::CliOutput t = test::run_cli(
      "simulate --config '" + kSource + "/configs/paper.toml'" + kShort + " --out '" + b.string() + "'", "st");
  // --set arm=… is relative to the working directory
  const test::CliOutput s = test::run_cli("simulate --config '" + kSource + "/configs/paper.toml'" + kShort +
                                              " --set arm='" + kUr3Urdf + "' --out '" + c.string() + "'",
                                          "ss");
  ASSERT_EQ(u.code, 0) << u.err;
  ASSERT_EQ(t.code, 0) << t.err;
  ASSERT_EQ(s.code, 0) << s.err;
  const double Ju = test::read_json(a / "record.json")["cost"]["J"].get<double>();
  const double Jt = test::read_json(b / "record.json")["cost"]["J"].get<double>();
  const double Js = test::read_json(c / "record.json")["cost"]["J"].get<double>();
  EXPECT_NEAR(Ju / Jt, 1.0, 1e-12);
  EXPECT_NEAR(Js / Jt, 1.0, 1e-12);
  EXPECT_EQ(test::read_json(a / "record.json")["config"]["urdf"]["tip_link"], "flange");  // the side table as run
}

TEST(CliArms, SideTableMistakesInAnExperimentStopBeforeAnythingIsWritten) {
  const fs::path out = test::scratch_dir() / "never";
  const auto refused = [&](const std::string& args, const std::string& needle) {
    const test::CliOutput o = test::run_cli("simulate" + kShort + " --out '" + out.string() + "' " + args, "bad_side");
    EXPECT_EQ(o.code, 2) << args;
    EXPECT_NE(o.err.find(needle), std::string::npos) << o.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  };
  const std::string urdf_cfg = "--config '" + kSource + "/configs/ur3-urdf.toml'";
  refused(urdf_cfg + " --set urdf.friction.smoothing=0", "urdf.friction.smoothing");
  refused(urdf_cfg + " --set urdf.tip_lnk=flange", "urdf.tip_lnk");
  refused(urdf_cfg + " --set urdf.tip_link=shoulder_link", "not rigidly attached");
  // a side table next to a DH arm is a mistake, not ignored
  refused("--config '" + kSource + "/configs/paper.toml' --set urdf.tip_link=flange", "urdf");
}

}  // namespace
}  // namespace armtune
