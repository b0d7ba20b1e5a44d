// `armtune study` and `armtune sweep-weights` (issue 5), run as separate processes on a tiny
// problem (0.5 s on the analytic plant, swarms of 4, 8 evaluations per run): the files and
// columns; resume (a second run skips every finished run and writes a byte-identical
// summary.csv; a run whose record is missing is recomputed to the same result); seeds that
// depend on (seed_base, r) only — the same for every optimiser and thread count; a changed budget
// refused with exit code 2 and nothing overwritten; a bad [study] value rejected by every command;
// sweep-weights' five cases with the weights actually scaled in each case's record.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "armtune/analysis/study_summary.hpp"
#include "cli_helpers.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kSource = ARMTUNE_SOURCE_DIR;
const std::string kQuick = kSource + "/configs/study-quick.toml";
const std::string kTinyScenario =
    " --config '" + kQuick +
    "' --set tuning.aspso.swarm_size=4 --set tuning.pso.swarm_size=4 --set scenario.horizon=0.5 --set metrics.t_ss=0.2";
const std::string kTiny = kTinyScenario + " --budget 8";

[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_st_cli_");

// Every file under `dir` with its contents.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().string().find("/.armtune/") == std::string::npos)  // bookkeeping
      m[e.path().string()] = test::read_text(e.path());
  return m;
}

TEST(CliStudy, RunsResumesAndRefusesOtherSettings) {
  const fs::path d = test::scratch_dir() / "study";
  const std::string cmd = "study" + kTiny + " --optimizers aspso,pso --runs 2 --threads 2 --out '" + d.string() + "'";
  const test::CliOutput first = test::run_cli(cmd, "study1");
  ASSERT_EQ(first.code, 0) << first.err;
  for (const char* f : {".armtune/folder.json", "summary.csv", "summary.md"}) EXPECT_TRUE(fs::exists(d / f)) << f;
  for (const char* o : {"aspso", "pso"})
    for (const char* r : {"1", "2"})
      for (const char* f : {"record.json", "convergence.csv", "best_params.toml"})
        EXPECT_TRUE(fs::exists(d / "runs" / o / r / f)) << o << "/" << r << "/" << f;

  const std::string csv = test::read_text(d / "summary.csv");
  const std::vector<std::string> l = test::lines(csv);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0],
            "optimizer,runs,best,median,mean,std,q1,q3,iqr,worst,mae1_mean,mae1_std,evaluations_mean,"
            "p_value,p_method,a12");
  const std::vector<std::string> a = test::split_csv(l[1]), p = test::split_csv(l[2]);
  ASSERT_EQ(a.size(), 16u);
  ASSERT_EQ(p.size(), 16u);
  EXPECT_EQ(a[0], "aspso");
  EXPECT_EQ(a[1], "2");
  EXPECT_EQ(a[12], "8");                 // evaluations per run = the budget
  EXPECT_EQ(a[13] + a[14] + a[15], "");  // no test of ASPSO against itself
  EXPECT_EQ(p[0], "pso");
  EXPECT_TRUE(p[14] == "exact" || p[14] == "normal") << p[14];
  EXPECT_FALSE(p[13].empty());
  EXPECT_FALSE(p[15].empty());

  // Seeds: run r has the seed mix of (seed_base = 1 from the config, r) for both optimisers.
  for (std::size_t r = 1; r <= 2; ++r) {
    const json ra = test::read_json(d / "runs/aspso" / std::to_string(r) / "record.json");
    const json rp = test::read_json(d / "runs/pso" / std::to_string(r) / "record.json");
    EXPECT_EQ(ra["seed"].get<std::uint64_t>(), study_run_seed(1, r));
    EXPECT_EQ(rp["seed"].get<std::uint64_t>(), study_run_seed(1, r));
    EXPECT_EQ(ra["study"]["run"].get<std::size_t>(), r);
    EXPECT_EQ(ra["command"], "study");
    EXPECT_EQ(ra["optimizer_settings"]["optimizer"], "aspso");
    EXPECT_EQ(rp["optimizer_settings"]["optimizer"], "pso");
    EXPECT_EQ(ra["evaluations"].get<int>(), 8);
  }
  EXPECT_NE(test::read_json(d / "runs/aspso/1/record.json")["seed"],
            test::read_json(d / "runs/aspso/2/record.json")["seed"]);
  // The convergence log has the documented columns.
  EXPECT_EQ(test::lines(test::read_text(d / "runs/pso/1/convergence.csv"))[0],
            "iteration,evaluations,best,mean,diversity,state,w,c1,c2,mutated,wall_seconds");

  // Same command again: every run skipped, the summary byte for byte the same, no record redone.
  const std::map<std::string, std::string> before = snapshot(d);
  const test::CliOutput again = test::run_cli(cmd, "study2");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("skipping 4 finished runs"), std::string::npos) << again.err;
  EXPECT_EQ(test::read_text(d / "summary.csv"), csv);
  EXPECT_EQ(snapshot(d), before);

  // Another budget: refused (exit 2) with the differing setting named, nothing written.
  const test::CliOutput other = test::run_cli(
      "study" + kTinyScenario + " --optimizers aspso,pso --runs 2 --budget 12 --out '" + d.string() + "'", "study3");
  EXPECT_EQ(other.code, 2) << other.err;
  EXPECT_NE(other.err.find("max_evaluations: 8 -> 12"), std::string::npos) << other.err;
  EXPECT_EQ(snapshot(d), before);

  // A lost record: only that run is recomputed, to the same best cost (same seed).
  const json lost = test::read_json(d / "runs/pso/2/record.json");
  fs::remove(d / "runs/pso/2/record.json");
  const test::CliOutput resumed = test::run_cli(cmd, "study4");
  ASSERT_EQ(resumed.code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("skipping 3 finished runs"), std::string::npos) << resumed.err;
  const json redone = test::read_json(d / "runs/pso/2/record.json");
  EXPECT_EQ(redone["best_J"], lost["best_J"]);
  EXPECT_EQ(redone["seed"], lost["seed"]);
  EXPECT_EQ(test::read_text(d / "runs/aspso/1/record.json"), before.at((d / "runs/aspso/1/record.json").string()));
}

