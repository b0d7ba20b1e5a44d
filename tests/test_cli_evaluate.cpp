// armtune evaluate (issue 13), run as a separate process: J and the per-joint metrics of every CSV
// row; the header's column order does not change a J bit; J agrees with --lanes 1 to 1e-9
// relative; bad headers, column counts and values exit 2 with one line naming the file,
// row and column, and write nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"

namespace armtune {
namespace {

namespace fs = std::filesystem;

const std::string kPaper = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";
const std::string kShort = " --plant analytic --set scenario.horizon=0.4 --set metrics.t_ss=0.2";

[[maybe_unused]] const auto* const kScratch = test::add_scratch_dir("armtune_ctl_eval_");

std::string write_points(const std::string& name, const std::string& text) {
  const fs::path p = test::scratch_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// The paper's 15 tuned coordinates, in the config's order; rows in the box.
const std::string kHeader = "kp,ki,mu,eta1,eta2,eta3,eta4,eta5,eta6,gamma1,gamma2,gamma3,gamma4,gamma5,gamma6\n";
const std::string kRow1 = "20,10,0.5,30,30,30,20,20,20,5,5,5,1,1,1\n";
const std::string kRow2 = "40,50,0.3,60,10,80,5,50,20,50,2,8,3,1.5,0.7\n";

std::vector<std::vector<std::string>> rows_of(const std::string& csv) {
  std::vector<std::vector<std::string>> out;
  for (const std::string& l : test::lines(csv))
    if (!l.empty()) out.push_back(test::split_csv(l));
  return out;
}

TEST(CliEvaluate, RowsGiveJAndMetricsWhateverTheColumnOrder) {
  const std::string a = write_points("a.csv", kHeader + kRow1 + kRow2);
  const test::CliOutput o = test::run_cli("evaluate --config '" + kPaper + "' --points '" + a + "'" + kShort, "ev_a");
  ASSERT_EQ(o.code, 0) << o.err;
  const auto rows = rows_of(o.out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0][0], "row");
  EXPECT_EQ(rows[0][1], "J");
  EXPECT_EQ(rows[0][2], "status");
  EXPECT_EQ(rows[0].size(), 3u + 6u * 4u);
  EXPECT_EQ(rows[1][0], "1");
  EXPECT_EQ(rows[2][0], "2");
  EXPECT_NE(rows[1][1], rows[2][1]) << "two points, two costs";
  // The same points with the columns reversed.
  const std::string rev_header = "gamma6,gamma5,gamma4,gamma3,gamma2,gamma1,eta6,eta5,eta4,eta3,eta2,eta1,mu,ki,kp\n";
  const std::string b = write_points("b.csv", rev_header + "1,1,1,5,5,5,20,20,20,30,30,30,0.5,10,20\n");
  const test::CliOutput ob = test::run_cli("evaluate --config '" + kPaper + "' --points '" + b + "'" + kShort, "ev_b");
  ASSERT_EQ(ob.code, 0) << ob.err;
  EXPECT_EQ(rows_of(ob.out)[1][1], rows[1][1]);
  // --lanes 1: the scalar path agrees to 1e-9 relative.
  const test::CliOutput os =
      test::run_cli("evaluate --lanes 1 --config '" + kPaper + "' --points '" + a + "'" + kShort, "ev_s");
  ASSERT_EQ(os.code, 0) << os.err;
  for (int r : {1, 2}) {
    const double lane = std::stod(rows[r][1]), scalar = std::stod(rows_of(os.out)[r][1]);
    EXPECT_LE(std::abs(lane - scalar), 1e-9 * std::max(1.0, std::abs(scalar))) << r;
  }
}

TEST(CliEvaluate, WritesEvaluationsCsvIntoOut) {
  const std::string a = write_points("c.csv", kHeader + kRow1);
  const fs::path out = test::scratch_dir() / "ev_out";
  const test::CliOutput o = test::run_cli(
      "evaluate --config '" + kPaper + "' --points '" + a + "' --out '" + out.string() + "' --threads 2" + kShort,
      "ev_out");
  ASSERT_EQ(o.code, 0) << o.err;
  const auto rows = test::nonempty_lines(out / "evaluations.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].rfind("row,J,status,max_abs_e1,mae_ss1", 0), 0u) << rows[0];
}

TEST(CliEvaluate, BadInputExitsTwoNamingFileRowAndColumn) {
  const struct {
    std::string name, text, says;
  } cases[] = {
      {"bad_header.csv", "kp,ki,mu,eta1,eta2,eta3,eta4,eta5,eta6,gamma1,gamma2,gamma3,gamma4,gamma5,zeta\n" + kRow1,
       "header, column 15: \"zeta\""},
      {"short_row.csv", kHeader + "20,10,0.5\n", "row 1: 3 columns: must be 15"},
      {"out_of_range.csv", kHeader + kRow1 + "20,10,1.5,30,30,30,20,20,20,5,5,5,1,1,1\n",
       "row 2, column 3 (mu) = 1.5: must be in [0.1, 0.9]"},
      {"not_a_number.csv", kHeader + "20,ten,0.5,30,30,30,20,20,20,5,5,5,1,1,1\n", "row 1, column 2 (ki) = \"ten\""},
      {"no_header.csv", kRow1, "row 1: a header of the tuned coordinates"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string p = write_points(c.name, c.text);
    const fs::path out = test::scratch_dir() / ("out_" + c.name);
    const test::CliOutput o = test::run_cli(
        "evaluate --config '" + kPaper + "' --points '" + p + "' --out '" + out.string() + "'" + kShort, "ev_bad");
    EXPECT_EQ(o.code, 2);
    EXPECT_NE(o.err.find(p + ": " + c.says), std::string::npos) << o.err;
    EXPECT_EQ(test::lines(o.err).size(), 1u) << o.err;
    EXPECT_FALSE(fs::exists(out)) << "nothing written";
  }
  // Normalised rows must lie in [0, 1].
  const std::string p = write_points("norm.csv", "0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,0.5,1.2\n");
  const test::CliOutput o =
      test::run_cli("evaluate --normalised --config '" + kPaper + "' --points '" + p + "'" + kShort, "ev_norm");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("row 1, column 15 (gamma6) = 1.2: must be in [0, 1]"), std::string::npos) << o.err;
}

}  // namespace
}  // namespace armtune
