// Case config loading: defaults, units, overrides, the resolved echo, and clear errors.
#include <gtest/gtest.h>

#include <utility>

#include "io/case_config.hpp"
#include "io/fea_spec.hpp"

using namespace talus;
using namespace talus::io;

namespace {
std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_case_text(text, "case.toml", overrides);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(CaseConfig, DefaultsAndUnits) {
  const LoadedCase c = load_case_text(
      "[sample]\nd_min = \"2 mm\"\nd_max = \"5 mm\"\n[material]\nkn = \"20 MN/m\"\n", "case.toml", {});
  EXPECT_DOUBLE_EQ(c.value.sample.d_min, 0.002);
  EXPECT_DOUBLE_EQ(c.value.sample.d_max, 0.005);
  EXPECT_DOUBLE_EQ(c.value.dem.contact.kn, 2e7);
  EXPECT_EQ(c.value.sample.n_particles, 500);
  EXPECT_DOUBLE_EQ(c.value.dem.contact.friction, 0.5);
  // Deposition (the default test) falls under gravity.
  EXPECT_DOUBLE_EQ(c.value.dem.gravity.y, -9.81);
}

// A grading curve's sizes are lengths: with units or in m, the same curve; its percentages stay plain.
TEST(CaseConfig, GradationSizesTakeUnits) {
  const std::string head = "[sample]\ndistribution = \"gradation\"\n";
  const LoadedCase with_units = load_case_text(
      head + "gradation = [[\"1 mm\", 0], [\"0.25 cm\", 40], [0.004, 100]]\n", "case.toml", {});
  const LoadedCase si =
      load_case_text(head + "gradation = [[0.001, 0], [0.0025, 40], [0.004, 100]]\n", "case.toml", {});
  const auto& g = with_units.value.sample.gradation;
  ASSERT_EQ(g.size(), 3U);
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_DOUBLE_EQ(g[k].size, si.value.sample.gradation[k].size) << k;
    EXPECT_DOUBLE_EQ(g[k].percent_passing, si.value.sample.gradation[k].percent_passing) << k;
  }
  EXPECT_DOUBLE_EQ(with_units.value.sample.d_min, 0.001);
  EXPECT_DOUBLE_EQ(with_units.value.sample.d_max, 0.004);
  EXPECT_EQ(with_units.resolved_toml, si.resolved_toml);  // echoed in SI
}

TEST(CaseConfig, OverridesWinAndAreEchoedInSi) {
  const LoadedCase c = load_case_text(
      "[sample]\nn_particles = 100\n", "case.toml",
      {"sample.n_particles=42", "sample.seed=9", "material.kn=\"1 MN/m\"", "test.kind=compression"});
  EXPECT_EQ(c.value.sample.n_particles, 42);
  EXPECT_EQ(c.value.sample.seed, 9U);
  EXPECT_DOUBLE_EQ(c.value.dem.contact.kn, 1e6);
  EXPECT_EQ(c.value.test.kind, protocols::TestKind::kCompression);
  // The resolved config is valid TOML that reads back to the same case.
  const LoadedCase again = load_case_text(c.resolved_toml, "config.resolved.toml", {});
  EXPECT_EQ(again.value.sample.n_particles, 42);
  EXPECT_DOUBLE_EQ(again.value.dem.contact.kn, 1e6);
  EXPECT_EQ(again.resolved_toml, c.resolved_toml);
  EXPECT_NE(c.resolved_toml.find("kn = 1000000"), std::string::npos);
}

