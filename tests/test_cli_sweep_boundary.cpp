// `armtune sweep-boundary` as a user runs it (issue 6), on a 0.5 s analytic-plant scenario: the
// files and their keys, the documented swept values, and bad input → exit 2 with nothing written.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using armtune::test::CliOutput;
using armtune::test::fresh_temp_dir;
using armtune::test::run_cli_stdout;

std::string scratch(const std::string& name) { return fresh_temp_dir("armtune_test_sb_", name); }

const std::string kBase = std::string("sweep-boundary --config ") + ARMTUNE_SOURCE_DIR +
                          "/configs/paper.toml --plant analytic --set scenario.horizon=0.5 --set metrics.t_ss=0.2 "
                          "--set metrics.chatter_window=0.01 ";

TEST(CliSweepBoundary, WritesSweepFitsAndRecord) {
  const std::string dir = scratch("phi");
  const CliOutput run = run_cli_stdout(kBase + "--param Phi --points 3 --span 4 --threads 2 --out " + dir);
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("| k | multiplier |"), std::string::npos);
  for (const char* f : {"sweep.csv", "fit.json", "fit.md", "record.json"}) EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  // sweep.csv: 3 points × 6 joints, x_j = m·Φ_j with the configured Φ = 0.05 and m ∈ {1/4, 1, 4}.
  std::ifstream csv(dir + "/sweep.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("index,multiplier,joint,value,status,mae_ss,chatter_pp", 0), 0u);
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty()) continue;
    unsigned k = 0, joint = 0;
    double m = 0, x = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%u,%lf,%u,%lf", &k, &m, &joint, &x), 4) << line;
    EXPECT_NEAR(m, std::pow(4.0, static_cast<double>(k) - 1.0), 1e-12) << line;
    EXPECT_NEAR(x, 0.05 * m, 1e-12) << line;
    EXPECT_NE(line.find(",ok,"), std::string::npos) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 18);
  std::ifstream fj(dir + "/fit.json");
  const auto j = nlohmann::json::parse(fj);
  EXPECT_EQ(j["param"], "Phi");
  EXPECT_EQ(j["model"], "power");
  ASSERT_EQ(j["curves"].size(), 12u);  // 6 joints × {mae_ss, chatter_pp}
  for (const auto& c : j["curves"]) {
    EXPECT_TRUE(c.contains("ok"));
    if (c["ok"].get<bool>()) {
      for (const char* key : {"params", "std_errors", "r_squared", "residuals", "converged", "covariance"})
        EXPECT_TRUE(c.contains(key)) << key;
      EXPECT_EQ(c["residuals"].size(), 3u);
    } else {
      EXPECT_TRUE(c.contains("error"));  // 3 points for 3 parameters: reported, not a crash
    }
  }
  std::ifstream rj(dir + "/record.json");
  const auto r = nlohmann::json::parse(rj);
  EXPECT_EQ(r["command"], "sweep-boundary");
  EXPECT_EQ(r["settings"]["points"], 3);
  EXPECT_EQ(r["points"].size(), 3u);
  fs::remove_all(dir);
}

TEST(CliSweepBoundary, BadInputExitsTwoAndWritesNothing) {
  const std::string dir = scratch("bad");
  for (const char* bad :
       {"--param delta --controller itsmc", "--param Phi --span 1", "--param Phi --points 2",
        "--param delta --fit cubic", "--param delta --loss l1", "--param K",
        "--param delta --loss huber --loss-scale -1", "--param delta --set scenario.horizon=-1",
        "--param delta --threads -2", "--param delta --threads 5000",
        // the config's [sweep_boundary] values are validated like the flags
        "--param delta --set sweep_boundary.points=2", "--param delta --set sweep_boundary.fit.exponent_min=6",
        "--param delta --set sweep_boundary.fit.model=cubic"})
    EXPECT_EQ(run_cli_stdout(kBase + bad + " --out " + dir).code, 2) << bad;
  EXPECT_FALSE(fs::exists(dir));
}

}  // namespace
