// The armtune command line (issues 2–3), run as a separate process: `dynamics --json` against
// the dynamics computed in this process; bad --set values exit with code 2, name the key and
// write nothing; `simulate` writes timeseries.csv and record.json with the documented columns
// and keys; `simulate --params` changes the recorded parameters; `compare` writes compare.csv and
// one record per scheme. Short horizons on the analytic plant keep this fast.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "arm_fixtures.hpp"
#include "cli_helpers.hpp"
#include "armtune/plants/readers/arm_reader.hpp"
#include "armtune/plants/dynamics.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSource = ARMTUNE_SOURCE_DIR;
const std::string kDefault = kSource + "/configs/default.toml";
const std::string kArm = kSource + "/configs/arms/ur3.toml";
// 2.5 s on the analytic plant, steady state from 1 s.
const std::string kShort = " --plant analytic --set scenario.horizon=2.5 --set metrics.t_ss=1";

// One scratch directory for the whole program, removed at the end.
[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_ctl_cli_");

// ============================================================================ dynamics

TEST(CliDynamics, JsonHasTheModelAndEqualsTheDynamicsComputedHere) {
  const std::string q = "0.1,-0.5,0.3,0.2,-0.1,0.4", dq = "0.5,-0.2,0.1,0.3,-0.4,0.2", ddq = "1,0.5,-0.5,2,-1,0.3";
  const test::CliOutput o =
      test::run_cli("dynamics --arm '" + kArm + "' --q " + q + " --dq " + dq + " --ddq " + ddq + " --json", "dyn");
  ASSERT_EQ(o.code, 0) << o.err;
  const json j = json::parse(o.out);
  for (const char* key : {"model", "q", "dq", "M", "c", "g", "tau"}) ASSERT_TRUE(j.contains(key)) << key;
  ASSERT_EQ(j["model"]["gravity"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["model"]["gravity"][2].get<double>(), -9.81);
  ASSERT_EQ(j["model"]["links"].size(), 6u);

  const ArmModel arm = load_arm(kArm);
  const ArmModel fixture = test::ur3_nominal();  // method.md §1.1's UR3 numbers, typed in independently
  for (std::size_t i = 0; i < 6; ++i) {
    const json& l = j["model"]["links"][i];
    for (const char* key : {"d", "a", "alpha", "theta_offset", "mass", "com", "inertia"})
      ASSERT_TRUE(l.contains(key)) << "link " << i << " " << key;
    EXPECT_NEAR(l["d"].get<double>(), fixture.dh[i].d, 1e-12);
    EXPECT_NEAR(l["a"].get<double>(), fixture.dh[i].a, 1e-12);
    EXPECT_NEAR(l["alpha"].get<double>(), fixture.dh[i].alpha, 1e-12);
    EXPECT_NEAR(l["mass"].get<double>(), fixture.links[i].mass, 1e-12);
    ASSERT_EQ(l["com"].size(), 3u);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(l["com"][k].get<double>(), fixture.links[i].com[k], 1e-12);
    ASSERT_EQ(l["inertia"].size(), 6u);  // Ixx, Iyy, Izz, Ixy, Ixz, Iyz
    const Eigen::Matrix3d& I = fixture.links[i].inertia;
    const double expected[6] = {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)};
    for (int k = 0; k < 6; ++k) EXPECT_NEAR(l["inertia"][k].get<double>(), expected[k], 1e-9);
  }

  const auto vec = [](const json& a) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
    for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = a[i].get<double>();
    return v;
  };
  const Eigen::VectorXd qv = vec(j["q"]), dqv = vec(j["dq"]), ddqv = vec(j["ddq"]);
  ASSERT_EQ(qv.size(), 6);
  EXPECT_DOUBLE_EQ(qv[1], -0.5);
  EXPECT_DOUBLE_EQ(dqv[4], -0.4);
  ArmData data(arm);
  const Eigen::MatrixXd M = mass_matrix(arm, data, qv);
  const Eigen::MatrixXd C = coriolis_matrix(arm, data, qv, dqv);
  const Eigen::VectorXd g = gravity(arm, data, qv);
  const Eigen::VectorXd tau = inverse_dynamics(arm, data, qv, dqv, ddqv);
  ASSERT_EQ(j["M"].size(), 6u);
  Eigen::MatrixXd Mj(6, 6);
  for (int r = 0; r < 6; ++r) {
    ASSERT_EQ(j["M"][r].size(), 6u);
    for (int c = 0; c < 6; ++c) {
      Mj(r, c) = j["M"][r][c].get<double>();
      EXPECT_NEAR(Mj(r, c), M(r, c), 1e-12 * (1.0 + std::abs(M(r, c))));
    }
  }
  const Eigen::VectorXd cj = vec(j["c"]), gj = vec(j["g"]), tj = vec(j["tau"]);
  const Eigen::VectorXd Cdq = C * dqv;
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(cj[i], Cdq[i], 1e-10 * (1.0 + std::abs(Cdq[i]))) << "c = C(q,dq) dq, joint " << i;
    EXPECT_NEAR(gj[i], g[i], 1e-12 * (1.0 + std::abs(g[i])));
    EXPECT_NEAR(tj[i], tau[i], 1e-12 * (1.0 + std::abs(tau[i])));
  }
  // The printed numbers are consistent among themselves: tau = M ddq + c + g (method.md §1.5).
  const Eigen::VectorXd sum = Mj * ddqv + cj + gj;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(tj[i], sum[i], 1e-10 * (1.0 + std::abs(sum[i])));
}

