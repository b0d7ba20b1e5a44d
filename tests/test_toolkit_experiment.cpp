// Experiment config validation (method.md §4.5, issue 2): every bad value stops with one message that
// names the file, the dotted key and what is allowed; unknown keys (top-level and nested) are
// rejected; parameter files are checked against the law and their errors name the params file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;

std::string config_path(const std::string& name) { return std::string(ARMTUNE_SOURCE_DIR) + "/configs/" + name; }

// Loads like the CLI does (experiment, then the other modules' sections, then unknown keys).
Experiment load_full(const std::string& path, LoadOptions lo) {
  lo.check_unknown = false;
  Experiment x = load_experiment(path, lo);
  ConfigNode root = x.doc->root();
  // [tuning] belongs to the optimisers module and [sweep_boundary] to analysis, which a toolkit
  // test does not link (the CLI reads them, then checks unknown keys over the whole file).
  for (const char* table : {"tuning", "sweep_boundary"})
    if (root.has(table)) root.mark_used(table);
  x.doc->check_unknown();
  return x;
}

// The ConfigError's message of loading `path` with --set `sets`, or "" when it loads.
std::string error_of(const std::string& path, const std::vector<std::string>& sets, LoadOptions lo = {}) {
  lo.overrides = sets;
  try {
    load_full(path, lo);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// One message (one line) naming the file, the key and every fragment of the allowed range.
void expect_message(const std::string& msg, const std::string& file, const std::string& key,
                    const std::vector<std::string>& allowed) {
  ASSERT_FALSE(msg.empty()) << "the bad value of " << key << " was accepted";
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_EQ(msg.rfind(file + ": ", 0), 0u) << "should start with the file: " << msg;
  EXPECT_NE(msg.find(key), std::string::npos) << "should name " << key << ": " << msg;
  for (const std::string& a : allowed) EXPECT_NE(msg.find(a), std::string::npos) << "should say " << a << ": " << msg;
}

// A scratch directory, removed afterwards.
class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("armtune_ctl_experiment_" + std::to_string(::getpid()))) {
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  fs::path path_;
};

TEST(ExperimentConfig, ShippedConfigsLoad) {
  for (const char* name : {"paper.toml", "default.toml", "multisine.toml", "practical.toml"}) {
    SCOPED_TRACE(name);
    Experiment x;
    ASSERT_NO_THROW(x = load_full(config_path(name), {}));
    EXPECT_EQ(x.nominal.dof(), 6);
    EXPECT_EQ(x.controllers.size(), 4u);
    EXPECT_NO_THROW(validate(x.selected(), 6));
    EXPECT_GT(x.cost.penalty, x.cost.ceiling);
  }
  const Experiment p = load_full(config_path("practical.toml"), {});
  EXPECT_TRUE(p.scenario.practical.saturation);
  EXPECT_EQ(p.scenario.practical.delay_ticks, 1);
  EXPECT_DOUBLE_EQ(p.scenario.control_period, 1e-3);
}

TEST(ExperimentConfig, OutOfRangeControllerValues) {
  const std::string f = config_path("default.toml");
  expect_message(error_of(f, {"controllers.rbf-iitsmc.mu=1.5"}), f, "controllers.rbf-iitsmc.mu", {"1.5", "(0, 1)"});
  expect_message(error_of(f, {"controllers.rbf-iitsmc.delta=0"}), f, "controllers.rbf-iitsmc.delta", {"> 0"});
  expect_message(error_of(f, {"controllers.rbf-iitsmc.alpha=1.0"}), f, "controllers.rbf-iitsmc.alpha", {"(0, 1)"});
  expect_message(error_of(f, {"controllers.itsmc.Phi=-0.05"}), f, "controllers.itsmc.Phi", {"> 0"});
  expect_message(error_of(f, {"controllers.st-itsmc.k2=-3"}), f, "controllers.st-itsmc.k2", {">= 0"});
  expect_message(error_of(f, {"controllers.rbf-iitsmc.eta=[30, 30, 30, 100, -1, 500]"}), f,
                 "controllers.rbf-iitsmc.eta[4]", {">= 0"});
  expect_message(error_of(f, {"controllers.rbf-iitsmc.fractional.order=0"}), f,
                 "controllers.rbf-iitsmc.fractional.order", {"[1, 50]"});
  expect_message(error_of(f, {"controllers.rbf-iitsmc.fractional.method=\"euler\""}), f,
                 "controllers.rbf-iitsmc.fractional.method", {"oustaloup", "grunwald_letnikov"});
}

TEST(ExperimentConfig, NanIsRejected) {
  const std::string f = config_path("default.toml");
  expect_message(error_of(f, {"controllers.rbf-iitsmc.kp=nan"}), f, "controllers.rbf-iitsmc.kp", {">= 0"});
  expect_message(error_of(f, {"controllers.itsmc.alpha=nan"}), f, "controllers.itsmc.alpha", {"(0, 1)"});
  expect_message(error_of(f, {"scenario.horizon=nan"}), f, "scenario.horizon", {"> 0"});
  expect_message(error_of(f, {"scenario.initial_error=nan"}), f, "scenario.initial_error", {"finite"});
  expect_message(error_of(f, {"cost.w_ss=inf"}), f, "cost.w_ss", {">= 0"});
}

TEST(ExperimentConfig, UnknownKeys) {
  const std::string f = config_path("default.toml");
  expect_message(error_of(f, {"bogus=1"}), f, "bogus", {"unknown key"});
  expect_message(error_of(f, {"controllers.rbf-iitsmc.bogus=1"}), f, "controllers.rbf-iitsmc.bogus", {"unknown key"});
  expect_message(error_of(f, {"scenario.reference.phasee=0.5"}), f, "scenario.reference.phasee", {"unknown key"});
  expect_message(error_of(f, {"metrics.tss=1.0"}), f, "metrics.tss", {"unknown key"});
  // In a file, not from --set: the message names that file.
  TempDir dir;
  const std::string g = dir.write("typo.toml", "base = \"" + config_path("paper.toml") + "\"\narm = \"" +
                                                   config_path("arms/ur3.toml") + "\"\n[scenario]\nhorrizon = 3.0\n");
  expect_message(error_of(g, {}), g, "scenario.horrizon", {"unknown key"});
  // A params file's unknown key is named too (see ParamsFile*).
}

TEST(ExperimentConfig, WrongArrayLength) {
  const std::string f = config_path("default.toml");
  expect_message(error_of(f, {"controllers.rbf-iitsmc.eta=[30, 30, 30, 100, 100]"}), f, "controllers.rbf-iitsmc.eta",
                 {"has 5 values", "6"});
  expect_message(error_of(f, {"scenario.initial_error=[0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]"}), f,
                 "scenario.initial_error", {"has 7 values", "6"});
  expect_message(error_of(f, {"scenario.disturbance.amplitude=[1.0, 1.0]"}), f, "scenario.disturbance.amplitude",
                 {"has 2 values"});
}

TEST(ExperimentConfig, ControlPeriodMustBeAMultipleOfThePlantStep) {
  const std::string f = config_path("default.toml");
  expect_message(error_of(f, {"scenario.control_period=1.5e-4"}), f, "scenario.control_period",
                 {"multiple", "plant.step"});
  expect_message(error_of(f, {"scenario.control_period=5e-5"}), f, "scenario.control_period", {"multiple"});
  // whole multiples load
  EXPECT_EQ(error_of(f, {"scenario.control_period=3e-4"}), "");
  EXPECT_EQ(error_of(f, {"scenario.control_period=1e-3", "plant.step=5e-4"}), "");
}

TEST(ExperimentConfig, CostPenaltyAndOtherCrossChecks) {
  const std::string f = config_path("default.toml");
  expect_message(error_of(f, {"cost.penalty=10.0"}), f, "cost.penalty", {">= cost.ceiling"});
  expect_message(error_of(f, {"cost.ceiling=0"}), f, "cost.ceiling", {"> 0"});
  expect_message(error_of(f, {"metrics.t_ss=30.0"}), f, "metrics.t_ss", {"scenario.horizon"});
  expect_message(error_of(f, {"plant.kind=\"mujoco\""}), f, "plant.kind", {"analytic", "ode"});
  expect_message(error_of(f, {"plant.integrator=\"euler\""}), f, "plant.integrator", {"ode3", "rk4"});
}

TEST(ExperimentConfig, UnknownControllerName) {
  const std::string f = config_path("default.toml");
  expect_message(error_of(f, {"controller=\"pid\""}), f, "controller", {"pid", "must be one of", "rbf-iitsmc"});
  // a [controllers.<name>] table of an unknown law
  expect_message(error_of(f, {"controllers.pid.kp=1.0"}), f, "controllers.pid", {"unknown controller law", "itsmc"});
  // --controller names it (a command-line value, not a file key)
  LoadOptions lo;
  lo.controller = "pid";
  const std::string m = error_of(f, {}, lo);
  ASSERT_FALSE(m.empty());
  EXPECT_NE(m.find("pid"), std::string::npos) << m;
  EXPECT_NE(m.find("st-itsmc"), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(ExperimentConfig, OverridesReachTheExperiment) {
  LoadOptions lo;
  lo.overrides = {"scenario.horizon=2.5", "controllers.rbf-iitsmc.kp=[1, 2, 3, 4, 5, 6]", "plant.kind=analytic",
                  "seed=7"};
  const Experiment x = load_full(config_path("default.toml"), lo);
  EXPECT_DOUBLE_EQ(x.scenario.horizon, 2.5);
  EXPECT_EQ(x.plant.kind, PlantKind::analytic);
  EXPECT_EQ(x.seed, 7u);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(std::get<RbfIitsmcParams>(x.selected().params).kp[i], i + 1.0);
  // the perturbation makes the true model heavier (+20 %)
  EXPECT_NEAR(x.true_model.links[1].mass, 1.2 * x.nominal.links[1].mass, 1e-12);
}

// ---------------------------------------------------------------------------- params files

TEST(ExperimentParamsFile, ValuesReplaceTheConfigs) {
  TempDir dir;
  const std::string p = dir.write("best.toml",
                                  "law = \"rbf-iitsmc\"\nkp = 25.0\nki = 40.0\nmu = 0.7\n"
                                  "eta = [40.0, 41.0, 42.0, 43.0, 44.0, 45.0]\ngamma = 12.0\n"
                                  "[meta]\noptimizer = \"aspso\"\nbest_cost = 12.5\n[meta.run]\nseed = 3\n");
  LoadOptions lo;
  lo.params_file = p;
  const Experiment x = load_full(config_path("default.toml"), lo);
  EXPECT_EQ(x.selected().law(), Law::rbf_iitsmc);
  const RbfIitsmcParams& s = std::get<RbfIitsmcParams>(x.selected().params);
  for (int i = 0; i < 6; ++i) {
    EXPECT_DOUBLE_EQ(s.kp[i], 25.0);
    EXPECT_DOUBLE_EQ(s.ki[i], 40.0);
    EXPECT_DOUBLE_EQ(s.eta[i], 40.0 + i);
    EXPECT_DOUBLE_EQ(s.gamma[i], 12.0);
    EXPECT_DOUBLE_EQ(s.K[i], 10.0);  // not in the params file: the config's
  }
  EXPECT_DOUBLE_EQ(s.mu, 0.7);
  EXPECT_DOUBLE_EQ(get_parameter(x.selected(), "mu", -1), 0.7);
}

TEST(ExperimentParamsFile, BadNamesAndValuesNameTheParamsFile) {
  TempDir dir;
  const std::string f = config_path("default.toml");
  struct Case {
    const char* text;
    const char* key;
    std::vector<std::string> allowed;
  };
  const Case cases[] = {
      {"law = \"rbf-iitsmc\"\nkpp = 25.0\n", "kpp", {"rbf-iitsmc", "kp", "gamma"}},
      {"kp = 25.0\nK1 = 3.0\n", "K1", {"not a parameter of rbf-iitsmc"}},
      {"law = \"rbf-iitsmc\"\nmu = 1.5\n", "mu", {"(0, 1)"}},
      {"delta = 0.0\n", "delta", {"> 0"}},
      {"kp = nan\n", "kp", {">= 0"}},
      {"eta = [1.0, 2.0, 3.0, 4.0, 5.0]\n", "eta", {"has 5 values", "6"}},
      {"gamma = -1.0\n", "gamma", {">= 0"}},
      {"law = \"itsmc\"\nK1 = 3.0\n", "law", {"itsmc", "rbf-iitsmc"}},
      {"law = \"pid\"\n", "law", {"must be one of"}},
  };
  int i = 0;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string p = dir.write("p" + std::to_string(i++) + ".toml", c.text);
    LoadOptions lo;
    lo.params_file = p;
    expect_message(error_of(f, {}, lo), p, c.key, c.allowed);
  }
  // a params file that does not exist is named
  LoadOptions lo;
  lo.params_file = (fs::temp_directory_path() / "armtune_ctl_no_such_params.toml").string();
  const std::string m = error_of(f, {}, lo);
  EXPECT_NE(m.find("armtune_ctl_no_such_params.toml"), std::string::npos) << m;
}

}  // namespace
}  // namespace armtune