TEST(CliStudy, SeedsAndResultsIndependentOfOptimiserSetAndThreads) {
  // pso alone, on one thread, in another directory: the same seeds and the same best costs as
  // pso next to aspso on two threads.
  const fs::path d1 = test::scratch_dir() / "seeds_a", d2 = test::scratch_dir() / "seeds_b";
  ASSERT_EQ(
      test::run_cli("study" + kTiny + " --optimizers aspso,pso --runs 2 --threads 2 --out '" + d1.string() + "'", "s1")
          .code,
      0);
  ASSERT_EQ(
      test::run_cli("study" + kTiny + " --optimizers pso --runs 2 --threads 1 --out '" + d2.string() + "'", "s2").code,
      0);
  for (const char* r : {"1", "2"}) {
    const json a = test::read_json(d1 / "runs/pso" / r / "record.json"),
               b = test::read_json(d2 / "runs/pso" / r / "record.json");
    EXPECT_EQ(a["seed"], b["seed"]);
    EXPECT_EQ(a["best_J"], b["best_J"]);
  }
  // Another seed base changes the seeds.
  const fs::path d3 = test::scratch_dir() / "seeds_c";
  ASSERT_EQ(
      test::run_cli("study" + kTiny + " --optimizers pso --runs 1 --seed-base 5 --out '" + d3.string() + "'", "s3")
          .code,
      0);
  EXPECT_EQ(test::read_json(d3 / "runs/pso/1/record.json")["seed"].get<std::uint64_t>(), study_run_seed(5, 1));
}