// The revision in `--version` (and in every record's versions.git_revision) is the source tree's
// HEAD at build time, not at configure time: a binary rebuilt after a commit names the new commit.
TEST(CliVersion, NamesTheRevisionTheBinaryWasBuiltFrom) {
  const test::CliOutput head = test::run_shell("git -C '" + kSource + "' rev-parse --short=12 HEAD", "git_head");
  if (head.code != 0 || head.out.size() < 12) GTEST_SKIP() << "the source tree is not a git checkout";
  const std::string rev = head.out.substr(0, 12);
  const test::CliOutput v = test::run_cli("--version", "version");
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.out.find("(" + rev), std::string::npos)
      << v.out << " does not name HEAD " << rev << " (a binary built before the last commit: rebuild)";
}

TEST(CliDynamics, BadInputExitsWithCode2) {
  test::CliOutput o = test::run_cli("dynamics --arm '" + kArm + "' --q 0.1,0.2 --json", "dyn_short_q");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("--q"), std::string::npos) << o.err;
  EXPECT_TRUE(o.out.empty()) << o.out;
  o = test::run_cli("dynamics --arm '" + kArm + "' --q 0,0,0,0,0,0 --set 'link=3' --json", "dyn_bad_set");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("link"), std::string::npos) << o.err;
  o = test::run_cli("dynamics --arm '" + kArm + "' --q 0,0,0,0,0,0 --set 'gravity=[0.0, 0.0]'", "dyn_bad_gravity");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("gravity"), std::string::npos) << o.err;
}

// ============================================================================ bad --set

TEST(CliErrors, BadSetExitsWithCode2NamingTheKeyAndWritesNothing) {
  struct Case {
    std::string command, set, key;
  };
  const std::vector<Case> cases = {
      {"simulate", "controllers.rbf-iitsmc.mu=1.5", "controllers.rbf-iitsmc.mu"},
      {"simulate", "controllers.rbf-iitsmc.eta=[1,2,3,4,5]", "controllers.rbf-iitsmc.eta"},
      {"simulate", "scenario.horizon=nan", "scenario.horizon"},
      {"simulate", "scenario.bogus=1", "scenario.bogus"},
      {"simulate", "scenario.control_period=1.5e-4", "scenario.control_period"},
      {"compare", "controllers.itsmc.Phi=0", "controllers.itsmc.Phi"},
      {"compare", "cost.penalty=1.0", "cost.penalty"},
  };
  int i = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.command + " --set " + c.set);
    const fs::path out = test::scratch_dir() / ("bad_out_" + std::to_string(i));
    const test::CliOutput o = test::run_cli(
        c.command + " --config '" + kDefault + "'" + kShort + " --set '" + c.set + "' --out '" + out.string() + "'",
        "bad_set_" + std::to_string(i));
    ++i;
    EXPECT_EQ(o.code, 2) << o.err;
    EXPECT_NE(o.err.find(c.key), std::string::npos) << o.err;
    EXPECT_NE(o.err.find(kDefault), std::string::npos) << "the file should be named: " << o.err;
    EXPECT_FALSE(fs::exists(out)) << out;
  }
  // an unknown command-line option is a usage error, also code 2
  const test::CliOutput o = test::run_cli("simulate --config '" + kDefault + "' --no-such-option", "bad_option");
  EXPECT_EQ(o.code, 2);
}

