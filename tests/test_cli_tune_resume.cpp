// `armtune tune` interrupted and resumed as a user would (issue 14, docs/cli.md): a SIGINT or
// SIGTERM at a known point (the ARMTUNE_FAULT_* test hooks raise the real signal) exits 130 / 143
// with one resume line and a checkpoint; `tune --resume D` then writes exactly what an
// uninterrupted run writes (volatile fields aside), at another thread count; a kill -9 loses at
// most one iteration; --resume refuses folders it cannot continue, writing nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using namespace armtune::test;

namespace {
[[maybe_unused]] const auto* const kScratch = add_scratch_dir("armtune_cli_resume_");

const std::string kConfig = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";
const std::string kShort =
    " --plant analytic --set scenario.horizon=1.0 --set metrics.t_ss=0.5 --set tuning.aspso.swarm_size=6"
    " --set tuning.pso.swarm_size=6 --set tuning.nlopt.record_every=6 --set tuning.aspso.c_max=1";

std::string tune_args(const std::string& optimizer, const std::string& out) {
  return "tune --config " + kConfig + kShort + " --optimizer " + optimizer + " --budget 48 --seed 3 --threads 1" +
         " --out " + out;
}

// The fields that differ between two runs of the same seed: wall times, the start time, and what
// the resumed process ran on (threads, SIMD target).
void strip_volatile(nlohmann::json& j) {
  if (j.is_object()) {
    for (const char* k : {"wall_seconds", "started_utc", "elapsed_s", "threads", "simd"}) j.erase(k);
    for (auto& [k, v] : j.items()) strip_volatile(v);
  } else if (j.is_array()) {
    for (auto& v : j) strip_volatile(v);
  }
}

// convergence.csv without its last column (wall_seconds).
std::string without_wall(const fs::path& csv) {
  std::string out;
  for (const std::string& l : lines(read_text(csv))) out += l.substr(0, l.rfind(',')) + "\n";
  return out;
}

std::string progress_without_elapsed(const fs::path& p) {
  std::string out;
  for (const std::string& l : nonempty_lines(p)) {
    nlohmann::json j = nlohmann::json::parse(l);
    j.erase("elapsed_s");
    out += j.dump() + "\n";
  }
  return out;
}

void expect_same_outputs(const fs::path& a, const fs::path& b) {
  EXPECT_EQ(read_text(a / "best_params.toml"), read_text(b / "best_params.toml"));
  EXPECT_EQ(without_wall(a / "convergence.csv"), without_wall(b / "convergence.csv"));
  EXPECT_EQ(progress_without_elapsed(a / "progress.jsonl"), progress_without_elapsed(b / "progress.jsonl"));
  nlohmann::json ra = read_json(a / "record.json"), rb = read_json(b / "record.json");
  strip_volatile(ra);
  strip_volatile(rb);
  EXPECT_EQ(ra.dump(1), rb.dump(1));
  EXPECT_EQ(rb["status"], "complete");
  EXPECT_FALSE(fs::exists(b / "checkpoint")) << "a finished run keeps no checkpoint";
}

// Every file under dir with its content, to show that a refusal changed nothing.
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> m;
  if (!fs::exists(dir)) return m;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    // A folder's lock file names its latest holder (cli/output_folder.hpp): not a result.
    if (e.path().filename() == "folder.lock" || e.path().filename() == "claim.lock") continue;
    m[fs::relative(e.path(), dir).string()] = e.is_regular_file() ? read_text(e.path()) : "<dir>";
  }
  return m;
}

class TuneResume : public ::testing::TestWithParam<std::string> {};

TEST_P(TuneResume, InterruptedAndResumedEqualsUninterrupted) {
  const std::string opt = GetParam(), tag = opt.substr(opt.find(':') + 1);
  const CliOutput whole = run_cli(tune_args(opt, "whole_" + tag), "whole_" + tag);
  ASSERT_EQ(whole.code, 0) << whole.err;

  for (const std::string sig : {"INT", "TERM"}) {
    SCOPED_TRACE("SIG" + sig);
    const std::string cut = "cut_" + tag + sig;
    const CliOutput c = run_shell("ARMTUNE_FAULT_SIGNAL=" + sig + " ARMTUNE_FAULT_INTERRUPT_AFTER=20 '" + ARMTUNE_CLI +
                                      "' " + tune_args(opt, cut),
                                  cut);
    EXPECT_EQ(c.code, sig == "INT" ? 130 : 143) << c.err;
    const std::vector<std::string> err = lines(c.err);
    ASSERT_FALSE(err.empty());
    EXPECT_NE(err.back().find("resume with: armtune tune --resume " + cut), std::string::npos) << err.back();
    const fs::path d = scratch_dir() / cut;
    const nlohmann::json rec = read_json(d / "record.json");
    EXPECT_EQ(rec["status"], "interrupted");
    EXPECT_EQ(rec["stop_reason"], "interrupted");
    EXPECT_EQ(rec["interrupted"]["signal"], "SIG" + sig);
    EXPECT_GE(rec["interrupted"]["evaluations_done"].get<int>(), 20);
    EXPECT_LT(rec["interrupted"]["evaluations_done"].get<int>(), 48);
    EXPECT_TRUE(fs::exists(d / "best_params.toml"));
    EXPECT_TRUE(fs::exists(d / "checkpoint/state.json"));
    EXPECT_GE(nonempty_lines(d / "convergence.csv").size(), 2u);

    const CliOutput r = run_cli("tune --resume " + cut + " --threads 2", cut + "_resume");
    ASSERT_EQ(r.code, 0) << r.err;
    expect_same_outputs(scratch_dir() / ("whole_" + tag), d);
  }
}

