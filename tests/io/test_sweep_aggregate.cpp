// sweep_aggregate.csv from given case figures: the columns, one row per configuration, the statistics over
// completed cases only (by hand), and empty cells where there is nothing to compute.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "io/sweep_aggregate.hpp"
#include "io/sweep_config.hpp"
#include "scratch.hpp"

using namespace talus::io;
namespace fs = std::filesystem;

namespace {

// Cells of a row (a trailing comma ends in an empty cell) or lines of a file (each ends in a newline).
std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(text);
  while (std::getline(in, cell, sep)) out.push_back(cell);
  if (sep == ',' && !text.empty() && text.back() == sep) out.emplace_back();
  return out;
}

SweepPlan plan_of(const std::string& sweep) {
  const fs::path dir = talus_test::scratch_path("talus_test_sweep_aggregate");
  fs::create_directories(dir);
  std::ofstream(dir / "base.toml")
      << "name = \"base\"\n[sample]\nn_particles = 30\n[test]\nkind = \"biaxial\"\nboundary = \"walls\"\n";
  SweepPlan p = load_sweep_text(sweep, "sweep.toml", dir);
  fs::remove_all(dir);
  return p;
}

}  // namespace

TEST(SweepAggregate, StatisticsOverTheCompletedSeedsOfEachConfiguration) {
  const SweepPlan plan = plan_of(
      "base = \"base.toml\"\n[set]\n\"sample.n_particles\" = 20\n"
      "[vary]\n\"test.confining_pressure\" = [\"1 MPa\", \"2 MPa\"]\n\"sample.seed\" = [1, 2, 3, 4]\n");
  // Figures a, b; at 1 MPa seeds 1-4 give a = 1, 2, 3, 4 and b only for seeds 1, 2; at 2 MPa seed 3 did
  // not complete (its values must not count) and seed 4 has no a.
  const auto some = [](double v) { return std::optional<double>(v); };
  const std::vector<CaseFigures> cases = {{true, {some(1), some(10)}},     {true, {some(2), some(14)}},
                                          {true, {some(3), std::nullopt}}, {true, {some(4), std::nullopt}},
                                          {true, {some(5), some(1)}},      {true, {some(7), some(1)}},
                                          {false, {some(100), some(100)}}, {true, {std::nullopt, some(1)}}};
  const std::vector<std::string> rows = split(sweep_aggregate_csv(plan, {"a", "b"}, cases), '\n');
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_EQ(rows[0],
            "configuration,n_cases,n_seeds,sample.n_particles,test.confining_pressure,a_mean,a_sd,a_ci95_low,"
            "a_ci95_high,b_mean,b_sd,b_ci95_low,b_ci95_high");
  const std::vector<std::string> r1 = split(rows[1], ',');
  ASSERT_EQ(r1.size(), 13U);
  EXPECT_EQ(r1[0], "confining_pressure=1MPa");
  EXPECT_EQ(r1[1], "4");
  EXPECT_EQ(r1[2], "4");
  EXPECT_EQ(r1[3], "20");
  EXPECT_EQ(r1[4], "1000000");
  // a: 1..4, mean 2.5, sd sqrt(5/3), half-width t(0.975, 3) sd / 2 with t = 3.182446305 (tables).
  const double sd = std::sqrt(5.0 / 3.0), half = 3.182446305284263 * sd / 2.0;
  EXPECT_DOUBLE_EQ(std::stod(r1[5]), 2.5);
  EXPECT_DOUBLE_EQ(std::stod(r1[6]), sd);
  EXPECT_NEAR(std::stod(r1[7]), 2.5 - half, 1e-9);
  EXPECT_NEAR(std::stod(r1[8]), 2.5 + half, 1e-9);
  // b: 10 and 14: mean 12, sd sqrt(8), t(0.975, 1) = tan(0.475 pi) = 12.7062047362.
  EXPECT_DOUBLE_EQ(std::stod(r1[9]), 12.0);
  EXPECT_DOUBLE_EQ(std::stod(r1[10]), std::sqrt(8.0));
  EXPECT_NEAR(std::stod(r1[12]), 12.0 + 12.7062047361747 * std::sqrt(8.0) / std::sqrt(2.0), 1e-8);
  const std::vector<std::string> r2 = split(rows[2], ',');
  ASSERT_EQ(r2.size(), 13U);
  EXPECT_EQ(r2[0], "confining_pressure=2MPa");
  EXPECT_EQ(r2[1], "4");
  EXPECT_EQ(r2[2], "3");  // seed 3 did not complete
  // a: 5 and 7 (seed 3 left out, seed 4 has none): mean 6, sd sqrt(2).
  EXPECT_DOUBLE_EQ(std::stod(r2[5]), 6.0);
  EXPECT_DOUBLE_EQ(std::stod(r2[6]), std::sqrt(2.0));
  // b: 1, 1, 1: no spread, an interval of zero width.
  EXPECT_EQ(r2[9], "1");
  EXPECT_EQ(r2[10], "0");
  EXPECT_EQ(r2[11], "1");
  EXPECT_EQ(r2[12], "1");
}

TEST(SweepAggregate, OneSeedHasAMeanAndNoSpread) {
  const SweepPlan plan = plan_of("base = \"base.toml\"\n[vary]\n\"test.confining_pressure\" = [\"1 MPa\"]\n");
  const std::vector<std::string> rows =
      split(sweep_aggregate_csv(plan, {"a"}, {{true, {std::optional<double>(3.5)}}}), '\n');
  ASSERT_EQ(rows.size(), 2U);
  EXPECT_EQ(rows[1], "confining_pressure=1MPa,1,1,1000000,3.5,,,");
  const std::vector<std::string> none =
      split(sweep_aggregate_csv(plan, {"a"}, {{false, {std::nullopt}}}), '\n');
  EXPECT_EQ(none[1], "confining_pressure=1MPa,1,0,1000000,,,,");
}
