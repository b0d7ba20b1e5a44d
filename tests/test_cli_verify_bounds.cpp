// `armtune verify-bounds` as a user runs it (issue 6): the built binary (ARMTUNE_CLI) is run with
// popen; its JSON is checked against the closed forms of method.md §2.1 computed here independently and
// against hand-computed Corollary 1 intervals; exit codes 0/2/3; --table files; --run on a
// synthetic run directory whose extreme values are known; nothing written on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"

namespace {

namespace fs = std::filesystem;
using armtune::test::CliOutput;
using armtune::test::fresh_temp_dir;
using armtune::test::run_cli_stdout;

nlohmann::json cli_json(const std::string& args, int expect_code) {
  const CliOutput r = run_cli_stdout(args);
  EXPECT_EQ(r.code, expect_code) << args << "\n" << r.out;
  try {
    return nlohmann::json::parse(r.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not JSON (" << e.what() << "): " << r.out;
    return {};
  }
}

// method.md §2.1 closed forms, written out here.
double L_closed(double a, double d) { return (1 + a) * std::pow(d, a - 1); }
double E_closed(double a, double d) { return std::pow(a, a) / std::pow(1 + a, 1 + a) * std::pow(d, a); }
double phi(double x, double a, double d) {
  const double r = std::max(-1.0, std::min(1.0, x / d));
  return std::pow(std::fabs(x), a) * r;
}
double psi(double x, double a) { return x == 0 ? 0.0 : std::copysign(std::pow(std::fabs(x), a), x); }

std::string scratch(const std::string& name) { return fresh_temp_dir("armtune_test_vb_", name); }

TEST(CliVerifyBounds, JsonOfOneCheck) {
  const auto j = cli_json("verify-bounds --alpha 0.6 --delta 0.01 --eps-max 0.01 --lip-max 100 --json", 0);
  for (const char* key : {"alpha", "delta", "lipschitz_bound", "error_bound", "lipschitz_observed", "error_observed",
                          "checks", "interval", "feasible"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["alpha"].get<double>(), 0.6);
  EXPECT_DOUBLE_EQ(j["delta"].get<double>(), 0.01);
  // L(0.6, 0.01) = 1.6·0.01^-0.4 = 1.6·10^0.8 = 10.0953…; E = 0.6^0.6/1.6^1.6·0.01^0.6.
  EXPECT_NEAR(j["lipschitz_bound"].get<double>(), 1.6 * std::pow(10.0, 0.8), 1e-12);
  EXPECT_NEAR(j["lipschitz_bound"].get<double>(), 10.0953, 1e-4);
  EXPECT_NEAR(j["error_bound"].get<double>(), E_closed(0.6, 0.01), 1e-15);
  EXPECT_NEAR(j["error_bound"].get<double>(), 0.0218927, 1e-7);
  for (const char* b : {"lipschitz", "error"}) {
    const double bound = j[std::string(b) + "_bound"].get<double>();
    const double obs = j[std::string(b) + "_observed"].get<double>();
    EXPECT_LE(obs, bound * (1 + 1e-12)) << b;
    EXPECT_GE(obs, bound * (1 - 1e-9)) << b;
  }
  for (const char* c : {"continuous", "odd", "sign_preserving", "lipschitz_not_exceeded", "lipschitz_attained",
                        "error_not_exceeded", "error_attained"})
    EXPECT_TRUE(j["checks"].at(c).get<bool>()) << c;
  // C¹ fails at |x| = δ and is reported apart from the checks (it does not set the exit code).
  EXPECT_FALSE(j["checks"].contains("c1"));
  EXPECT_FALSE(j["measured_properties"]["c1"].get<bool>());
  EXPECT_NEAR(j["measured_properties"]["derivative_jump_at_delta"].get<double>(), std::pow(0.01, -0.4), 1e-6);
  // Corollary 1 by hand: lo = (1.6/100)^(1/0.4) = 0.016^2.5 = 3.2382e-5;
  // hi = (0.01·1.6^1.6/0.6^0.6)^(1/0.6) = 0.028820^(5/3) = 2.7092e-3. δ = 0.01 lies above it.
  ASSERT_EQ(j["interval"].size(), 2u);
  EXPECT_NEAR(j["interval"][0].get<double>(), 3.23817e-5, 1e-9);
  EXPECT_NEAR(j["interval"][1].get<double>(), 2.70916e-3, 1e-8);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_FALSE(j["delta_in_interval"].get<bool>());
  // A δ inside it.
  const auto k = cli_json("verify-bounds --alpha 0.6 --delta 0.001 --eps-max 0.01 --lip-max 100 --json", 0);
  EXPECT_TRUE(k["delta_in_interval"].get<bool>());
  EXPECT_FALSE(cli_json("verify-bounds --alpha 0.6 --delta 0.001 --json", 0).contains("interval"));
}

TEST(CliVerifyBounds, PropertyOverRandomAlphaDelta) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ua(0.05, 0.95), ud(-4.0, 1.0);
  for (int t = 0; t < 6; ++t) {
    const double a = ua(rng), d = std::pow(10.0, ud(rng));
    char args[160];
    std::snprintf(args, sizeof args, "verify-bounds --alpha %.17g --delta %.17g --json", a, d);
    const auto j = cli_json(args, 0);
    const double L = L_closed(a, d), E = E_closed(a, d);
    EXPECT_NEAR(j["lipschitz_bound"].get<double>(), L, 1e-12 * L) << args;
    EXPECT_NEAR(j["error_bound"].get<double>(), E, 1e-12 * E) << args;
    EXPECT_LE(j["lipschitz_observed"].get<double>(), L * (1 + 1e-12)) << args;
    EXPECT_GE(j["lipschitz_observed"].get<double>(), L * (1 - 1e-9)) << args;
    EXPECT_LE(j["error_observed"].get<double>(), E * (1 + 1e-12)) << args;
    EXPECT_GE(j["error_observed"].get<double>(), E * (1 - 1e-9)) << args;
    // Where the maxima sit: |x| → δ for L, |x| = αδ/(1+α) for E.
    EXPECT_NEAR(std::fabs(j["lipschitz_observed_at"].get<double>()), d, 1e-6 * d) << args;
    EXPECT_NEAR(std::fabs(j["error_observed_at"].get<double>()), a * d / (1 + a), 1e-4 * d) << args;
    EXPECT_TRUE(j["theorem_holds"].get<bool>());
  }
}

TEST(CliVerifyBounds, ExitCodes) {
  EXPECT_EQ(run_cli_stdout("verify-bounds --alpha 0.6 --delta 0.01").code, 0);
  // Bad input: 2.
  for (const char* bad :
       {"--alpha 1.2 --delta 0.01", "--alpha 0 --delta 0.01", "--alpha 1 --delta 0.01", "--alpha 0.6 --delta 0",
        "--alpha 0.6 --delta -1", "--alpha 0.6", "--alpha 0.6 --delta 0.01 --eps-max 0.01",
        "--alpha 0.6 --delta 0.01 --eps-max 0 --lip-max 10", "--alpha 0.6 --delta 0.01 --eps-max 0.01 --lip-max -3",
        "--alpha x --delta 0.01", "--alphas 0.5"})
    EXPECT_EQ(run_cli_stdout(std::string("verify-bounds ") + bad).code, 2) << bad;
  // Empty interval: α = 0.6, ε̄ = 1e-4, L̄ = 10: lo = 0.16^2.5 = 1.02e-2 > hi = (2.882e-4)^(5/3) = 1.2575e-6.
  const auto j = cli_json("verify-bounds --alpha 0.6 --delta 0.01 --eps-max 1e-4 --lip-max 10 --json", 3);
  EXPECT_FALSE(j["feasible"].get<bool>());
  EXPECT_NEAR(j["interval"][0].get<double>(), std::pow(0.16, 2.5), 1e-12);
  EXPECT_NEAR(j["interval"][0].get<double>(), 1.024e-2, 1e-5);
  EXPECT_NEAR(j["interval"][1].get<double>(), 1.2575e-6, 1e-9);
  EXPECT_EQ(run_cli_stdout("verify-bounds --alpha 0.6 --delta 0.01 --eps-max 1e-4 --lip-max 10").code, 3);
}

TEST(CliVerifyBounds, TableFromFlagsAndConfig) {
  const std::string dir = scratch("table");
  const CliOutput r = run_cli_stdout("verify-bounds --table --alphas 0.2,0.5,0.8 --deltas 1e-3,1e-2,1e-1 --out " + dir);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("| α | δ |"), std::string::npos);  // the markdown is printed
  std::ifstream csv(dir + "/bounds_table.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("alpha,delta,lipschitz_bound", 0), 0u);
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty()) continue;
    ++rows;
    double a, d, L, Ln, E, En;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf", &a, &d, &L, &Ln, &E, &En), 6) << line;
    EXPECT_NEAR(L, L_closed(a, d), 1e-12 * L);
    EXPECT_NEAR(E, E_closed(a, d), 1e-12 * E);
    EXPECT_NE(line.find(",true"), std::string::npos);
  }
  EXPECT_EQ(rows, 9);
  EXPECT_TRUE(fs::exists(dir + "/bounds_table.md"));
  fs::remove_all(dir);