// A study cut inside a run of `opt` by `fault` (an ARMTUNE_FAULT_* hook) against the same study
// uncut: `check_cut` looks at the cut study's process and folder, then the re-run must continue
// the cut run from its checkpoint — the swarm from its last state, NLopt by replaying its
// evaluations — and end with the results of a study never cut, byte for byte in summary.csv and
// bit for bit in every run's best J and θ, leaving no checkpoint behind.
void expect_cut_study_continues(const std::string& name, const std::string& opt, const std::string& fault,
                                const std::function<void(const test::CliOutput&, const fs::path&)>& check_cut) {
  SCOPED_TRACE(name + " " + opt);
  std::string tag = opt;  // the optimiser's folder under runs/ (':' -> '_')
  for (char& c : tag) c = c == ':' ? '_' : c;
  const std::string tiny = kTinyScenario + " --set tuning.nlopt.record_every=4 --budget 24";
  const fs::path whole = test::scratch_dir() / (name + "_whole_" + tag), cut = test::scratch_dir() / (name + "_" + tag);
  const std::string args = "study" + tiny + " --optimizers " + opt + " --runs 2 --threads 1 --out '";
  ASSERT_EQ(test::run_cli(args + whole.string() + "'", name + "_whole_" + tag).code, 0);
  const test::CliOutput c =
      test::run_shell(fault + " '" + std::string(ARMTUNE_CLI) + "' " + args + cut.string() + "'", name + "_" + tag);
  const fs::path run1 = cut / "runs" / tag / "1";
  ASSERT_TRUE(fs::exists(run1 / "checkpoint/state.json")) << "the cut run left its checkpoint";
  EXPECT_FALSE(fs::exists(run1 / "record.json"));
  check_cut(c, cut / "runs" / tag);
  const test::CliOutput again = test::run_cli(args + cut.string() + "'", name + "_again_" + tag);
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("continuing from"), std::string::npos) << again.err;
  EXPECT_EQ(test::read_text(cut / "summary.csv"), test::read_text(whole / "summary.csv"));
  for (const char* r : {"1", "2"}) {
    const json a = test::read_json(whole / "runs" / tag / r / "record.json"),
               b = test::read_json(cut / "runs" / tag / r / "record.json");
    EXPECT_EQ(a["best_J"], b["best_J"]) << r;
    EXPECT_EQ(a["best_x_normalised"], b["best_x_normalised"]) << r;
    EXPECT_EQ(a["evaluations"], b["evaluations"]) << r;
    EXPECT_FALSE(fs::exists(cut / "runs" / tag / r / "checkpoint")) << r;
  }
}

// kill -9 at the iteration record with 16 evaluations, before that iteration's checkpoint.
TEST(CliStudy, ARunCutByAKillContinuesFromItsCheckpoint) {
  for (const char* opt : {"aspso", "nlopt:GN_CRS2_LM"})
    expect_cut_study_continues("kill", opt, "ARMTUNE_FAULT_KILL_AFTER=16",
                               [](const test::CliOutput& c, const fs::path&) {
                                 EXPECT_NE(c.code, 0) << "the fault hook must kill the study";
                               });
}

// Ctrl-C (SIGINT, here raised by the fault hook once 12 evaluations are done) stops a study at the
// running run's next iteration (NLopt: evaluation): its checkpoint is written, no other run
// starts, no summary is written, the exit code is 130 and one line says where it stopped.
TEST(CliStudy, CtrlCStopsAtAnIterationAndTheSameCommandContinues) {
  for (const std::string opt : {"aspso", "nlopt:GN_CRS2_LM"})
    expect_cut_study_continues(
        "int", opt, "ARMTUNE_FAULT_INTERRUPT_AFTER=12", [&](const test::CliOutput& c, const fs::path& runs) {
          EXPECT_EQ(c.code, 130) << c.err;
          EXPECT_NE(c.err.find("study: interrupted by SIGINT during " + opt + " run 1/2"), std::string::npos) << c.err;
          EXPECT_NE(c.err.find("0 of 2 runs finished; run the same command again"), std::string::npos) << c.err;
          EXPECT_FALSE(fs::exists(runs / "2")) << "no run starts after the signal";
          EXPECT_FALSE(fs::exists(runs.parent_path().parent_path() / "summary.csv"));
        });
}

TEST(CliStudy, BadStudyValuesFailEveryCommand) {
  for (const char* sub : {"simulate", "tune", "study"}) {
    const test::CliOutput o =
        test::run_cli(std::string(sub) + " --config '" + kQuick + "' --set study.runs=0 --out bad", "bad_runs");
    EXPECT_EQ(o.code, 2) << sub << ": " << o.err;
    EXPECT_NE(o.err.find("study.runs"), std::string::npos) << o.err;
  }
  const test::CliOutput o =
      test::run_cli("simulate --config '" + kQuick + "' --set study.optimizers=aspso,foo", "bad_opt");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("study.optimizers (set with --set) = \"aspso,foo\": \"foo\" must be one of"), std::string::npos)
      << o.err;
  const test::CliOutput w =
      test::run_cli("simulate --config '" + kQuick + "' --set sweep_weights.perturb=1.5", "bad_perturb");
  EXPECT_EQ(w.code, 2);
  EXPECT_NE(w.err.find("sweep_weights.perturb"), std::string::npos) << w.err;
  // Without a [study] / [sweep_weights] table there is nothing to default to (defaults live in configs/).
  for (const char* sub : {"study", "sweep-weights"}) {
    const test::CliOutput m =
        test::run_cli(std::string(sub) + " --config '" + kSource + "/configs/paper.toml' --out bad", "no_table");
    EXPECT_EQ(m.code, 2) << sub;
    EXPECT_NE(m.err.find("paper.toml: " + std::string(sub[0] == 's' && sub[1] == 't' ? "study" : "sweep_weights") +
                         ": missing"),
              std::string::npos)
        << m.err;
  }
  const test::CliOutput cli = test::run_cli("study" + kTiny + " --optimizers aspso,simplex --out bad", "bad_cli");
  EXPECT_EQ(cli.code, 2);
  EXPECT_FALSE(fs::exists(test::scratch_dir() / "bad"));
}

