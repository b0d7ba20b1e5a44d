// The per-law tuning spaces of configs/paper.toml ([[tuning.space.<law>]], issue 11): each law's
// space loads with the documented dimension and names, and a θ written to a best_params.toml and
// read back with --params gives every tuned value bit for bit; a space of another law, the old
// [[tuning.parameter]] form and a space missing for tuning.law are refused; an optimum on a bound
// is reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "armtune/config/document.hpp"
#include "armtune/optimisers/readers/tuning_reader.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"
#include "armtune/toolkit/readers/params_file.hpp"

namespace armtune {
namespace {

const std::string kPaper = std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml";

TuningConfig tuning_of(const std::string& law, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"tuning.law=\"" + law + "\""};
  sets.insert(sets.end(), extra.begin(), extra.end());
  auto doc = ConfigDoc::load(kPaper, sets);
  return read_tuning(doc->root().child("tuning"), 6);
}

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(TuningSpaces, EveryLawHasItsSpaceWithTheDocumentedDimension) {
  const std::vector<std::pair<std::string, std::size_t>> expected = {
      {"itsmc", 8}, {"st-itsmc", 14}, {"rbf-iitsmc", 15}, {"computed-torque", 12}};
  for (const auto& [law, dim] : expected) {
    const TuningConfig t = tuning_of(law);
    EXPECT_EQ(t.space.dimension(), dim) << law;
    EXPECT_STREQ(law_to_string(t.space.law()), law.c_str());
    EXPECT_EQ(t.spaces.size(), 4u) << "every space of the file is read";
  }
  const std::vector<std::string> st = tuning_of("st-itsmc").space.labels();
  EXPECT_EQ(st.front(), "K1");
  EXPECT_EQ(st.back(), "k26");
}

TEST(TuningSpaces, BestParamsRoundTripsEveryTunedValueBitForBit) {
  const std::string dir = std::filesystem::temp_directory_path() / ("armtune_spaces_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const char* law_name : {"computed-torque", "itsmc", "st-itsmc", "rbf-iitsmc"}) {
    Law law = Law::rbf_iitsmc;
    ASSERT_TRUE(string_to_law(law_name, &law));
    const TuningConfig t = tuning_of(law_name);
    LoadOptions lo;
    lo.controller = law_name;
    lo.check_unknown = false;
    const Experiment x = load_experiment(kPaper, lo);
    std::vector<double> theta(t.space.dimension());
    for (double& v : theta) v = u(rng);
    theta.front() = 1.0;  // a bound, where pow rounding is clamped
    ControllerSpec spec = x.controllers.at(law);
    t.space.apply(theta.data(), spec);
    const std::string file = dir + "/" + law_name + ".toml";
    std::ofstream(file) << params_toml(spec, 6);

    lo.params_file = file;
    const Experiment back = load_experiment(kPaper, lo);
    const std::vector<double> phys = t.space.to_physical(theta.data());
    const std::vector<const ParameterDef*> tuned = t.space.tuned();
    for (std::size_t k = 0; k < tuned.size(); ++k)
      EXPECT_EQ(bits(get_parameter(back.selected(), tuned[k]->name, tuned[k]->joint)), bits(phys[k]))
          << law_name << " " << tuned[k]->label();
  }
  std::filesystem::remove_all(dir);
}

TEST(TuningSpaces, RefusesTheOldFormAnotherLawsNamesAndAMissingSpace) {
  auto message = [](const std::vector<std::string>& sets) {
    try {
      auto doc = ConfigDoc::load(kPaper, sets);
      read_tuning(doc->root().child("tuning"), 6);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({"tuning.parameter=[{name=\"kp\",joint=0,tuned=true,lower=1.0,upper=2.0,scale=\"log\"}]"})
                .find("[[tuning.space.<law>]]"),
            std::string::npos);
  // ki is a parameter of rbf-iitsmc, not of itsmc
  EXPECT_NE(message({"tuning.space.itsmc=[{name=\"ki\",joint=0,tuned=true,lower=1.0,upper=2.0,scale=\"log\"}]"})
                .find("tuning.space.itsmc[0] (ki)"),
            std::string::npos);
  EXPECT_NE(message({"tuning.space.pid=[{name=\"kp\",joint=0,tuned=true,lower=1.0,upper=2.0,scale=\"log\"}]"})
                .find("tuning.space.pid (set with --set): not a law"),
            std::string::npos);
  EXPECT_NE(message({"tuning.space={rbf-iitsmc=[{name=\"kp\",joint=0,tuned=true,lower=1.0,upper=2.0,scale=\"log\"}]}",
                     "tuning.law=\"itsmc\""})
                .find("missing the space of tuning.law = \"itsmc\""),
            std::string::npos);
}

TEST(TuningSpaces, AnOptimumOnABoundIsReported) {
  const TuningConfig t = tuning_of("itsmc");
  std::vector<double> x(t.space.dimension(), 0.5);
  EXPECT_TRUE(t.space.on_bound(x.data()).empty());
  x[0] = 0.0;
  x[7] = 1.0;
  const std::vector<std::string> b = t.space.on_bound(x.data());
  ASSERT_EQ(b.size(), 2u);
  EXPECT_EQ(b[0], "K1 = 2 (lower bound)");
  EXPECT_EQ(b[1], "eta6 = 10000 (upper bound)");
  x[7] = 1.0 - 2.0 * kOnBoundTolerance;
  EXPECT_EQ(t.space.on_bound(x.data()).size(), 1u);
}

}  // namespace
}  // namespace armtune
