// Tables of the optimiser study and the cost-weight sweep (method.md §8.4–§8.6), on small hand-made samples
// whose answers are worked out by hand in the comments: type-7 quantiles, the exact and the
// tie-corrected normal Mann–Whitney p, A12, the median/IQR bands of step curves, the seeds
// (SplitMix64's published first outputs) and the [study] / [sweep_weights] readers.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "armtune/analysis/readers/study_reader.hpp"
#include "armtune/analysis/study_config.hpp"
#include "armtune/analysis/study_summary.hpp"
#include "armtune/config/document.hpp"
#include "cli_helpers.hpp"

namespace armtune {
namespace {

StudySample sample(const std::string& name, const std::vector<double>& costs, const std::vector<double>& mae = {}) {
  StudySample s{name, {}};
  for (std::size_t i = 0; i < costs.size(); ++i)
    s.runs.push_back({costs[i], i < mae.size() ? mae[i] : kMissing, 100.0 + static_cast<double>(i)});
  return s;
}

TEST(AnalysisStudySummary, SplitMix64MatchesItsPublishedOutputs) {
  // First outputs of SplitMix64 (Vigna's splitmix64.c) seeded with 0 and with 1234567; the
  // second output of a generator is the first of one seeded with seed + 0x9e3779b97f4a7c15.
  EXPECT_EQ(splitmix64(0), 0xe220a8397b1dcdafULL);
  EXPECT_EQ(splitmix64(1234567), 6457827717110365317ULL);
  EXPECT_EQ(splitmix64(1234567 + 0x9e3779b97f4a7c15ULL), 3203168211198807973ULL);
}

TEST(AnalysisStudySummary, RunSeedsMixBaseAndRunOnly) {
  EXPECT_EQ(study_run_seed(7, 3), splitmix64(7ULL ^ splitmix64(3)));
  std::set<std::uint64_t> seen;
  for (std::uint64_t base : {0ULL, 1ULL, 2ULL})
    for (std::size_t r = 1; r <= 500; ++r) seen.insert(study_run_seed(base, r));
  EXPECT_EQ(seen.size(), 1500u);  // no collisions across runs and neighbouring bases
}

TEST(AnalysisStudySummary, RowsHoldType7SummariesAndExactTest) {
  // aspso {3, 1, 2}; pso {4, 6, 5}: every pso cost beats (is above) every aspso cost, so
  // U_pso = 9 of n1 n2 = 9; no ties, so the exact test: P(U >= 9) = 1 / C(6,3) = 1/20, p = 0.1;
  // A12 = 9/9 = 1 (pso always worse).
  const std::vector<StudyRow> rows =
      summarize_study({sample("aspso", {3, 1, 2}, {1e-4, 3e-4, kMissing}), sample("pso", {4, 6, 5})});
  ASSERT_EQ(rows.size(), 2u);
  const StudyRow& a = rows[0];
  const StudyRow& p = rows[1];
  EXPECT_FALSE(a.compared);
  EXPECT_TRUE(p.compared);
  EXPECT_EQ(p.p_method, "exact");
  EXPECT_NEAR(p.p_value, 0.1, 1e-14);
  EXPECT_DOUBLE_EQ(p.a12, 1.0);
  // pso sorted 4, 5, 6: type 7 q1 = 4 + 0.5 (5 − 4) = 4.5, q3 = 5.5, IQR 1, std 1
  EXPECT_DOUBLE_EQ(p.cost.best, 4.0);
  EXPECT_DOUBLE_EQ(p.cost.median, 5.0);
  EXPECT_DOUBLE_EQ(p.cost.q1, 4.5);
  EXPECT_DOUBLE_EQ(p.cost.q3, 5.5);
  EXPECT_DOUBLE_EQ(p.cost.iqr, 1.0);
  EXPECT_DOUBLE_EQ(p.cost.std, 1.0);
  EXPECT_DOUBLE_EQ(p.cost.worst, 6.0);
  // MAE over the finite values only: mean 2e-4, std sqrt(2 (1e-4)^2 / 1) = 1.41421e-4
  EXPECT_NEAR(a.mae1_mean, 2e-4, 1e-18);
  EXPECT_NEAR(a.mae1_std, std::sqrt(2.0) * 1e-4, 1e-18);
  EXPECT_TRUE(std::isnan(p.mae1_mean));
  EXPECT_DOUBLE_EQ(a.evaluations_mean, 101.0);  // 100, 101, 102
}

TEST(AnalysisStudySummary, TiesSwitchToTheCorrectedNormalTest) {
  // a {1,1,1} vs aspso {2,2,2}: midranks 2 and 5, U_a = 0, mean n1 n2 / 2 = 4.5; tie term
  // 2 (3³ − 3) = 48, σ² = 9/12 (7 − 48/30) = 4.05; continuity: |0 − 4.5| − 0.5 = 4;
  // z = 4 / √4.05 = 1.98762, p = erfc(z/√2) = 0.046854.
  const std::vector<StudyRow> rows = summarize_study({sample("aspso", {2, 2, 2}), sample("a", {1, 1, 1})});
  EXPECT_EQ(rows[1].p_method, "normal");
  EXPECT_NEAR(rows[1].p_value, std::erfc(4.0 / std::sqrt(4.05) / std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(rows[1].p_value, 0.046854, 1e-6);
  EXPECT_DOUBLE_EQ(rows[1].a12, 0.0);  // always better than the reference
  // A12 with ties: {1,2,3} vs {2,2,4}: a > b in 2 pairs (3 > 2 twice), a = b in 2 (2 = 2 twice):
  // (2 + ½·2) / 9 = 1/3.
  const std::vector<StudyRow> t = summarize_study({sample("aspso", {2, 2, 4}), sample("b", {1, 2, 3})});
  EXPECT_NEAR(t[1].a12, 1.0 / 3.0, 1e-15);
}

TEST(AnalysisStudySummary, CsvColumnsAndEmptyComparisonFields) {
  const std::string csv = study_summary_csv(summarize_study({sample("aspso", {3, 1, 2}), sample("pso", {4, 6, 5})}));
  const std::vector<std::string> l = test::lines(csv);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0],
            "optimizer,runs,best,median,mean,std,q1,q3,iqr,worst,mae1_mean,mae1_std,evaluations_mean,"
            "p_value,p_method,a12");
  const std::vector<std::string> a = test::split_csv(l[1]), p = test::split_csv(l[2]);
  ASSERT_EQ(a.size(), 16u);
  ASSERT_EQ(p.size(), 16u);
  EXPECT_EQ(a[0], "aspso");
  EXPECT_EQ(a[1], "3");
  EXPECT_EQ(a[3], "2");       // median
  EXPECT_EQ(a[10], "");       // no MAE given: empty, not "nan"
  EXPECT_EQ(a[13] + a[14] + a[15], "");
  EXPECT_EQ(p[13], "0.1");
  EXPECT_EQ(p[14], "exact");
  EXPECT_EQ(p[15], "1");
  // Without the reference nothing is compared.
  const std::vector<StudyRow> none = summarize_study({sample("pso", {4, 6, 5})});
  EXPECT_FALSE(none[0].compared);
  EXPECT_EQ(test::split_csv(test::lines(study_summary_csv(none))[1])[15], "");
  // The markdown states the direction of A12 and which method was used.
  const std::string md = study_summary_markdown(summarize_study({sample("aspso", {3, 1, 2}), sample("pso", {4, 6, 5})}),
                                                "aspso", "ctx");
  EXPECT_NE(md.find("A12 > 0.5 means the optimiser tends to end with a HIGHER (worse) cost than aspso"),
            std::string::npos);
  EXPECT_NE(md.find("| pso | 3 | 4 | 5 | 5 | 1 | 4.5 | 5.5 | 1 | 6 |"), std::string::npos);
  // aspso best 1 vs pso best 4: (4 − 1)/4 = 75 % below
  EXPECT_NE(md.find("| pso | +75.0 %"), std::string::npos);
}

TEST(AnalysisStudySummary, BadSamplesThrow) {
  EXPECT_THROW(summarize_study({StudySample{"aspso", {}}}), std::invalid_argument);
  EXPECT_THROW(summarize_study({sample("aspso", {1.0, kMissing})}), std::invalid_argument);
}

TEST(AnalysisStudySummary, StepCurveBandCarriesValuesForward) {
  // A: (0,10) (1,8) (2,5); B: (0,9) (2,4); C: (1,7) (3,3). Every curve is defined from x = 1.
  // x=1: A 8, B 9 (held), C 7 -> 7 8 9: median 8, q1 7.5, q3 8.5
  // x=2: A 5, B 4, C 7 (held) -> 4 5 7: median 5, q1 4.5, q3 6
  // x=3: A 5, B 4 (held after their ends), C 3 -> 3 4 5: median 4, q1 3.5, q3 4.5
  const Band b = step_curve_band({{{0, 1, 2}, {10, 8, 5}}, {{0, 2}, {9, 4}}, {{1, 3}, {7, 3}}});
  ASSERT_EQ(b.x, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(b.median, (std::vector<double>{8, 5, 4}));
  EXPECT_EQ(b.q1, (std::vector<double>{7.5, 4.5, 3.5}));
  EXPECT_EQ(b.q3, (std::vector<double>{8.5, 6, 4.5}));
  EXPECT_THROW(step_curve_band({}), std::invalid_argument);
  EXPECT_THROW(step_curve_band({{{0, 0}, {1, 1}}}), std::invalid_argument);  // not ascending
  EXPECT_THROW(step_curve_band({{{0, 1}, {1}}}), std::invalid_argument);     // size mismatch
}

TEST(AnalysisStudySummary, WeightSweepMeansMaxChatterAndRelativeChange) {
  WeightCase base{"baseline", "", 1.0, {1000, 0.01, 1, 1}, {}};
  base.runs.push_back({10.0, {2e-4, 1, 1}, {3.0, 5.0, 1.0}});  // max chatter 5
  base.runs.push_back({12.0, {4e-4, 1, 1}, {7.0, 2.0, 1.0}});  // max chatter 7
  WeightCase up{"w_ss_up", "w_ss", 1.2, {1200, 0.01, 1, 1}, {}};
  up.runs.push_back({11.0, {1.5e-4, 2, 2}, {9.0, 1.0, 1.0}});
  const std::vector<WeightRow> rows = summarize_weight_sweep({base, up});
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_NEAR(rows[0].mae1_mean, 3e-4, 1e-18);
  EXPECT_NEAR(rows[0].mae1_std, std::sqrt(2.0) * 1e-4, 1e-18);
  EXPECT_DOUBLE_EQ(rows[0].chatter_max_mean, 6.0);
  EXPECT_DOUBLE_EQ(rows[0].chatter_max_std, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(rows[0].best_cost_mean, 11.0);
  EXPECT_EQ(rows[0].chatter_mean, (std::vector<double>{5.0, 3.5, 1.0}));
  EXPECT_TRUE(std::isnan(rows[1].mae1_std));  // one run
  const std::vector<std::string> l = test::lines(weight_sweep_csv(rows));
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0],
            "case,weight,factor,w_ss,w_tv,w_os,w_ts,runs,best_J_mean,mae1_mean,mae1_std,chatter_max_mean,"
            "chatter_max_std,mae_j1,mae_j2,mae_j3,chatter_j1,chatter_j2,chatter_j3");
  EXPECT_EQ(l[2], "w_ss_up,w_ss,1.2,1200,0.01,1,1,1,11,0.00015,,9,,0.00015,2,2,9,1,1");
  // (1.5e-4 − 3e-4)/3e-4 = −50 %, (9 − 6)/6 = +50 %
  const std::string md = weight_sweep_markdown(rows, "ctx");
  EXPECT_NE(md.find("| -50.0 %"), std::string::npos);
  EXPECT_NE(md.find("| +50.0 %"), std::string::npos);
  WeightCase bad{"x", "", 1.0, {}, {{1.0, {1, 2}, {1, 2}}, {1.0, {1}, {1}}}};
  EXPECT_THROW(summarize_weight_sweep({bad}), std::invalid_argument);
}

TEST(AnalysisStudySummary, ConfigTablesAreReadAndValidated) {
  auto doc = ConfigDoc::parse(
      "[study]\noptimizers = [\"aspso\", \"nlopt:GN_CRS2_LM\"]\nruns = 4\n"
      "[sweep_weights]\nweights = [\"w1\", \"w_tv\", \"w4\"]\nperturb = 0.1\noptimizer = \"aspso\"\nruns = 1\n",
      "t.toml");
  const StudyConfig s = read_study(doc->root().child("study"), 9);
  EXPECT_EQ(s.optimizers, (std::vector<std::string>{"aspso", "nlopt:GN_CRS2_LM"}));
  EXPECT_EQ(s.runs, 4u);
  EXPECT_EQ(s.seed_base, 9u);  // absent: the default given
  const SweepWeightsConfig w = read_sweep_weights(doc->root().child("sweep_weights"), 9);
  EXPECT_EQ(w.weights, (std::vector<std::string>{"w_ss", "w_tv", "w_ts"}));
  EXPECT_DOUBLE_EQ(w.perturb, 0.1);
  EXPECT_EQ(w.optimizer, "aspso");
  EXPECT_EQ(w.runs, 1u);
  EXPECT_NO_THROW(doc->check_unknown());  // every key marked read
  // A comma-separated string works like the array (as --set passes it).
  auto d2 = ConfigDoc::parse("[study]\noptimizers = \"pso, aspso\"\nruns = 2\nseed_base = 3\n", "t.toml");
  const StudyConfig s2 = read_study(d2->root().child("study"), 0);
  EXPECT_EQ(s2.optimizers, (std::vector<std::string>{"pso", "aspso"}));
  EXPECT_EQ(s2.seed_base, 3u);
  // Every key but seed_base is required (the values live in configs/, not in the code).
  for (const char* bad :
       {"[study]\noptimizers = [\"aspso\", \"foo\"]\nruns = 2\n",
        "[study]\noptimizers = [\"pso\", \"pso\"]\nruns = 2\n", "[study]\noptimizers = [1]\nruns = 2\n",
        "[study]\noptimizers = \"aspso\"\nruns = 0\n", "[study]\nruns = 2\n", "[study]\noptimizers = \"aspso\"\n"}) {
    auto d = ConfigDoc::parse(bad, "bad.toml");
    EXPECT_THROW(read_study(d->root().child("study"), 0), ConfigError) << bad;
  }
  const std::string ok_w = "optimizer = \"aspso\"\nruns = 1\n";
  for (const std::string& bad :
       {"[sweep_weights]\nweights = [\"w5\"]\nperturb = 0.2\n" + ok_w,
        "[sweep_weights]\nweights = [\"w1\", \"w_ss\"]\nperturb = 0.2\n" + ok_w,
        "[sweep_weights]\nweights = \"w1\"\nperturb = 1.0\n" + ok_w,
        std::string("[sweep_weights]\nweights = \"w1\"\nperturb = 0.2\noptimizer = \"x\"\nruns = 1\n"),
        "[sweep_weights]\nweights = \"w1\"\n" + ok_w}) {
    auto d = ConfigDoc::parse(bad, "bad.toml");
    EXPECT_THROW(read_sweep_weights(d->root().child("sweep_weights"), 0), ConfigError) << bad;
  }
  try {
    auto d = ConfigDoc::parse("[study]\noptimizers = [\"aspso\", \"foo\"]\nruns = 2\n", "bad.toml");
    read_study(d->root().child("study"), 0);
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.toml: study.optimizers[1] = \"foo\": must be one of aspso, pso"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(canonical_weight_name("w2"), "w_tv");
  EXPECT_EQ(canonical_weight_name("w3"), "w_os");
  EXPECT_THROW(canonical_weight_name("w_xx"), std::invalid_argument);
  EXPECT_EQ(split_list(" a, b ,,c "), (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace armtune