  // The shipped grid, as JSON.
  const auto j =
      cli_json(std::string("verify-bounds --table --json --config ") + ARMTUNE_SOURCE_DIR + "/configs/bounds.toml", 0);
  EXPECT_TRUE(j["all_hold"].get<bool>());
  EXPECT_GE(j["rows"].size(), 4u);
}

TEST(CliVerifyBounds, NothingWrittenOnBadInput) {
  const std::string dir = scratch("bad");
  EXPECT_EQ(run_cli_stdout("verify-bounds --table --alphas 0.5,1.5 --deltas 0.01 --out " + dir).code, 2);
  EXPECT_EQ(run_cli_stdout("verify-bounds --table --alphas 0.5 --deltas 0.01,-1 --out " + dir).code, 2);
  EXPECT_EQ(run_cli_stdout("verify-bounds --table --alphas 0.5,abc --deltas 0.01 --out " + dir).code, 2);
  EXPECT_EQ(run_cli_stdout("verify-bounds --table --out " + dir).code, 2);  // no grid at all
  // A config whose [bounds] is wrong, or has an unknown key.
  const std::string cfg = scratch("bad.toml");
  std::ofstream(cfg) << "[bounds]\nalphas = [0.5]\ndeltas = [0.01]\nsamples = 3\n";
  EXPECT_EQ(run_cli_stdout("verify-bounds --table --config " + cfg + " --out " + dir).code, 2);
  std::ofstream(cfg) << "[bounds]\nalphas = [0.5, 1.0]\ndeltas = [0.01]\n";
  EXPECT_EQ(run_cli_stdout("verify-bounds --table --config " + cfg + " --out " + dir).code, 2);
  EXPECT_FALSE(fs::exists(dir));
  fs::remove(cfg);
}