// ============================================================================ simulate

std::vector<std::string> expected_header() {
  std::vector<std::string> h = {"t"};
  for (const char* name : {"q", "dq", "qref", "e", "tau", "s"})
    for (int i = 1; i <= 6; ++i) h.push_back(name + std::to_string(i));
  return h;
}

const std::vector<std::string> kJointKeys = {"mae_ss",      "max_abs_e",      "max_abs_e_ss",  "rms_e",
                                             "chatter_pp",  "torque_tv",      "max_abs_tau",   "saturated_time",
                                             "impact_peak", "recovery_time",  "settling_time", "overshoot"};

void expect_record(const json& rec, const std::string& what) {
  SCOPED_TRACE(what);
  for (const char* key : {"seed", "versions", "config", "metrics", "cost", "status"})
    ASSERT_TRUE(rec.contains(key)) << key;
  EXPECT_EQ(rec["status"], "ok");
  EXPECT_TRUE(rec["seed"].is_number_integer());
  EXPECT_TRUE(rec["versions"].is_object());
  EXPECT_TRUE(rec["versions"].contains("armtune"));
  EXPECT_DOUBLE_EQ(rec["config"]["scenario"]["horizon"].get<double>(), 2.5);  // as loaded, after --set
  const json& per = rec["metrics"]["per_joint"];
  ASSERT_EQ(per.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i)
    for (const std::string& k : kJointKeys) {
      ASSERT_TRUE(per[i].contains(k)) << "joint " << i + 1 << " " << k;
      EXPECT_TRUE(per[i][k].is_number()) << "joint " << i + 1 << " " << k;
    }
  const json& cost = rec["cost"];
  for (const char* k : {"J", "J_ss", "J_tv", "J_os", "J_ts"}) ASSERT_TRUE(cost.contains(k) && cost[k].is_number()) << k;
  // J = Σ w · term with the weights of the recorded config (method.md (6.1)).
  const json& w = rec["config"]["cost"];
  const double J = w["w_ss"].get<double>() * cost["J_ss"].get<double>() +
                   w["w_tv"].get<double>() * cost["J_tv"].get<double>() +
                   w["w_os"].get<double>() * cost["J_os"].get<double>() +
                   w["w_ts"].get<double>() * cost["J_ts"].get<double>();
  EXPECT_NEAR(cost["J"].get<double>(), J, 1e-9 * std::abs(J));
  // and the terms are those of the per-joint metrics (J_ss = Σ mae_ss (T − t_ss), J_tv = Σ tv, …)
  double J_ss = 0, J_tv = 0, J_os = 0, J_ts = 0;
  for (std::size_t i = 0; i < 6; ++i) {
    J_ss += per[i]["mae_ss"].get<double>() * (2.5 - 1.0);
    J_tv += per[i]["torque_tv"].get<double>();
    J_os += per[i]["overshoot"].get<double>();
    J_ts += per[i]["settling_time"].get<double>();
  }
  EXPECT_NEAR(cost["J_ss"].get<double>(), J_ss, 1e-9 * J_ss);
  EXPECT_NEAR(cost["J_tv"].get<double>(), J_tv, 1e-9 * J_tv);
  EXPECT_NEAR(cost["J_os"].get<double>(), J_os, 1e-9 * J_os + 1e-15);
  EXPECT_NEAR(cost["J_ts"].get<double>(), J_ts, 1e-9 * J_ts + 1e-15);
}

