// Sweep files: the cases a sweep gives (order, names, overrides), the columns of sweep.csv, the resolved
// echo, and errors that point at the line of the sweep file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/case_config.hpp"
#include "io/sweep_config.hpp"
#include "scratch.hpp"

using namespace talus;
using namespace talus::io;
namespace fs = std::filesystem;

namespace {

// The folder of the running test: ctest runs each test as its own process, side by side with the
// others, so a folder shared by all of them had one test read base.toml while another rewrote it.
fs::path g_dir;

class SweepConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    g_dir = talus_test::scratch_path(
        "talus_test_sweep_config_" +
        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(g_dir);
    std::ofstream(g_dir / "base.toml")
        << "name = \"base\"\n[sample]\nn_particles = 60\n[test]\nkind = \"biaxial\"\nboundary = \"walls\"\n";
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(g_dir, ec);
  }
  static SweepPlan load(const std::string& text) { return load_sweep_text(text, "sweep.toml", g_dir); }
  static std::string error_of(const std::string& text) {
    try {
      load(text);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

std::vector<std::string> names(const SweepPlan& p) {
  std::vector<std::string> out;
  for (const SweepCase& c : p.cases) out.push_back(c.name);
  return out;
}

}  // namespace

TEST_F(SweepConfig, VaryIsACartesianProductWithTheFirstKeySlowest) {
  const SweepPlan p = load(
      "base = \"base.toml\"\n"
      "[set]\n\"sample.n_particles\" = 20\n"
      "[vary]\n\"test.confining_pressure\" = [\"0.5 MPa\", \"1 MPa\"]\n\"breakage.enabled\" = [true, "
      "false]\n");
  EXPECT_EQ(p.base, fs::absolute(g_dir / "base.toml").lexically_normal());
  ASSERT_EQ(p.cases.size(), 4U);
  EXPECT_EQ(names(p), (std::vector<std::string>{
                          "confining_pressure=0.5MPa_enabled=true", "confining_pressure=0.5MPa_enabled=false",
                          "confining_pressure=1MPa_enabled=true", "confining_pressure=1MPa_enabled=false"}));
  const std::vector<std::string> o = p.cases[1].run_overrides();
  EXPECT_EQ(o, (std::vector<std::string>{"sample.n_particles=20", "test.confining_pressure=\"0.5 MPa\"",
                                         "breakage.enabled=false",
                                         "name=\"confining_pressure=0.5MPa_enabled=false\""}));
  // Columns in the order the file names the keys (toml++ itself keeps keys sorted), values in SI.
  EXPECT_EQ(p.columns,
            (std::vector<std::string>{"sample.n_particles", "test.confining_pressure", "breakage.enabled"}));
  EXPECT_EQ(p.cases[1].column_values, (std::vector<std::string>{"20", "500000", "false"}));
  // Each case's configuration is the one `talus run` will use.
  EXPECT_EQ(p.cases[3].resolved_toml,
            load_case((g_dir / "base.toml").string(), p.cases[3].run_overrides()).resolved_toml);
}

TEST_F(SweepConfig, ExplicitCasesFollowTheProductAndOverrideSet) {
  const SweepPlan p = load(
      "base = \"base.toml\"\n"
      "[set]\n\"rock.sigma_c\" = \"300 MPa\"\n"
      "[vary]\n\"sample.seed\" = [1, 2]\n"
      "[[case]]\nname = \"rock_weak\"\nset = { \"rock.sigma_c\" = \"150 MPa\", \"rock.E\" = \"40 GPa\", "
      "\"rock.nu\" = 0.20 }\n"
      "[[case]]\nset = { \"breakage.rat_f\" = 0.3 }\n");
  EXPECT_EQ(names(p), (std::vector<std::string>{"seed=1", "seed=2", "rock_weak", "rat_f=0.3"}));
  // The case's own value replaces the common one in place: each key once.
  EXPECT_EQ(p.cases[2].run_overrides(),
            (std::vector<std::string>{"rock.sigma_c=\"150 MPa\"", "rock.E=\"40 GPa\"", "rock.nu=0.2",
                                      "name=\"rock_weak\""}));
  EXPECT_EQ(p.columns,
            (std::vector<std::string>{"rock.sigma_c", "sample.seed", "rock.E", "rock.nu", "breakage.rat_f"}));
  EXPECT_EQ(p.cases[0].column_values[0], "300000000");
  EXPECT_EQ(p.cases[2].column_values[0], "150000000");
  EXPECT_EQ(p.cases[2].column_values[2], "40000000000");
  EXPECT_EQ(p.cases[3].column_values[4], "0.3");
}

TEST_F(SweepConfig, CasesThatRepeatAnEarlierConfigurationAreMarked) {
  // "again" sets, in other units and another order, what "seed=2" is (its name does not count); "other"
  // differs by one value.
  const SweepPlan p = load(
      "base = \"base.toml\"\n"
      "[vary]\n\"sample.seed\" = [1, 2]\n"
      "[[case]]\nname = \"again\"\nset = { \"rock.sigma_c\" = \"300e6 Pa\", \"sample.seed\" = 2 }\n"
      "[[case]]\nname = \"other\"\nset = { \"sample.seed\" = 2, \"rock.sigma_c\" = \"301 MPa\" }\n");
  ASSERT_EQ(p.cases.size(), 4U);
  EXPECT_EQ(p.cases[0].same_as, -1);
  EXPECT_EQ(p.cases[1].same_as, -1);
  EXPECT_EQ(p.cases[2].same_as, 1);
  EXPECT_EQ(p.cases[3].same_as, -1);
}

TEST_F(SweepConfig, CasesThatDifferOnlyInTheirSeedAreOneConfiguration) {
  // Two pressures times three seeds, then a named case at 2 MPa with seed 4 (a fourth seed of the first
  // configuration), one that repeats "confining_pressure=8MPa_seed=2" (a copy, not another seed) and one
  // that differs by its rock.
  const SweepPlan p = load(
      "base = \"base.toml\"\n"
      "[vary]\n\"test.confining_pressure\" = [\"2 MPa\", \"8 MPa\"]\n\"sample.seed\" = [1, 2, 3]\n"
      "[[case]]\nname = \"fourth\"\nset = { \"test.confining_pressure\" = \"2e6 Pa\", \"sample.seed\" = 4 }\n"
      "[[case]]\nname = \"copy\"\nset = { \"test.confining_pressure\" = \"8 MPa\", \"sample.seed\" = 2 }\n"
      "[[case]]\nset = { \"test.confining_pressure\" = \"8 MPa\", \"rock.sigma_c\" = \"150 MPa\", "
      "\"sample.seed\" = 2 }\n");
  ASSERT_EQ(p.cases.size(), 9U);
  EXPECT_EQ(p.cases[0].name, "confining_pressure=2MPa_seed=1");
  ASSERT_EQ(p.configurations.size(), 3U);
  EXPECT_EQ(p.configurations[0].name, "confining_pressure=2MPa");
  EXPECT_EQ(p.configurations[0].cases, (std::vector<std::size_t>{0, 1, 2, 6}));
  EXPECT_EQ(p.configurations[1].name, "confining_pressure=8MPa");
  EXPECT_EQ(p.configurations[1].cases, (std::vector<std::size_t>{3, 4, 5}));  // not the copy
  EXPECT_EQ(p.cases[7].same_as, 4);
  EXPECT_EQ(p.cases[7].configuration, 1);
  EXPECT_EQ(p.configurations[2].name, "confining_pressure=8MPa_sigma_c=150MPa");
  EXPECT_EQ(p.configurations[2].cases, (std::vector<std::size_t>{8}));
  EXPECT_EQ(p.cases[8].configuration, 2);
}

TEST_F(SweepConfig, OnlySeedsVariedGiveOneConfigurationNamedAfterTheBase) {
  const SweepPlan p = load("base = \"base.toml\"\n[vary]\n\"sample.seed\" = [5, 6]\n");
  EXPECT_EQ(names(p), (std::vector<std::string>{"seed=5", "seed=6"}));
  ASSERT_EQ(p.configurations.size(), 1U);
  EXPECT_EQ(p.configurations[0].name, "base");
  EXPECT_EQ(p.cases[1].column_values, (std::vector<std::string>{"6"}));
}

TEST_F(SweepConfig, ValuesKeepTheirTomlTypeAndNestedTablesAreDottedKeys) {
  const SweepPlan p = load(
      "base = \"base.toml\"\n"
      "[set.material]\nfriction = 1.0\n"
      "[set]\n\"dem.gravity\" = [0, -9.81]\n"
      "[vary.test]\nboundary = [\"walls\", \"particles\"]\n");
  ASSERT_EQ(p.cases.size(), 2U);
  EXPECT_EQ(p.cases[0].name, "boundary=walls");
  const std::vector<std::string> o = p.cases[0].run_overrides();
  EXPECT_NE(std::find(o.begin(), o.end(), "material.friction=1.0"), o.end());
  EXPECT_NE(std::find(o.begin(), o.end(), "dem.gravity=[0, -9.81]"), o.end());
  EXPECT_NE(std::find(o.begin(), o.end(), "test.boundary=\"walls\""), o.end());
}

TEST_F(SweepConfig, WithoutVaryOrCasesTheBaseRunsOnce) {
  const SweepPlan p = load("base = \"base.toml\"\n[set]\n\"sample.seed\" = 4\n");
  EXPECT_EQ(names(p), (std::vector<std::string>{"base"}));
}

TEST_F(SweepConfig, ResolvedEchoIsASweepFileWithTheSameCases) {
  const SweepPlan p = load(
      "base = \"base.toml\"\n[vary]\n\"test.confining_pressure\" = [\"1 MPa\", \"2 MPa\"]\n"
      "[[case]]\nname = \"seed3\"\nset = { \"sample.seed\" = 3, \"test.boundary\" = \"walls\" }\n");
  const SweepPlan again = load(sweep_resolved_toml(p));
  ASSERT_EQ(again.cases.size(), p.cases.size());
  for (std::size_t k = 0; k < p.cases.size(); ++k) {
    EXPECT_EQ(again.cases[k].name, p.cases[k].name);
    EXPECT_EQ(again.cases[k].run_overrides(), p.cases[k].run_overrides());
    EXPECT_EQ(again.cases[k].resolved_toml, p.cases[k].resolved_toml);
  }
}

TEST_F(SweepConfig, BadValuesAreReportedAtTheirLineOfTheSweepFile) {
  const std::string unknown = error_of("base = \"base.toml\"\n[set]\n\"sample.n_partcles\" = 20\n");
  EXPECT_EQ(unknown.find("sweep.toml:3: sample.n_partcles: unknown key; did you mean 'sample.n_particles'?"),
            0U)
      << unknown;
  const std::string table = error_of("base = \"base.toml\"\n[set]\n\"sampel.seed\" = 2\n");
  EXPECT_EQ(table.find("sweep.toml:3: sampel: unknown key"), 0U) << table;
  const std::string type =
      error_of("base = \"base.toml\"\n[vary]\n\"breakage.enabled\" = [\n  true,\n  \"no\",\n]\n");
  EXPECT_EQ(type.find("sweep.toml:5: breakage.enabled: found a string (expected true or false)"), 0U) << type;
  const std::string unit = error_of(
      "base = \"base.toml\"\n[[case]]\nname = \"a\"\nset = { \"test.confining_pressure\" = \"4 kg\" }\n");
  EXPECT_EQ(unit.find("sweep.toml:4: test.confining_pressure: unit 'kg' does not fit"), 0U) << unit;
}

TEST_F(SweepConfig, BadSweepFilesNameTheProblem) {
  EXPECT_EQ(error_of("base = \"nothere.toml\"\n").find("sweep.toml:1: base: case file"), 0U);
  EXPECT_NE(error_of("base = \"nothere.toml\"\n").find("nothere.toml not found"), std::string::npos);
  EXPECT_EQ(error_of("[set]\n\"sample.seed\" = 1\n").find("sweep.toml: base: missing required value"), 0U);
  EXPECT_EQ(error_of("base = \"base.toml\"\nvarry = 1\n")
                .find("sweep.toml:2: varry: unknown key; did you mean 'vary'?"),
            0U);
  EXPECT_EQ(error_of("base = \"base.toml\"\n[vary]\n\"sample.seed\" = 3\n")
                .find("sweep.toml:3: sample.seed: found a number (expected a list of values"),
            0U);
  EXPECT_EQ(error_of("base = \"base.toml\"\n[vary]\n\"sample.seed\" = []\n")
                .find("sweep.toml:3: sample.seed: empty list"),
            0U);
  EXPECT_NE(error_of("base = \"base.toml\"\n[set]\n\"sample.seed\" = 1\n[vary]\n\"sample.seed\" = [2, 3]\n")
                .find("sweep.toml:5: sample.seed: is both in [set] and in [vary]"),
            std::string::npos);
  EXPECT_EQ(error_of("base = \"base.toml\"\n[set]\n\"run.threads\" = 2\n").find("sweep.toml:3: run.threads:"),
            0U);
  EXPECT_EQ(error_of("base = \"base.toml\"\n[set]\nname = \"x\"\n").find("sweep.toml:3: name:"), 0U);
  EXPECT_EQ(error_of("base = \"base.toml\"\n[[case]]\nnme = \"x\"\n")
                .find("sweep.toml:3: case[0].nme: unknown key"),
            0U);
  EXPECT_NE(error_of("base = \"base.toml\"\n[set]\n\"sample.seed\" = 1979-05-27\n").find("date or time"),
            std::string::npos);
  EXPECT_NE(error_of("base = \"base.toml\"\n[set\n").find("sweep.toml:2: TOML syntax error"),
            std::string::npos);
}

TEST_F(SweepConfig, CaseNamesMustBeUnique) {
  const std::string twice =
      error_of("base = \"base.toml\"\n[[case]]\nname = \"a\"\n[[case]]\nname = \"a\"\n");
  EXPECT_EQ(twice.find("sweep.toml:4: case: two cases are named 'a' (the other at line 2)"), 0U) << twice;
  // Values that differ only in spaces give the same folder name.
  const std::string same =
      error_of("base = \"base.toml\"\n[vary]\n\"test.confining_pressure\" = [\"1 MPa\", \"1MPa\"]\n");
  EXPECT_NE(same.find("two cases are named 'confining_pressure=1MPa'"), std::string::npos) << same;
  EXPECT_NE(error_of("base = \"base.toml\"\n[[case]]\nname = \"../x\"\n").find("not a safe folder name"),
            std::string::npos);
}