TEST_P(TuneResume, KillNineLosesAtMostOneIteration) {
  const std::string opt = GetParam(), tag = opt.substr(opt.find(':') + 1);
  const std::string whole = "whole9_" + tag, cut = "kill_" + tag;
  ASSERT_EQ(run_cli(tune_args(opt, whole), whole).code, 0);
  const CliOutput k =
      run_shell("ARMTUNE_FAULT_KILL_AFTER=30 '" + std::string(ARMTUNE_CLI) + "' " + tune_args(opt, cut), cut);
  EXPECT_NE(k.code, 0);
  const fs::path d = scratch_dir() / cut;
  EXPECT_FALSE(fs::exists(d / "record.json"));
  const nlohmann::json state = read_json(d / "checkpoint/state.json");
  if (state.contains("swarm")) {
    // killed at the record of iteration 4 (30 evaluations of a swarm of 6) before its checkpoint
    EXPECT_EQ(state["swarm"]["iteration"], 3);
  } else {
    EXPECT_EQ(nonempty_lines(d / "checkpoint/evaluations.tsv").size(), 1u + 30u) << "NLopt loses no evaluation";
  }
  const CliOutput r = run_cli("tune --resume " + cut, cut + "_resume");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_outputs(scratch_dir() / whole, d);
}

// SIGINT every 10 ms from the first iteration record until the process ends: signals arrive
// during the batches and while the files are written, and none of them may leave a file half
// written or change what the resumed run produces.
TEST(TuneResumeSignals, ASignalStormLeavesConsistentFiles) {
  ASSERT_EQ(run_cli(tune_args("aspso", "storm_whole"), "storm_whole").code, 0);
  const CliOutput s = run_shell("'" + std::string(ARMTUNE_CLI) + "' " + tune_args("aspso", "storm") +
                                    " & p=$!; while [ ! -s storm/progress.jsonl ]; do sleep 0.01; done;"
                                    " while kill -INT $p 2>/dev/null; do sleep 0.01; done; wait $p",
                                "storm");
  EXPECT_EQ(s.code, 130) << s.err;
  const fs::path d = scratch_dir() / "storm";
  EXPECT_EQ(read_json(d / "record.json")["status"], "interrupted");
  EXPECT_NO_THROW(read_json(d / "checkpoint/state.json"));
  EXPECT_EQ(lines(s.err).back().find("armtune: interrupted by SIGINT"), 0u) << s.err;
  const CliOutput r = run_cli("tune --resume storm", "storm_resume");
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_outputs(scratch_dir() / "storm_whole", d);
}

INSTANTIATE_TEST_SUITE_P(Optimisers, TuneResume, ::testing::Values("aspso", "pso", "nlopt:GN_CRS2_LM"),
                         [](const auto& info) { return info.param.substr(info.param.find(':') + 1); });

TEST(TuneResumeRefusals, ExitTwoWithOneLineAndWriteNothing) {
  ASSERT_EQ(run_cli(tune_args("aspso", "done"), "done").code, 0);
  fs::create_directories(scratch_dir() / "empty");
  // an interrupted run whose config then changes
  const fs::path cfg_dir = scratch_dir() / "cfg";
  fs::create_directories(cfg_dir);
  fs::copy(fs::path(ARMTUNE_SOURCE_DIR) / "configs", cfg_dir, fs::copy_options::recursive);
  const std::string own = "tune --config " + (cfg_dir / "paper.toml").string() + kShort +
                          " --optimizer pso --budget 48 --seed 3 --threads 1 --out changed";
  ASSERT_EQ(run_shell("ARMTUNE_FAULT_INTERRUPT_AFTER=12 '" + std::string(ARMTUNE_CLI) + "' " + own, "own").code, 130);
  ASSERT_EQ(
      run_shell("ARMTUNE_FAULT_INTERRUPT_AFTER=12 '" + std::string(ARMTUNE_CLI) + "' " + tune_args("pso", "ok"), "ok")
          .code,
      130);
  std::string paper = read_text(cfg_dir / "paper.toml");
  paper.replace(paper.find("c1_min = 0.5"), 12, "c1_min = 0.6");
  std::ofstream(cfg_dir / "paper.toml") << paper;
  fs::create_directories(scratch_dir() / "broken/checkpoint");
  std::ofstream(scratch_dir() / "broken/checkpoint/state.json") << "{\"format\": \"armtune tune checkpoint\"";

  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tune --resume nowhere", "no such folder"},
      {"tune --resume empty", "no checkpoint"},
      {"tune --resume done", "finished run"},
      {"tune --resume broken", "unreadable checkpoint"},
      {"tune --resume changed", "changed since the run"},
      {"tune --resume ok --seed 4", "--seed: not with --resume"},
      {"tune --resume ok --set seed=2", "--set: not with --resume"},
      {"tune --resume ok --lanes 1", "path"},
      {"tune --plant analytic", "--config: required"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(args);
    std::map<std::string, std::string> before = snapshot(scratch_dir());
    const CliOutput r = run_cli(args, "refused");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(message), std::string::npos) << r.err;
    std::map<std::string, std::string> after = snapshot(scratch_dir());
    for (const char* f : {"refused.stdout", "refused.stderr"}) before.erase(f), after.erase(f);
    EXPECT_TRUE(before == after) << "a refusal wrote something";
  }
}

}  // namespace