TEST(CliSimulate, WritesTheTimeSeriesAndTheRecord) {
  const fs::path out = test::scratch_dir() / "sim";
  const test::CliOutput o =
      test::run_cli("simulate --config '" + kDefault + "'" + kShort + " --out '" + out.string() + "'", "sim");
  ASSERT_EQ(o.code, 0) << o.err << o.out;
  const std::vector<std::string> lines = test::nonempty_lines(out / "timeseries.csv");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(test::split_csv(lines[0]), expected_header());
  EXPECT_EQ(lines[0], "t,q1,q2,q3,q4,q5,q6,dq1,dq2,dq3,dq4,dq5,dq6,qref1,qref2,qref3,qref4,qref5,qref6,"
                      "e1,e2,e3,e4,e5,e6,tau1,tau2,tau3,tau4,tau5,tau6,s1,s2,s3,s4,s5,s6");
  const json rec = test::read_json(out / "record.json");
  const int decimation = rec["config"]["output"]["decimation"].get<int>();
  // 2.5 s of 1e-4 s ticks, every decimation-th kept
  EXPECT_EQ(lines.size() - 1, static_cast<std::size_t>(25000 / decimation));
  double max_e = 0.0;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> f = test::split_csv(lines[r]);
    ASSERT_EQ(f.size(), 37u) << "row " << r;
    std::vector<double> v;
    for (const std::string& s : f) v.push_back(std::stod(s));
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << "row " << r;
    EXPECT_NEAR(v[0], static_cast<double>(r - 1) * decimation * 1e-4, 1e-6);
    for (int i = 0; i < 6; ++i) {
      EXPECT_NEAR(v[19 + i], v[1 + i] - v[13 + i], 1e-8) << "e = q - qref, row " << r;  // %.9g rounding
      max_e = std::max(max_e, std::abs(v[19 + i]));
    }
  }
  expect_record(rec, "simulate");
  EXPECT_EQ(rec["controller"], "rbf-iitsmc");
  EXPECT_EQ(rec["plant"], "analytic");
  // The CSV is a subset of the ticks the metrics saw.
  double rec_max_e = 0.0;
  for (const json& m : rec["metrics"]["per_joint"]) rec_max_e = std::max(rec_max_e, m["max_abs_e"].get<double>());
  EXPECT_LE(max_e, rec_max_e * (1.0 + 1e-8));
  EXPECT_GT(max_e, 0.5 * rec_max_e);
  ASSERT_TRUE(rec.contains("parameters"));
  ASSERT_EQ(rec["parameters"]["kp"].size(), 6u);
  EXPECT_DOUBLE_EQ(rec["parameters"]["kp"][0].get<double>(), 20.0);  // the config's hand-set value
}

TEST(CliSimulate, ParamsFileChangesTheRecordedParameters) {
  const fs::path p = test::scratch_dir() / "best_params.toml";
  std::ofstream(p) << "law = \"rbf-iitsmc\"\nkp = 25.0\nki = 35.0\nmu = 0.6\n"
                      "eta = [40.0, 40.0, 40.0, 120.0, 120.0, 600.0]\ngamma = 20.0\n"
                      "[meta]\noptimizer = \"aspso\"\n";
  const fs::path out = test::scratch_dir() / "sim_params";
  const test::CliOutput o = test::run_cli(
      "simulate --config '" + kDefault + "'" + kShort + " --params '" + p.string() + "' --out '" + out.string() + "'",
      "sim_params");
  ASSERT_EQ(o.code, 0) << o.err << o.out;
  const json rec = test::read_json(out / "record.json");
  expect_record(rec, "simulate --params");
  const json& par = rec["parameters"];
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(par["kp"][i].get<double>(), 25.0);
    EXPECT_DOUBLE_EQ(par["ki"][i].get<double>(), 35.0);
    EXPECT_DOUBLE_EQ(par["gamma"][i].get<double>(), 20.0);
    EXPECT_DOUBLE_EQ(par["K"][i].get<double>(), 10.0);  // not in the params file
  }
  EXPECT_DOUBLE_EQ(par["eta"][5].get<double>(), 600.0);
  EXPECT_DOUBLE_EQ(par["mu"].get<double>(), 0.6);
  EXPECT_NE(rec["params_file"].get<std::string>().find("best_params.toml"), std::string::npos);
  // The parameters reached the controller: the run differs from the hand-set one.
  const fs::path base = test::scratch_dir() / "sim_base";
  const test::CliOutput b =
      test::run_cli("simulate --config '" + kDefault + "'" + kShort + " --out '" + base.string() + "'", "sim_base");
  ASSERT_EQ(b.code, 0) << b.err;
  const json rb = test::read_json(base / "record.json");
  EXPECT_NE(rb["cost"]["J"].get<double>(), rec["cost"]["J"].get<double>());

  // A params file with a bad value: code 2, the params file named, nothing written.
  const fs::path bad = test::scratch_dir() / "bad_params.toml";
  std::ofstream(bad) << "law = \"rbf-iitsmc\"\nmu = 1.5\n";
  const fs::path bad_out = test::scratch_dir() / "sim_bad_params";
  const test::CliOutput e = test::run_cli("simulate --config '" + kDefault + "'" + kShort + " --params '" +
                                              bad.string() + "' --out '" + bad_out.string() + "'",
                                          "sim_bad_params");
  EXPECT_EQ(e.code, 2);
  EXPECT_NE(e.err.find(bad.string()), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("mu"), std::string::npos) << e.err;
  EXPECT_FALSE(fs::exists(bad_out));
}

