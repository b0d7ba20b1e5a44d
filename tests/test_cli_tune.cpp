// armtune tune as a user runs it (issue 4): the files it writes, the recorded best J reproduced
// exactly by simulate --params, the same result at 1 and 2 threads, bad input rejected.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using namespace armtune::test;

namespace {
[[maybe_unused]] const auto* const kScratch = add_scratch_dir("armtune_cli_tune_");

const std::string kConfig = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";
const std::string kShort =
    " --plant analytic --set scenario.horizon=1.0 --set metrics.t_ss=0.5 --set tuning.aspso.swarm_size=6"
    " --set tuning.pso.swarm_size=6";

std::string tune_args(const std::string& out, const std::string& extra = "") {
  return "tune --config " + kConfig + kShort + " --budget 18 --seed 3 --out " + out + extra;
}
}  // namespace

TEST(CliTune, WritesParamsConvergenceAndRecordAndSimulateReproducesJ) {
  const CliOutput t = run_cli(tune_args("t1", " --threads 1"), "tune1");
  ASSERT_EQ(t.code, 0) << t.err;
  const fs::path d = scratch_dir() / "t1";
  for (const char* f : {"best_params.toml", "convergence.csv", "record.json"}) EXPECT_TRUE(fs::exists(d / f)) << f;
  const std::vector<std::string> conv = nonempty_lines(d / "convergence.csv");
  ASSERT_GE(conv.size(), 2u);
  EXPECT_EQ(conv[0], "iteration,evaluations,best,mean,diversity,state,w,c1,c2,mutated,wall_seconds");
  const nlohmann::json rec = read_json(d / "record.json");
  for (const char* k : {"config", "seed", "optimizer_settings", "best_theta", "best_J", "evaluations", "wall_seconds",
                        "best_run", "versions"})
    EXPECT_TRUE(rec.contains(k)) << k;
  EXPECT_EQ(rec["seed"], 3);
  EXPECT_EQ(rec["evaluations"], 18);
  EXPECT_EQ(rec["best_theta"].size(), 15u);
  EXPECT_TRUE(rec["best_theta"].contains("eta6"));
  const double best = rec["best_J"].get<double>();
  EXPECT_EQ(rec["best_run"]["cost"]["J"].get<double>(), best);

  // simulate with the written parameters gives the recorded J to the last bit
  const CliOutput s = run_cli("simulate --config " + kConfig + kShort + " --params t1/best_params.toml --out s1", "sim1");
  ASSERT_EQ(s.code, 0) << s.err;
  EXPECT_EQ(read_json(scratch_dir() / "s1" / "record.json")["cost"]["J"].get<double>(), best);

  // the same seed at 2 threads: identical convergence log (wall times aside) and best J
  const CliOutput t2 = run_cli(tune_args("t2", " --threads 2"), "tune2");
  ASSERT_EQ(t2.code, 0) << t2.err;
  EXPECT_EQ(read_json(scratch_dir() / "t2" / "record.json")["best_J"].get<double>(), best);
  const std::vector<std::string> conv2 = nonempty_lines(scratch_dir() / "t2" / "convergence.csv");
  ASSERT_EQ(conv2.size(), conv.size());
  for (std::size_t i = 1; i < conv.size(); ++i) {
    std::vector<std::string> a = split_csv(conv[i]), b = split_csv(conv2[i]);
    a.pop_back();  // wall_seconds
    b.pop_back();
    EXPECT_EQ(a, b) << i;
  }
}

TEST(CliTune, BadOptionsExitTwoAndWriteNothing) {
  for (const std::string extra : {" --optimizer simplex", " --set tuning.aspso.theta_hi=0.01", " --threads -1"}) {
    const CliOutput r = run_cli(tune_args("bad", extra), "bad");
    EXPECT_EQ(r.code, 2) << extra << ": " << r.err;
    EXPECT_FALSE(fs::exists(scratch_dir() / "bad")) << extra;
  }
}

TEST(CliTune, EveryOptimizerRunsAtTheSameBudget) {
  for (const std::string opt : {"pso", "nlopt:GN_CRS2_LM", "nlopt:GN_DIRECT_L"}) {
    const std::string dir = "o_" + std::to_string(std::hash<std::string>{}(opt) % 1000);
    const CliOutput r = run_cli(tune_args(dir, " --optimizer " + opt), "opt");
    ASSERT_EQ(r.code, 0) << opt << ": " << r.err;
    const nlohmann::json rec = read_json(scratch_dir() / dir / "record.json");
    EXPECT_LE(rec["evaluations"].get<int>(), 18) << opt;
    EXPECT_EQ(rec["optimizer_settings"]["optimizer"], opt);
  }
}