// A synthetic run directory: e1 passes through the error peak |x| = αδ/(1+α) exactly, e2 stays
// outside the layer (φ = ψ there), e3 straddles the layer edge δ with a close pair.
TEST(CliVerifyBounds, AlongARecordedRun) {
  const std::string dir = scratch("run");
  fs::create_directories(dir);
  const double a = 0.6, d = 0.01;
  nlohmann::json rec;
  rec["controller"] = "rbf-iitsmc";
  rec["config"]["controllers"]["rbf-iitsmc"] = {{"alpha", a}, {"delta", d}};
  std::ofstream(dir + "/record.json") << rec.dump();
  std::vector<std::vector<double>> e(3);
  for (int k = 0; k <= 200; ++k) {
    const double t = k / 200.0;
    e[0].push_back(0.03 * std::cos(3.0 * t));
    e[1].push_back(0.02 + 0.05 * t);
    e[2].push_back(0.009 + 0.0001 * (k % 3));
  }
  e[0][57] = -a * d / (1 + a);                // the exact peak of |φ − ψ|
  e[2][100] = d * (1 - 1e-7), e[2][101] = d;  // a pair just inside the layer edge
  {
    std::ofstream ts(dir + "/timeseries.csv");
    ts << "t,q1,q2,q3,e1,e2,e3,tau1,tau2,tau3\n";
    ts.precision(17);
    for (std::size_t k = 0; k < e[0].size(); ++k)
      ts << k * 1e-3 << ",0,0,0," << e[0][k] << "," << e[1][k] << "," << e[2][k] << ",0,0,0\n";
  }
  const auto j = cli_json("verify-bounds --run " + dir + " --json", 0);
  EXPECT_DOUBLE_EQ(j["alpha"].get<double>(), a);
  EXPECT_DOUBLE_EQ(j["delta"].get<double>(), d);
  ASSERT_EQ(j["joints"].size(), 3u);
  const double E = E_closed(a, d), L = L_closed(a, d);
  for (int i = 0; i < 3; ++i) {
    double emax = 0, qmax = 0;  // independent scan (window 8)
    for (std::size_t k = 0; k < e[i].size(); ++k) {
      emax = std::max(emax, std::fabs(phi(e[i][k], a, d) - psi(e[i][k], a)));
      for (std::size_t m = k + 1; m < e[i].size() && m <= k + 8; ++m)
        if (e[i][m] != e[i][k])
          qmax = std::max(qmax, std::fabs(phi(e[i][m], a, d) - phi(e[i][k], a, d)) / std::fabs(e[i][m] - e[i][k]));
    }
    const auto& jj = j["joints"][i];
    EXPECT_NEAR(jj["error_observed"].get<double>(), emax, 1e-12 * E + 1e-17) << i;
    EXPECT_NEAR(jj["lipschitz_observed"].get<double>(), qmax, 1e-6 * L) << i;
    EXPECT_TRUE(jj["checks"]["error_within"].get<bool>());
    EXPECT_TRUE(jj["checks"]["lipschitz_within"].get<bool>());
  }
  EXPECT_NEAR(j["joints"][0]["error_observed"].get<double>(), E, 1e-12 * E);  // attained
  EXPECT_LT(j["joints"][1]["error_observed"].get<double>(), 1e-15);           // outside the layer
  EXPECT_NEAR(j["joints"][2]["lipschitz_observed"].get<double>(), L, 1e-6 * L);
  // Flags override the record; a record without the law's values needs them.
  EXPECT_DOUBLE_EQ(cli_json("verify-bounds --run " + dir + " --delta 0.02 --json", 0)["delta"].get<double>(), 0.02);
  std::ofstream(dir + "/record.json") << "{\"config\": {}}";
  EXPECT_EQ(run_cli_stdout("verify-bounds --run " + dir).code, 2);
  EXPECT_EQ(run_cli_stdout("verify-bounds --run " + dir + " --alpha 0.6 --delta 0.01").code, 0);
  EXPECT_EQ(run_cli_stdout("verify-bounds --run " + dir + "/missing").code, 2);
  fs::remove_all(dir);
}

}  // namespace