// ============================================================================ compare

TEST(CliCompare, WritesTheTableAndOneRecordPerScheme) {
  const fs::path p = test::scratch_dir() / "tuned_params.toml";
  std::ofstream(p) << "law = \"rbf-iitsmc\"\nkp = 30.0\n";
  const fs::path out = test::scratch_dir() / "cmp";
  const test::CliOutput o = test::run_cli("compare --config '" + kDefault + "'" + kShort + " --threads 2 --params '" +
                                              p.string() + "' --out '" + out.string() + "'",
                                          "cmp");
  ASSERT_EQ(o.code, 0) << o.err << o.out;
  const std::vector<std::string> lines = test::nonempty_lines(out / "compare.csv");
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "scheme,joint,mae_ss,chatter_pp,recovery_time");
  const std::vector<std::string> schemes = {"itsmc", "st-itsmc", "rbf-iitsmc", "tuned"};
  ASSERT_EQ(lines.size(), 1 + schemes.size() * 6);
  std::set<std::string> seen;
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> f = test::split_csv(lines[r]);
    ASSERT_EQ(f.size(), 5u) << lines[r];
    seen.insert(f[0]);
    const int joint = std::stoi(f[1]);
    ASSERT_GE(joint, 1);
    ASSERT_LE(joint, 6);
    // the table's numbers are the scheme's record's
    const json rec = test::read_json(out / f[0] / "record.json");
    const json& m = rec["metrics"]["per_joint"][joint - 1];
    EXPECT_NEAR(std::stod(f[2]), m["mae_ss"].get<double>(), 1e-8 * m["mae_ss"].get<double>()) << lines[r];
    EXPECT_NEAR(std::stod(f[3]), m["chatter_pp"].get<double>(), 1e-8 * m["chatter_pp"].get<double>() + 1e-300)
        << lines[r];
    EXPECT_NEAR(std::stod(f[4]), m["recovery_time"].get<double>(), 1e-8) << lines[r];
  }
  EXPECT_EQ(seen, std::set<std::string>(schemes.begin(), schemes.end()));
  for (const std::string& s : schemes) {
    SCOPED_TRACE(s);
    ASSERT_TRUE(fs::exists(out / s / "record.json"));
    ASSERT_TRUE(fs::exists(out / s / "timeseries.csv"));
    const json rec = test::read_json(out / s / "record.json");
    EXPECT_EQ(rec["scheme"], s);
    expect_record(rec, "compare " + s);
  }
  EXPECT_EQ(test::read_json(out / "itsmc" / "record.json")["controller"], "itsmc");
  EXPECT_EQ(test::read_json(out / "st-itsmc" / "record.json")["controller"], "st-itsmc");
  EXPECT_EQ(test::read_json(out / "tuned" / "record.json")["controller"], "rbf-iitsmc");
  // the tuned scheme ran with its parameters: its record's config holds them
  EXPECT_DOUBLE_EQ(
      test::read_json(out / "tuned" / "record.json")["config"]["controllers"]["rbf-iitsmc"]["kp"].get<double>(), 30.0);
  EXPECT_TRUE(fs::exists(out / "compare.md"));
}

}  // namespace
}  // namespace armtune