TEST(CliStudy, SweepWeightsScalesEachWeightUpAndDown) {
  const fs::path d = test::scratch_dir() / "weights";
  const std::string cmd = "sweep-weights" + kTiny + " --runs 1 --out '" + d.string() + "'";
  const test::CliOutput o = test::run_cli(cmd, "sw1");
  ASSERT_EQ(o.code, 0) << o.err;
  const std::vector<std::string> l = test::lines(test::read_text(d / "weights.csv"));
  ASSERT_EQ(l.size(), 6u);
  const std::vector<std::string> head = test::split_csv(l[0]);
  ASSERT_EQ(head.size(), 13u + 12u);
  EXPECT_EQ(head[0], "case");
  EXPECT_EQ(head[9], "mae1_mean");
  EXPECT_EQ(head[11], "chatter_max_mean");
  EXPECT_EQ(head[13], "mae_j1");
  EXPECT_EQ(head[24], "chatter_j6");
  EXPECT_TRUE(fs::exists(d / "weights.md"));
  // paper.toml's weights: w_ss = 1000, w_tv = 0.01, w_os = w_ts = 1; perturb 0.2
  const std::map<std::string, std::vector<double>> expected = {{"baseline", {1000, 0.01, 1, 1}},
                                                               {"w_ss_up", {1200, 0.01, 1, 1}},
                                                               {"w_ss_down", {800, 0.01, 1, 1}},
                                                               {"w_tv_up", {1000, 0.012, 1, 1}},
                                                               {"w_tv_down", {1000, 0.008, 1, 1}}};
  std::vector<std::string> cases;
  for (std::size_t k = 1; k < l.size(); ++k) cases.push_back(test::split_csv(l[k])[0]);
  EXPECT_EQ(cases, (std::vector<std::string>{"baseline", "w_ss_up", "w_ss_down", "w_tv_up", "w_tv_down"}));
  const char* names[] = {"w_ss", "w_tv", "w_os", "w_ts"};
  std::vector<std::uint64_t> seeds;
  for (const auto& [name, w] : expected) {
    const json rec = test::read_json(d / "runs" / name / "1/record.json");
    for (int i = 0; i < 4; ++i) {
      // the weight the run was tuned with (the config of its record) and the one the sweep names
      EXPECT_NEAR(rec["config"]["cost"][names[i]].get<double>(), w[i], 1e-12 * w[i]) << name << " " << names[i];
      EXPECT_NEAR(rec["study"]["weights"][names[i]].get<double>(), w[i], 1e-12 * w[i]) << name;
    }
    EXPECT_EQ(rec["command"], "sweep-weights");
    seeds.push_back(rec["seed"].get<std::uint64_t>());
  }
  for (std::uint64_t s : seeds) EXPECT_EQ(s, study_run_seed(1, 1));  // common random numbers across cases
  // Resume.
  const std::string csv = test::read_text(d / "weights.csv");
  const test::CliOutput again = test::run_cli(cmd, "sw2");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.err.find("skipping 5 finished runs"), std::string::npos) << again.err;
  EXPECT_EQ(test::read_text(d / "weights.csv"), csv);
  // The paper's names: w1 alone, by 10 %.
  const fs::path d2 = test::scratch_dir() / "weights_w1";
  ASSERT_EQ(
      test::run_cli("sweep-weights" + kTiny + " --weights w1 --perturb 0.1 --out '" + d2.string() + "'", "sw3").code,
      0);
  EXPECT_EQ(test::lines(test::read_text(d2 / "weights.csv")).size(), 4u);
  EXPECT_NEAR(test::read_json(d2 / "runs/w_ss_down/1/record.json")["config"]["cost"]["w_ss"].get<double>(), 900.0,
              1e-9);
}

}  // namespace
}  // namespace armtune
