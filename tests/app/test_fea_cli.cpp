// `talus fea` and `talus calibrate` end to end: every example runs, the outputs exist and parse as
// INTERFACE.md lists them, loads and reactions balance, bad input exits 2 with FILE:LINE: KEY.
#include <gtest/gtest.h>

#include "cli_helpers.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus_test::count_lines;
using talus_test::slurp;
using talus_test::talus;

namespace {

// Every test process (ctest runs each case in its own) writes under its own folder, removed at the end
// when every test passed, kept for a look when one failed.
fs::path scratch_root() {
  return talus_test::scratch_path("talus_test_fea");
}

class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Passed()) {
      std::error_code ec;
      fs::remove_all(scratch_root(), ec);
    }
  }
};
[[maybe_unused]] ::testing::Environment* const kCleanup =
    ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

fs::path scratch(const std::string& name) {
  const fs::path d = scratch_root() / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

}  // namespace

TEST(FeaCli, EveryExampleRunsAndItsOutputsParse) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TALUS_EXAMPLES) / "fea")) {
    if (entry.path().extension() != ".toml") continue;
    ++n;
    const fs::path out = scratch(entry.path().stem().string());
    ASSERT_EQ(
        talus("fea " + entry.path().string() + " --out " + out.string() + " --quiet", out.string() + ".log"),
        0)
        << slurp(out.string() + ".log");
    const auto j = nlohmann::json::parse(slurp(out / "result.json"));
    for (const char* key : {"n_elements", "n_plastic", "rat", "ind", "breaks", "criterion", "line",
                            "first_plastic", "load_sum_n"})
      EXPECT_TRUE(j.contains(key)) << key << " in " << entry.path();
    const int ne = j["n_elements"];
    EXPECT_GT(ne, 100);
    EXPECT_NEAR(j["rat"].get<double>(), j["n_plastic"].get<double>() / ne, 1e-12);
    // Loads, support reactions and body forces balance to round-off.
    const double scale = j["load_scale_n"];
    EXPECT_LT(std::hypot(j["load_sum_n"][0].get<double>(), j["load_sum_n"][1].get<double>()), 1e-9 * scale);
    if (!j["line"].is_null()) {
      for (const char* key : {"fit", "m", "b", "point", "direction"}) EXPECT_TRUE(j["line"].contains(key));
      EXPECT_TRUE(j["line"]["fit"] == "X" || j["line"]["fit"] == "Y");
    }
    if (!j["first_plastic"].is_null()) {
      for (const char* key : {"element", "mode", "sf", "x", "y"})
        EXPECT_TRUE(j["first_plastic"].contains(key));
    }
    const std::string csv = slurp(out / "elements.csv");
    EXPECT_EQ(csv.substr(0, csv.find('\n')),
              "element,x,y,area_m2,sxx_pa,syy_pa,sxy_pa,sigma1_pa,sigma3_pa,theta1_rad,mode,sf,plastic,weak");
    EXPECT_EQ(count_lines(csv), static_cast<std::size_t>(ne) + 1);
    const std::string vtu = slurp(out / "mesh.vtu");
    std::smatch m;
    ASSERT_TRUE(std::regex_search(vtu, m, std::regex("NumberOfCells=\"([0-9]+)\"")));
    EXPECT_EQ(std::stoi(m[1]), ne + (j["line"].is_null() ? 0 : 1));
  }
  EXPECT_GE(n, 10);
}

TEST(FeaCli, TheParticleUnderItsThreeSupports) {
  // examples/fea/particle_*.toml: one particle and one set of contact forces under paper (two pins),
  // paper-roller (a pin and a roller) and equilibrium supports. Rat as measured (docs/fem.md
  // quotes 0.516, about 0.59 and 0.339).
  const std::pair<const char*, double> cases[] = {
      {"particle_paper", 0.516}, {"particle_paper_roller", 0.594}, {"particle_equilibrium", 0.339}};
  for (const auto& [name, rat] : cases) {
    const fs::path out = scratch(std::string("supports_") + name);
    ASSERT_EQ(talus("fea " + std::string(TALUS_EXAMPLES) + "/fea/" + name + ".toml --out " + out.string() +
                        " --quiet",
                    out.string() + ".log"),
              0)
        << slurp(out.string() + ".log");
    const auto j = nlohmann::json::parse(slurp(out / "result.json"));
    EXPECT_NEAR(j["rat"].get<double>(), rat, 5e-4) << name;
    EXPECT_FALSE(j["support_fallback"].get<bool>()) << name;
  }
}

