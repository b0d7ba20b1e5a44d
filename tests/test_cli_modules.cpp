// The armtune binary keeps Ceres in a module it opens only for curve fits (cli/module_loader.hpp,
// analysis/curve_solver.hpp): the binary needs none of Ceres's shared libraries, the module
// solves with the bits of the library's own solve_curve, a sweep's fits go through it, and a
// binary without it refuses sweep-boundary before any work (exit 2, one line, nothing written).
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "armtune/analysis/curve_solver.hpp"
#include "cli_helpers.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;

[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_modules_cli_");

const std::string kSweep = std::string("sweep-boundary --config '") + ARMTUNE_SOURCE_DIR +
                           "/configs/paper.toml' --plant analytic --set scenario.horizon=0.5 --set metrics.t_ss=0.2 "
                           "--set metrics.chatter_window=0.01 --param Phi --points 5 --threads 1";

TEST(CliModules, TheBinaryNeedsNoneOfCeressLibraries) {
  const test::CliOutput deps = test::run_shell(std::string("readelf -d '") + ARMTUNE_CLI + "'", "readelf");
  ASSERT_EQ(deps.code, 0) << deps.err;
  ASSERT_NE(deps.out.find("NEEDED"), std::string::npos) << deps.out;
  for (const char* lib : {"libglog", "libspqr", "libcholmod", "libcxsparse", "liblapack", "libceres", "libmpi"})
    EXPECT_EQ(deps.out.find(lib), std::string::npos) << lib;
}

// Problems of each model: bounds on c, a fixed c, a robust loss, and a start at a bound.
std::vector<detail::CurveProblem> problems() {
  std::vector<detail::CurveProblem> out;
  const std::vector<double> x = {0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0};
  for (int k = 0; k < 5; ++k) {
    detail::CurveProblem p;
    p.model = k == 1 ? CurveModel::loglinear : (k == 3 ? CurveModel::powerlaw : CurveModel::power);
    for (std::size_t i = 0; i < x.size(); ++i) {
      p.log_x.push_back(std::log(x[i]));
      p.y.push_back(0.2 + 0.5 * std::pow(x[i], 0.7) + 0.01 * std::sin(3.0 * static_cast<double>(i) + k));
    }
    p.theta = p.model == CurveModel::power ? std::vector<double>{0.1, 0.4, 1.0} : std::vector<double>{0.3, 0.5};
    p.exponent_index = p.model == CurveModel::power ? 2 : (p.model == CurveModel::powerlaw ? 1 : -1);
    p.exponent_min = k == 4 ? 1.0 : -5.0;  // k = 4: the exponent ends on its bound
    p.exponent_max = 5.0;
    p.fix_exponent = k == 2;
    p.loss = k == 3 ? "huber" : "none";
    p.loss_scale = 0.05;
    p.max_iterations = 200;
    out.push_back(p);
  }
  return out;
}

TEST(CliModules, TheModuleSolvesWithTheBitsOfTheLibrarysSolve) {
  const std::string path = fs::path(ARMTUNE_CLI).parent_path() / "armtune_curve_fit.so";
  void* h = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  ASSERT_NE(h, nullptr) << ::dlerror();
  using Solve = void (*)(detail::CurveProblem&, detail::CurveSolution&);
  const auto module_solve = reinterpret_cast<Solve>(::dlsym(h, "armtune_solve_curve"));
  ASSERT_NE(module_solve, nullptr);
  for (detail::CurveProblem p : problems()) {
    SCOPED_TRACE(curve_model_name(p.model) + " " + p.loss + (p.fix_exponent ? " fixed c" : ""));
    detail::CurveProblem q = p;
    detail::CurveSolution a, b;
    detail::solve_curve(p, a);
    module_solve(q, b);
    EXPECT_TRUE(a.converged) << a.report;
    EXPECT_EQ(p.theta, q.theta);
    EXPECT_EQ(a.final_cost, b.final_cost);
    EXPECT_EQ(a.report, b.report);
    EXPECT_EQ(a.covariance_ok, b.covariance_ok);
    EXPECT_EQ(a.covariance, b.covariance);
  }
}

TEST(CliModules, ASweepFitsThroughTheModuleAndABinaryWithoutItRefuses) {
  const fs::path d = test::scratch_dir() / "sweep";
  const test::CliOutput r = test::run_cli(kSweep + " --out '" + d.string() + "'", "sweep");
  ASSERT_EQ(r.code, 0) << r.err;
  std::ifstream f(d / "fit.json");
  const auto j = nlohmann::json::parse(f);
  ASSERT_EQ(j["curves"].size(), 12u);
  for (const auto& c : j["curves"]) {
    EXPECT_TRUE(c["ok"].get<bool>()) << c.dump();
    EXPECT_NE(c.value("report", "").find("Ceres Solver Report"), std::string::npos) << c.dump();
  }

  const std::string alone = test::armtune_without_modules();
  const fs::path none = test::scratch_dir() / "sweep_no_module";
  const test::CliOutput bad = test::run_shell(alone + " " + kSweep + " --out '" + none.string() + "'", "alone");
  EXPECT_EQ(bad.code, 2) << bad.out << bad.err;
  EXPECT_NE(bad.err.find("sweep-boundary: cannot load the module armtune_curve_fit.so"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(none));
  const test::CliOutput plain = test::run_shell(alone + " --version", "alone_version");
  EXPECT_EQ(plain.code, 0) << "commands that fit nothing run without the module";
}

}  // namespace
}  // namespace armtune
