// Control-law parameters: validation naming the parameter and its value, the law table's
// names, per-joint flags and ranges, set/get round trips (method.md §3).
#include <gtest/gtest.h>

#include "controller_fixtures.hpp"

namespace armtune {
namespace {

using namespace ctrl_test;  // NOLINT: the shared test fixtures
using Eigen::MatrixXd;
using Eigen::VectorXd;

// ============================================================================ parameters

void expect_rejected(const TestSpec& test_spec, const std::string& name) {
  const ControllerSpec spec = spec_of(test_spec);
  const ArmModel nominal = test::ur3_nominal();
  try {
    validate(spec, kN);
    ADD_FAILURE() << "validate accepted bad " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_controller(spec, nominal, 1e-4), std::invalid_argument) << name;
}

TEST(ControllerParameters, BadValuesAreRejectedNamingTheParameter) {
  for (const std::string& law : law_names()) EXPECT_NO_THROW(validate(spec_of(paper_spec(law)), kN)) << law;
  struct Case {
    const char* law;
    const char* name;
    void (*mutate)(TestSpec&);
  };
  const Case cases[] = {
      {"rbf-iitsmc", "mu", [](TestSpec& s) { s.mu = 1.0; }},
      {"rbf-iitsmc", "mu", [](TestSpec& s) { s.mu = 0.0; }},
      {"rbf-iitsmc", "mu", [](TestSpec& s) { s.mu = std::nan(""); }},
      {"rbf-iitsmc", "alpha", [](TestSpec& s) { s.alpha = 0.0; }},
      {"rbf-iitsmc", "alpha", [](TestSpec& s) { s.alpha = 1.0; }},
      {"itsmc", "alpha", [](TestSpec& s) { s.alpha = 0.0; }},
      {"st-itsmc", "alpha", [](TestSpec& s) { s.alpha = 1.2; }},
      {"rbf-iitsmc", "delta", [](TestSpec& s) { s.delta = 0.0; }},
      {"rbf-iitsmc", "delta", [](TestSpec& s) { s.delta = -0.01; }},
      {"rbf-iitsmc", "Phi", [](TestSpec& s) { s.Phi[2] = 0.0; }},
      {"itsmc", "Phi", [](TestSpec& s) { s.Phi[0] = -0.05; }},
      {"rbf-iitsmc", "eta", [](TestSpec& s) { s.eta[3] = -1.0; }},
      {"rbf-iitsmc", "kp", [](TestSpec& s) { s.kp[0] = -20.0; }},
      {"rbf-iitsmc", "ki", [](TestSpec& s) { s.ki[5] = -1.0; }},
      {"rbf-iitsmc", "gamma", [](TestSpec& s) { s.rbf.gamma[1] = -5.0; }},
      {"rbf-iitsmc", "sigma", [](TestSpec& s) { s.rbf.sigma = -0.01; }},
      {"rbf-iitsmc", "K", [](TestSpec& s) { s.K[4] = std::nan(""); }},
      {"itsmc", "K1", [](TestSpec& s) { s.K1[0] = -1.0; }},
      {"itsmc", "K2", [](TestSpec& s) { s.K2[1] = -1.0; }},
      {"st-itsmc", "k1", [](TestSpec& s) { s.k1[2] = -1.0; }},
      {"st-itsmc", "k2", [](TestSpec& s) { s.k2[5] = -1.0; }},
      {"computed-torque", "kp", [](TestSpec& s) { s.ct_kp[0] = -1.0; }},
      {"computed-torque", "kd", [](TestSpec& s) { s.ct_kd[0] = -1.0; }},
      // wrong vector length
      {"rbf-iitsmc", "eta", [](TestSpec& s) { s.eta = VectorXd::Constant(5, 30.0); }},
      {"itsmc", "K", [](TestSpec& s) { s.K = VectorXd::Constant(7, 10.0); }},
      {"st-itsmc", "k2", [](TestSpec& s) { s.k2 = VectorXd(); }},
      {"rbf-iitsmc", "gamma", [](TestSpec& s) { s.rbf.gamma = VectorXd::Constant(5, 50.0); }},
      {"computed-torque", "kd", [](TestSpec& s) { s.ct_kd = VectorXd::Constant(3, 40.0); }},
  };
  for (const Case& c : cases) {
    TestSpec s = paper_spec(c.law);
    c.mutate(s);
    SCOPED_TRACE(std::string(c.law) + "." + c.name);
    expect_rejected(s, c.name);
  }
}

TEST(ControllerParameters, UnknownLawAndBadPeriodAreRejected) {
  const ArmModel nominal = test::ur3_nominal();
  Law law = Law::itsmc;
  EXPECT_FALSE(string_to_law("pid", &law));  // an unknown name is no law ...
  EXPECT_EQ(law, Law::itsmc);                // ... and leaves the value alone
  for (Law l : all_laws()) {                 // every law's name reads back to it
    Law back = Law::computed_torque;
    EXPECT_TRUE(string_to_law(law_to_string(l), &back));
    EXPECT_EQ(back, l);
  }
  EXPECT_EQ(law_names(), (std::vector<std::string>{"computed-torque", "itsmc", "st-itsmc", "rbf-iitsmc"}));
  EXPECT_THROW(make_controller(spec_of(paper_spec("itsmc")), nominal, 0.0), std::invalid_argument);
  EXPECT_THROW(make_controller(spec_of(paper_spec("itsmc")), nominal, -1e-4), std::invalid_argument);
}

TEST(ControllerParameters, TunableNamesAreTheSpecs) {
  // method.md §6.5: θ = [kp, ki, μ, η_1..η_6, γ_1..γ_6] are parameters of rbf-iitsmc.
  const std::vector<std::string> rb = parameter_names(Law::rbf_iitsmc);
  for (const char* name : {"kp", "ki", "mu", "eta", "gamma", "alpha", "delta", "K", "Phi", "sigma"})
    EXPECT_NE(std::find(rb.begin(), rb.end(), name), rb.end()) << name;
  EXPECT_TRUE(parameter_of(Law::rbf_iitsmc, "eta").per_joint);
  EXPECT_TRUE(parameter_of(Law::rbf_iitsmc, "gamma").per_joint);
  EXPECT_FALSE(parameter_of(Law::rbf_iitsmc, "mu").per_joint);
  const std::vector<std::string> st = parameter_names(Law::st_itsmc);
  EXPECT_NE(std::find(st.begin(), st.end(), "k1"), st.end());
  EXPECT_EQ(std::find(st.begin(), st.end(), "eta"), st.end());
  EXPECT_EQ(find_parameter(Law::itsmc, "ki"), nullptr);
  EXPECT_THROW(parameter_of(Law::itsmc, "ki"), std::invalid_argument);
  // Ranges (method.md §2–3): α, μ in (0, 1); δ, Φ > 0; gains >= 0.
  EXPECT_FALSE(parameter_of(Law::rbf_iitsmc, "mu").range.contains(1.0));
  EXPECT_FALSE(parameter_of(Law::itsmc, "Phi").range.contains(0.0));
  EXPECT_TRUE(parameter_of(Law::st_itsmc, "k2").range.contains(0.0));
}

TEST(ControllerParameters, SetAndGetRoundTrip) {
  for (Law law : all_laws()) {
    for (const std::string& name : parameter_names(law)) {
      SCOPED_TRACE(std::string(law_to_string(law)) + "." + name);
      ControllerSpec s = spec_of(paper_spec(law_to_string(law)));
      const double v = 0.37;  // valid for every parameter (mu, alpha in (0,1))
      set_parameter(s, name, -1, v);
      if (parameter_of(law, name).per_joint) {
        for (int i = 0; i < kN; ++i) EXPECT_EQ(get_parameter(s, name, i), v);
        set_parameter(s, name, 3, 0.61);
        EXPECT_EQ(get_parameter(s, name, 3), 0.61);
        EXPECT_EQ(get_parameter(s, name, 2), v);
        EXPECT_EQ(get_parameter(s, name, 4), v);
        EXPECT_THROW(set_parameter(s, name, kN, 1.0), std::invalid_argument);
        EXPECT_THROW(get_parameter(s, name, kN), std::invalid_argument);
      } else {
        EXPECT_EQ(get_parameter(s, name, -1), v);
      }
      EXPECT_NO_THROW(validate(s, kN));
    }
  }
  // The written value reaches the law's own field: kp of computed-torque, kp of rbf-iitsmc.
  ControllerSpec ct = spec_of(paper_spec("computed-torque"));
  set_parameter(ct, "kp", 1, 123.0);
  EXPECT_EQ(std::get<ComputedTorqueParams>(ct.params).kp[1], 123.0);
  ControllerSpec rb = spec_of(paper_spec("rbf-iitsmc"));
  set_parameter(rb, "kp", 1, 23.0);
  set_parameter(rb, "gamma", 5, 77.0);
  set_parameter(rb, "mu", -1, 0.42);
  const RbfIitsmcParams& p = std::get<RbfIitsmcParams>(rb.params);
  EXPECT_EQ(p.kp[1], 23.0);
  EXPECT_EQ(p.gamma[5], 77.0);
  EXPECT_EQ(p.mu, 0.42);
  EXPECT_EQ(p.fractional_settings().mu, 0.42);  // the filter is built with the law's mu
  EXPECT_EQ(p.rbf_settings().gamma[5], 77.0);
}

TEST(ControllerParameters, UnknownNamesThrow) {
  ControllerSpec it = spec_of(paper_spec("itsmc"));
  EXPECT_THROW(set_parameter(it, "bogus", -1, 1.0), std::invalid_argument);
  EXPECT_THROW(get_parameter(it, "bogus", -1), std::invalid_argument);
  // A name of another law is unknown to this one.
  EXPECT_THROW(set_parameter(it, "ki", -1, 1.0), std::invalid_argument);
  EXPECT_THROW(get_parameter(it, "ki", 0), std::invalid_argument);
  EXPECT_THROW(get_parameter(it, "gamma", 0), std::invalid_argument);
  ControllerSpec rb = spec_of(paper_spec("rbf-iitsmc"));
  EXPECT_THROW(set_parameter(rb, "k1", -1, 1.0), std::invalid_argument);
  EXPECT_THROW(get_parameter(rb, "kd", 0), std::invalid_argument);
  try {
    set_parameter(rb, "etaa", 0, 1.0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("etaa"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armtune