TEST(CaseConfig, UnknownKeyIsNamedWithASuggestion) {
  const std::string e = error_of("[sample]\nseed = 1\nn_partcles = 10\n");
  EXPECT_NE(e.find("case.toml:3: sample.n_partcles: unknown key"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'sample.n_particles'"), std::string::npos) << e;
}

TEST(CaseConfig, BadValuesGiveFileLineKeyAndExpectation) {
  EXPECT_NE(error_of("[material]\nfriction = -0.1\n")
                .find("case.toml:2: material.friction: value -0.1 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of("[sample]\nd_min = \"2 kg\"\n").find("sample.d_min: unit 'kg' does not fit"),
            std::string::npos);
  EXPECT_NE(error_of("[sample]\nd_min = 0.005\nd_max = 0.002\n").find("d_min is larger than d_max"),
            std::string::npos);
  EXPECT_NE(error_of("[sample]\nvertices_min = 2\n").find("sample.vertices_min: value 2 is out of range"),
            std::string::npos);
  EXPECT_NE(error_of("[sample]\nn_particles = \"many\"\n").find("found a string (expected an integer)"),
            std::string::npos);
  EXPECT_NE(error_of("[material]\nkn = nan\n").find("NaN or infinite"), std::string::npos);
  EXPECT_NE(error_of("[test]\nkind = \"biaxal\"\n").find("unknown value 'biaxal'"), std::string::npos);
  EXPECT_NE(error_of("[sample\n").find("case.toml:1: TOML syntax error"), std::string::npos);
  EXPECT_NE(error_of("").find("file is empty"), std::string::npos);
  EXPECT_NE(error_of(std::string("a = 1\n\0\x01", 8)).find("binary"), std::string::npos);
  EXPECT_NE(error_of("name = \"x\"\n", {"novalue"}).find("KEY=VALUE"), std::string::npos);
}

TEST(CaseConfig, MissingFileIsAnInputError) {
  try {
    load_case("/nonexistent/case.toml", {});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/case.toml: file not found"), std::string::npos);
  }
}

TEST(CaseConfig, SupportAndWeightFloorReachTheParameters) {
  const LoadedCase plain = load_case_text("name = \"x\"\n", "case.toml", {});
  EXPECT_EQ(plain.value.breakage.params.support, breakage::Support::kPaper);
  EXPECT_EQ(plain.value.breakage.params.weight_floor, 0.1);
  for (const auto& [name, support] : {std::pair{"paper", breakage::Support::kPaper},
                                      std::pair{"paper-roller", breakage::Support::kPaperRoller},
                                      std::pair{"equilibrium", breakage::Support::kEquilibrium}}) {
    const LoadedCase c = load_case_text(
        "[fem]\nsupport = \"" + std::string(name) + "\"\n[breakage]\nweight_floor = 0.25\n", "case.toml", {});
    EXPECT_EQ(c.value.breakage.params.support, support) << name;
    EXPECT_EQ(c.value.breakage.params.weight_floor, 0.25);
  }
  EXPECT_NE(
      error_of("[fem]\nsupport = \"roller\"\n")
          .find("fem.support: unknown value 'roller' (expected one of paper, paper-roller, equilibrium)"),
      std::string::npos)
      << error_of("[fem]\nsupport = \"roller\"\n");
}

TEST(CaseConfig, ElementFormulationKeysReachTheModel) {
  const LoadedCase plain = load_case_text("name = \"x\"\n", "case.toml", {});
  EXPECT_FALSE(plain.value.breakage.model.edge_smoothing);
  EXPECT_EQ(plain.value.breakage.model.stress_recovery, fem::StressRecovery::kCompatible);
  // Both defaults are echoed, so a resolved file says which formulation a run used.
  EXPECT_NE(plain.resolved_toml.find("edge_smoothing = false"), std::string::npos);
  EXPECT_NE(plain.resolved_toml.find("stress_recovery = 'compatible'"), std::string::npos);
  const LoadedCase es = load_case_text("[fem]\nedge_smoothing = true\nstress_recovery = \"edge_mean\"\n",
                                       "case.toml", {"fem.stress_recovery=\"edge_area_weighted\""});
  EXPECT_TRUE(es.value.breakage.model.edge_smoothing);
  EXPECT_EQ(es.value.breakage.model.stress_recovery, fem::StressRecovery::kEdgeAreaWeighted);
  EXPECT_NE(error_of("[fem]\nstress_recovery = \"smooth\"\n")
                .find("case.toml:2: fem.stress_recovery: unknown value 'smooth'"),
            std::string::npos);
  EXPECT_NE(error_of("[fem]\nedge_smoothing = 1\n").find("fem.edge_smoothing"), std::string::npos);
}

TEST(FeaSpec, ElementFormulationKeysReachTheModel) {
  const std::string base =
      "[body]\nshape = \"rectangle\"\nwidth = 0.1\nheight = 0.02\nthickness = 0.01\n"
      "[[load]]\nat = [0.0, 0.01]\nforce = [0.0, -1000.0]\n[[load]]\nat = [0.0, -0.01]\nforce = [0.0, "
      "1000.0]\n"
      "[fem]\nsupport = \"equilibrium\"\n";
  const FeaSpec plain = read_fea_spec_text(base, "spec.toml");
  EXPECT_FALSE(plain.model.edge_smoothing);
  EXPECT_EQ(plain.model.stress_recovery, fem::StressRecovery::kCompatible);
  const FeaSpec es =
      read_fea_spec_text(base + "edge_smoothing = true\nstress_recovery = \"edge_mean\"\n", "spec.toml");
  EXPECT_TRUE(es.model.edge_smoothing);
  EXPECT_EQ(es.model.stress_recovery, fem::StressRecovery::kEdgeMean);
  try {
    read_fea_spec_text(base + "stress_recovery = \"nodal\"\n", "spec.toml");
    ADD_FAILURE() << "an unknown recovery was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("spec.toml:14: fem.stress_recovery: unknown value 'nodal'"),
              std::string::npos)
        << e.what();
  }
}

TEST(CaseConfig, FragmentSettleStepsIsAutoOrACount) {
  // Absent or "auto": one contact period of each fragment, echoed as "auto"; an integer: that many steps.
  const LoadedCase absent = load_case_text("name = \"x\"\n", "case.toml", {});
  EXPECT_EQ(absent.value.breakage.fragment_settle_steps, coupling::kSettleOneContactPeriod);
  EXPECT_NE(absent.resolved_toml.find("fragment_settle_steps = 'auto'"), std::string::npos)
      << absent.resolved_toml;
  const LoadedCase word =
      load_case_text("name = \"x\"\n[breakage]\nfragment_settle_steps = \"auto\"\n", "case.toml", {});
  EXPECT_EQ(word.value.breakage.fragment_settle_steps, coupling::kSettleOneContactPeriod);
  EXPECT_EQ(word.resolved_toml, absent.resolved_toml);
  const LoadedCase zero = load_case_text("name = \"x\"\n", "case.toml", {"breakage.fragment_settle_steps=0"});
  EXPECT_EQ(zero.value.breakage.fragment_settle_steps, 0);
  const LoadedCase n = load_case_text("[breakage]\nfragment_settle_steps = 30\n", "case.toml", {});
  EXPECT_EQ(n.value.breakage.fragment_settle_steps, 30);
  EXPECT_EQ(load_case_text(n.resolved_toml, "config.resolved.toml", {}).value.breakage.fragment_settle_steps,
            30);
}
