// Robust tuning through the command line (issue 11 item 4, method.md §6.6): a tiny ensemble tune
// whose recorded J is the aggregate of its members' J bit for bit, `simulate --member k`
// reproducing each member's J to the last bit, the same progress.jsonl at 1 and 2 threads
// (elapsed time aside), and every bad ensemble refused in one line with exit 2, nothing written.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using namespace armtune::test;

namespace {
[[maybe_unused]] const auto* const kScratch = add_scratch_dir("armtune_cli_ensemble_");

const std::string kConfig = std::string(ARMTUNE_SOURCE_DIR) + "/configs/robust-quick.toml";
// 1 s runs (the impact at 2 s then never happens), 4 particles, 8 evaluations of 3 members each
const std::string kShort =
    " --set scenario.horizon=1.0 --set metrics.t_ss=0.5 --set tuning.aspso.swarm_size=4 --budget 8 --seed 2";

// Every progress.jsonl line with its elapsed_s removed.
std::vector<nlohmann::json> progress_without_time(const fs::path& p) {
  std::vector<nlohmann::json> out;
  for (const std::string& l : nonempty_lines(p)) {
    nlohmann::json j = nlohmann::json::parse(l);
    EXPECT_TRUE(j.contains("elapsed_s"));
    j.erase("elapsed_s");
    out.push_back(j);
  }
  return out;
}

// Writes a config over robust-quick.toml whose ensemble is `members` (TOML text), returns its path.
std::string ensemble_config(const std::string& name, const std::string& ensemble) {
  const fs::path p = scratch_dir() / (name + ".toml");
  std::ofstream(p) << "base = \"" << kConfig << "\"\n" << ensemble;
  return p.string();
}
}  // namespace

TEST(CliEnsemble, TunedJIsTheAggregateAndSimulateMemberReproducesEachJ) {
  const CliOutput t = run_cli("tune --config " + kConfig + kShort + " --threads 1 --out e1", "tune1");
  ASSERT_EQ(t.code, 0) << t.err;
  const fs::path d = scratch_dir() / "e1";
  const nlohmann::json rec = read_json(d / "record.json");
  ASSERT_TRUE(rec.contains("ensemble"));
  const nlohmann::json& e = rec["ensemble"];
  EXPECT_EQ(e["aggregate"], "mean");
  ASSERT_EQ(e["members"].size(), 3u);
  double sum = 0.0;
  for (const nlohmann::json& m : e["members"]) sum += m["J"].get<double>();
  const double best = rec["best_J"].get<double>();
  EXPECT_EQ(sum / 3.0, best);  // the mean in member order, bit for bit
  EXPECT_EQ(e["J"].get<double>(), best);
  EXPECT_EQ(rec["best_run"]["cost"]["J"].get<double>(), e["members"][0]["J"].get<double>());
  // the members really differ (plant kind, heavier arm)
  EXPECT_NE(e["members"][0]["J"].get<double>(), e["members"][1]["J"].get<double>());
  EXPECT_NE(e["members"][0]["J"].get<double>(), e["members"][2]["J"].get<double>());

  for (int k = 0; k < 3; ++k) {
    const std::string out = "m" + std::to_string(k);
    const CliOutput s = run_cli("simulate --config " + kConfig + kShort.substr(0, kShort.find(" --set tuning")) +
                                    " --params e1/best_params.toml --member " + std::to_string(k) + " --out " + out,
                                "sim" + std::to_string(k));
    ASSERT_EQ(s.code, 0) << s.err;
    const nlohmann::json sr = read_json(scratch_dir() / out / "record.json");
    EXPECT_EQ(sr["cost"]["J"].get<double>(), e["members"][k]["J"].get<double>()) << k;
    EXPECT_EQ(sr["member"]["name"], e["members"][k]["name"]);
  }

  // evaluate at the tuned point gives the ensemble's J, bit for bit (the members' aggregate).
  {
    std::ofstream pts(scratch_dir() / "best.csv");
    char buf[40];
    bool first = true;
    for (const nlohmann::json& v : rec["best_x_normalised"]) {
      std::snprintf(buf, sizeof buf, "%.17g", v.get<double>());
      pts << (first ? "" : ",") << buf;
      first = false;
    }
    pts << "\n";
  }
  const CliOutput ev = run_cli(
      "evaluate --normalised --points best.csv --config " + kConfig + kShort.substr(0, kShort.find(" --set tuning")),
      "evaluate");
  ASSERT_EQ(ev.code, 0) << ev.err;
  const std::vector<std::string> ev_lines = lines(ev.out);
  ASSERT_GE(ev_lines.size(), 2u);
  EXPECT_EQ(std::stod(split_csv(ev_lines[1])[1]), best) << ev.out;
  // and each member's J in its own column, the tune's member J bit for bit
  const std::vector<std::string> head = split_csv(ev_lines[0]), row = split_csv(ev_lines[1]);
  ASSERT_EQ(head.size(), 3u + 6u * 4u + 3u);
  ASSERT_EQ(row.size(), head.size());
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(head[27 + k], "J_" + e["members"][k]["name"].get<std::string>());
    EXPECT_EQ(std::stod(row[27 + k]), e["members"][k]["J"].get<double>()) << k;
  }

  // the same seed at 2 threads: identical live log (elapsed time aside) and result
  const CliOutput t2 = run_cli("tune --config " + kConfig + kShort + " --threads 2 --out e2", "tune2");
  ASSERT_EQ(t2.code, 0) << t2.err;
  EXPECT_EQ(read_json(scratch_dir() / "e2" / "record.json")["best_J"].get<double>(), best);
  const std::vector<nlohmann::json> p1 = progress_without_time(d / "progress.jsonl");
  EXPECT_EQ(p1.size(), nonempty_lines(d / "convergence.csv").size() - 1);  // one line per iteration
  EXPECT_EQ(p1, progress_without_time(scratch_dir() / "e2" / "progress.jsonl"));
  EXPECT_EQ(p1.back()["best"].get<double>(), best);
}

