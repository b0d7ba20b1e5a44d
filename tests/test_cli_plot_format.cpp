// --plot-format png|svg|pdf (issue 12): each format writes files with its own magic bytes from the
// same scripts, on a command that plots runs (simulate) and one that plots a tuning (tune); an
// unknown format is refused in one line with exit 2 before anything is written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "cli_helpers.hpp"

namespace fs = std::filesystem;
using namespace armtune::test;

namespace {
[[maybe_unused]] const auto* const kScratch = add_scratch_dir("armtune_cli_plot_format_");

const std::string kConfig = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";
const std::string kShort = " --plant analytic --set scenario.horizon=0.5 --set metrics.t_ss=0.2";

bool have_gnuplot() { return std::system("gnuplot --version >/dev/null 2>&1") == 0; }

// Whether the file starts like a file of `format`.
bool has_magic(const fs::path& p, const std::string& format) {
  const std::string head = read_text(p).substr(0, 512);
  if (format == "png") return head.rfind("\x89PNG\r\n\x1a\n", 0) == 0;
  if (format == "pdf") return head.rfind("%PDF-", 0) == 0;
  return head.find("<svg") != std::string::npos && head.find("<?xml") != std::string::npos;
}
}  // namespace

TEST(CliPlotFormat, EachFormatWritesItsOwnFileType) {
  if (!have_gnuplot()) GTEST_SKIP() << "gnuplot not found";
  for (const std::string format : {"png", "svg", "pdf"}) {
    const std::string out = "sim_" + format;
    const CliOutput r =
        run_cli("simulate --config " + kConfig + kShort + " --plots --plot-format " + format + " --out " + out, out);
    ASSERT_EQ(r.code, 0) << format << ": " << r.err;
    for (const char* fig : {"tracking", "errors", "torques"}) {
      const fs::path f = scratch_dir() / out / (std::string(fig) + "." + format);
      ASSERT_TRUE(fs::exists(f)) << f;
      EXPECT_TRUE(has_magic(f, format)) << f;
      EXPECT_NE(r.out.find(f.filename().string()), std::string::npos) << r.out;  // the figure printed is the file
    }
    for (const std::string other : {"png", "svg", "pdf"}) {
      EXPECT_TRUE(other == format || !fs::exists(scratch_dir() / out / ("errors." + other))) << other;
    }
  }
  const CliOutput t =
      run_cli("tune --config " + kConfig + kShort +
                  " --set tuning.aspso.swarm_size=4 --budget 4 --plots --plot-format svg --out tune_svg",
              "tune_svg");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(has_magic(scratch_dir() / "tune_svg" / "convergence.svg", "svg"));
}

TEST(CliPlotFormat, UnknownFormatIsRefusedInOneLine) {
  for (const std::string cmd : {"simulate", "compare"}) {
    const CliOutput r =
        run_cli(cmd + " --config " + kConfig + kShort + " --plots --plot-format tiff --out bad", "bad_" + cmd);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find("--plot-format"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(scratch_dir() / "bad"));
  }
}