TEST(FeaCli, BeamBreaksAtMidSpanAndWeakZoneMovesTheLine) {
  const fs::path a = scratch("beam"), b = scratch("beam_weak");
  ASSERT_EQ(
      talus("fea " + std::string(TALUS_EXAMPLES) + "/fea/beam.toml --out " + a.string(), a.string() + ".log"),
      0);
  ASSERT_EQ(talus("fea " + std::string(TALUS_EXAMPLES) + "/fea/beam_weak_zone.toml --out " + b.string(),
                  b.string() + ".log"),
            0);
  const auto ja = nlohmann::json::parse(slurp(a / "result.json"));
  const auto jb = nlohmann::json::parse(slurp(b / "result.json"));
  ASSERT_FALSE(ja["line"].is_null());
  ASSERT_FALSE(jb["line"].is_null());
  // x where the line crosses mid-depth (y = 0)
  auto x0 = [](const nlohmann::json& l) {
    return l["fit"] == "X" ? l["b"].get<double>() : -l["b"].get<double>() / l["m"].get<double>();
  };
  EXPECT_NEAR(x0(ja["line"]), 0.0, 0.002);
  EXPECT_LT(std::abs(ja["line"]["direction"][0].get<double>()), 0.12);  // within ~7 degrees of vertical
  EXPECT_GT(x0(jb["line"]), 0.006);
  EXPECT_LT(x0(jb["line"]), 0.010);
}

TEST(FeaCli, RefusesNonEmptyOutputWithoutForce) {
  const fs::path out = scratch("refuse");
  const std::string spec = std::string(TALUS_EXAMPLES) + "/fea/brazilian.toml";
  ASSERT_EQ(talus("fea " + spec + " --out " + out.string(), out.string() + ".log"), 0);
  EXPECT_EQ(talus("fea " + spec + " --out " + out.string(), out.string() + ".log2"), 2);
  EXPECT_EQ(talus("fea " + spec + " --out " + out.string() + " --force", out.string() + ".log3"), 0);
}

TEST(FeaCli, BadSpecsExitTwoWithLocation) {
  const fs::path dir = scratch("bad");
  fs::create_directories(dir);
  const std::string head = "[body]\nshape = \"rectangle\"\nwidth = \"2 cm\"\nheight = \"1 cm\"\n";
  const std::string load = "[[load]]\nat = [0.0, 0.005]\nforce = [0.0, -100.0]\nwidth = 0.002\n";
  struct Case {
    std::string name, text, expect;
  } cases[] = {
      {"unknown_key", head + "[fem]\nsupport = \"equilibrium\"\nelemnts = 100\n" + load,
       "unknown_key.toml:7: fem.elemnts"},
      {"no_support", head + load, "support"},
      {"mechanism", head + load + "[[support]]\nat = [0.0, -0.005]\nfix = \"y\"\n", "free to move"},
      {"off_outline",
       head + "[fem]\nsupport = \"equilibrium\"\n[[load]]\nat = [0.0, 0.0]\nforce = [0.0, 1.0]\n",
       "not on the body's outline"},
      {"non_convex", "[body]\npolygon = [[0, 0], [1, 0.5], [0, 1], [0.3, 0.5]]\n" + load, "body.polygon"},
  };
  for (const Case& c : cases) {
    const fs::path spec = dir / (c.name + ".toml");
    write(spec, c.text);
    const fs::path log = dir / (c.name + ".log");
    EXPECT_EQ(talus("fea " + spec.string() + " --out " + (dir / c.name).string(), log), 2)
        << c.name << slurp(log);
    const std::string msg = slurp(log);
    EXPECT_NE(msg.find("talus: error: "), std::string::npos) << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
  }
}

TEST(CalibrateCli, ExampleLabTestsRunAndWriteTheTable) {
  const fs::path out = scratch("calibrate");
  ASSERT_EQ(
      talus("calibrate " + std::string(TALUS_EXAMPLES) + "/lab_tests.toml --no-plot --out " + out.string(),
            out.string() + ".log"),
      0)
      << slurp(out.string() + ".log");
  const std::string csv = slurp(out / "calibration.csv");
  EXPECT_EQ(count_lines(csv), 10u);  // header + 9 tests
  const auto s = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* t : {"unconfined", "triaxial", "brazilian"})
    EXPECT_TRUE(s["mean_by_type"].contains(t)) << t;
  for (const char* f : {"rat_vs_nu", "ind_vs_nu", "rat_vs_sigma_c_pa", "rat_vs_deviatoric_pa"})
    EXPECT_TRUE(s["fits"].contains(f)) << f;
}