TEST(CliEnsemble, MaxAggregateIsTheWorstMember) {
  const CliOutput t =
      run_cli("tune --config " + kConfig + kShort + " --set tuning.ensemble.aggregate=max --out x1", "max");
  ASSERT_EQ(t.code, 0) << t.err;
  const nlohmann::json rec = read_json(scratch_dir() / "x1" / "record.json");
  double worst = 0.0;
  for (const nlohmann::json& m : rec["ensemble"]["members"]) worst = std::max(worst, m["J"].get<double>());
  EXPECT_EQ(rec["best_J"].get<double>(), worst);
}

TEST(CliEnsemble, NoEnsembleIsMemberZeroAndOutOfRangeMembersAreRefused) {
  const std::string paper =
      std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml --plant analytic --set metrics.t_ss=0.2";
  const CliOutput a = run_cli("simulate --config " + paper + " --set scenario.horizon=0.5 --out n0", "n0");
  const CliOutput b = run_cli("simulate --config " + paper + " --set scenario.horizon=0.5 --member 0 --out n1", "n1");
  ASSERT_EQ(a.code, 0) << a.err;
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(read_json(scratch_dir() / "n0" / "record.json")["cost"]["J"],
            read_json(scratch_dir() / "n1" / "record.json")["cost"]["J"]);
  for (const std::string& bad : {paper + " --member 1", kConfig + " --member 3", kConfig + " --member -2"}) {
    const CliOutput r = run_cli("simulate --config " + bad + " --out nb", "nb");
    EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find("--member"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(scratch_dir() / "nb")) << bad;
  }
}

TEST(CliEnsemble, BadEnsemblesAreRefusedInOneLineBeforeAnyWork) {
  const std::string one = "[[tuning.ensemble.member]]\nname = \"a\"\n";
  const struct {
    std::string name, text, expect;
  } cases[] = {
      {"agg", "[tuning.ensemble]\naggregate = \"median\"\n" + one, "tuning.ensemble.aggregate"},
      {"none", "[tuning.ensemble]\naggregate = \"mean\"\nmember = []\n", "tuning.ensemble.member"},
      {"dup", "[tuning.ensemble]\naggregate = \"mean\"\n" + one + one, "another member has this name"},
      {"problem", "[tuning.ensemble]\naggregate = \"mean\"\n" + one + "set = [\"tuning.budget=3\"]\n",
       "may not change [tuning]"},
      {"gains", "[tuning.ensemble]\naggregate = \"mean\"\n" + one + "set = [\"controllers.rbf-iitsmc.K=11\"]\n",
       "controllers.rbf-iitsmc.K differs"},
      {"typo", "[tuning.ensemble]\naggregate = \"mean\"\n" + one + "set = [\"scenario.perturbaton.mass_factor=2\"]\n",
       "unknown key"},
      {"range",
       "[tuning.ensemble]\naggregate = \"mean\"\n" + one + "set = [\"scenario.perturbation.payload_mass=-1\"]\n",
       "payload_mass"},
      {"file", "[tuning.ensemble]\naggregate = \"mean\"\n" + one + "config = \"no-such.toml\"\n", "no such file"},
  };
  for (const auto& c : cases) {
    const std::string cfg = ensemble_config(c.name, c.text);
    const CliOutput r = run_cli("tune --config " + cfg + kShort + " --out bad_" + c.name, "bad_" + c.name);
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(scratch_dir() / ("bad_" + c.name))) << c.name;
  }
}

TEST(CliEnsemble, AMemberFromAnotherFileResolvesRelativeToTheConfig) {
  const fs::path sub = scratch_dir() / "sub";
  fs::create_directories(sub);
  std::ofstream(sub / "heavier.toml") << "base = \"" << kConfig
                                      << "\"\n[scenario.perturbation]\nmass_factor = 1.6\ninertia_factor = 1.6\n";
  const std::string cfg =
      ensemble_config("fromfile",
                      "[tuning.ensemble]\naggregate = \"max\"\n[[tuning.ensemble.member]]\nname = \"here\"\n"
                      "[[tuning.ensemble.member]]\nname = \"heavier\"\nconfig = \"sub/heavier.toml\"\n");
  const CliOutput r = run_cli("tune --config " + cfg + kShort + " --out ff", "ff");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json rec = read_json(scratch_dir() / "ff" / "record.json");
  ASSERT_EQ(rec["ensemble"]["members"].size(), 2u);
  EXPECT_EQ(rec["ensemble"]["members"][1]["name"], "heavier");
}

TEST(CliEnsemble, StudyRunsTuneTheEnsembleAndWriteTheirLiveLog) {
  const CliOutput r = run_cli("study --config " + kConfig + kShort.substr(0, kShort.find(" --budget")) +
                                  " --budget 4 --optimizers aspso --runs 1 --out st",
                              "study");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path run = scratch_dir() / "st" / "runs" / "aspso" / "1";
  const nlohmann::json rec = read_json(run / "record.json");
  ASSERT_TRUE(rec.contains("ensemble"));
  EXPECT_EQ(rec["ensemble"]["J"].get<double>(), rec["best_J"].get<double>());
  const std::vector<std::string> log = nonempty_lines(run / "progress.jsonl");
  ASSERT_EQ(log.size(), nonempty_lines(run / "convergence.csv").size() - 1);
  EXPECT_EQ(nlohmann::json::parse(log.back())["best"].get<double>(), rec["best_J"].get<double>());
}
