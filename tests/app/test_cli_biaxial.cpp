// The biaxial test end to end (examples/demo.toml reduced to 60 particles and 4 % axial strain, breakage
// on): every case output of INTERFACE.md is written, and history.csv, summary.json, breaks.csv and the
// grading files agree with each other and with quantities recomputed here from their definitions.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli_helpers.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus_test::slurp;

namespace {

// A CSV file as named columns of text cells.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << "no column " << name;
    return static_cast<std::size_t>(it - header.begin());
  }
  double num(std::size_t r, const std::string& name) const {
    const std::string& s = rows[r][col(name)];
    return s.empty() ? std::nan("") : std::stod(s);
  }
};

Table read_table(const fs::path& p) {
  std::ifstream in(p);
  Table t;
  std::string line;
  bool first = true;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (first) {
      t.header = cells;
      first = false;
    } else {
      t.rows.push_back(cells);
    }
  }
  return t;
}

class CliBiaxial : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = talus_test::scratch_path("talus_cli_biaxial");
    fs::remove_all(dir_);
    const std::string args =
        std::string("run ") + TALUS_EXAMPLES +
        "/demo.toml --quiet --set sample.n_particles=60 --set test.axial_strain_max=0.04 "
        "--set output.every=100 --out " +
        dir_.string();
    rc_ = talus_test::talus(args, talus_test::scratch_path("talus_cli_biaxial.log"));
  }
  static void TearDownTestSuite() {
    talus_test::remove_unless_failed(dir_);
    talus_test::remove_unless_failed(talus_test::scratch_path("talus_cli_biaxial.log"));
  }
  static inline fs::path dir_;
  static inline int rc_ = -1;
};

TEST_F(CliBiaxial, WritesEveryCaseOutput) {
  ASSERT_EQ(rc_, 0) << slurp(talus_test::scratch_path("talus_cli_biaxial.log"));
  for (const char* f : {"config.resolved.toml", "history.csv", "summary.json", "breaks.csv",
                        "psd_initial.csv", "psd_final.csv", "particles_final.csv", "vtk/series.pvd"}) {
    EXPECT_TRUE(fs::exists(dir_ / f)) << f;
  }
}

TEST_F(CliBiaxial, HistoryColumnsAreConsistent) {
  ASSERT_EQ(rc_, 0);
  const Table h = read_table(dir_ / "history.csv");
  ASSERT_GT(h.rows.size(), 10U);
  // Stages in protocol order, each at least once.
  const std::vector<std::string> order = {"compaction", "relaxation", "confining", "shear"};
  std::size_t at = 0;
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    const std::string& st = h.rows[r][h.col("stage")];
    while (at < order.size() && order[at] != st) ++at;
    ASSERT_LT(at, order.size()) << "stage " << st << " out of order at row " << r;
  }
  EXPECT_EQ(at, order.size() - 1);
  double last_strain = -1.0;
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    const bool shear = h.rows[r][h.col("stage")] == "shear";
    // Strains are measured from the start of shear and are empty before it.
    EXPECT_EQ(std::isnan(h.num(r, "axial_strain")), !shear) << r;
    const double sxx = h.num(r, "sxx_pa"), syy = h.num(r, "syy_pa"), sxy = h.num(r, "sxy_pa");
    const double c = 0.5 * (sxx + syy), rad = std::hypot(0.5 * (sxx - syy), sxy);
    const double s1 = h.num(r, "sigma1_pa"), s3 = h.num(r, "sigma3_pa");
    const double tol = 1e-9 * (std::abs(c) + rad) + 1e-6;
    EXPECT_NEAR(s1, c + rad, tol) << r;
    EXPECT_NEAR(s3, c - rad, tol) << r;
    EXPECT_NEAR(h.num(r, "p_pa"), (s1 + 2.0 * s3) / 3.0, tol) << r;
    EXPECT_NEAR(h.num(r, "q_pa"), s1 - s3, tol) << r;
    EXPECT_NEAR(h.num(r, "p2d_pa"), 0.5 * (s1 + s3), tol) << r;
    if (s1 + s3 > 0.0) {
      EXPECT_NEAR(h.num(r, "sin_phi"), (s1 - s3) / (s1 + s3), 1e-12) << r;
    }
    EXPECT_NEAR(h.num(r, "specific_volume"), 1.0 + h.num(r, "void_ratio"), 1e-12) << r;
    if (shear) {
      EXPECT_GE(h.num(r, "axial_strain"), last_strain) << r;
      last_strain = h.num(r, "axial_strain");
      EXPECT_GT(h.num(r, "inertial_number"), 0.0);
    }
  }
  EXPECT_GE(last_strain, 0.04);
}

TEST_F(CliBiaxial, SummaryAgreesWithHistoryAndBreaks) {
  ASSERT_EQ(rc_, 0);
  const Table h = read_table(dir_ / "history.csv");
  const auto s = nlohmann::json::parse(slurp(dir_ / "summary.json"));
  EXPECT_EQ(s["status"], "completed");
  double sin_max = -1.0, q_max = 0.0;
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    if (h.rows[r][h.col("stage")] != "shear") continue;
    sin_max = std::max(sin_max, h.num(r, "sin_phi"));
    q_max = std::max(q_max, h.num(r, "q_pa"));
  }
  EXPECT_NEAR(s["phi_max_deg"].get<double>(), std::asin(sin_max) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(s["q_max_pa"].get<double>(), q_max, 1e-6 * q_max);
  const std::size_t last = h.rows.size() - 1;
  EXPECT_NEAR(s["breakage_percent_final"].get<double>(), h.num(last, "breakage_percent"), 1e-12);
  EXPECT_NEAR(s["marsal_bg_final"].get<double>(), h.num(last, "marsal_bg"), 1e-12);
  const Table b = read_table(dir_ / "breaks.csv");
  EXPECT_EQ(s["n_break_events"].get<std::size_t>(), b.rows.size());
  EXPECT_EQ(h.num(last, "n_break_events"), static_cast<double>(b.rows.size()));
  const double a0 = s["solid_area_initial_m2"].get<double>();
  EXPECT_NEAR(s["solid_area_final_m2"].get<double>(), a0, 1e-12 * a0);
  EXPECT_EQ(s["confining_pressure_pa"].get<double>(), 2e6);
  // Mass scaling only adds mass.
  EXPECT_GE(s["mass_scaling_factor_final"].get<double>(), 1.0);
}

// The quasi-static figures of summary.json recomputed from history.csv (docs/method.md): the largest and
// the mean effective inertial number over the shear rows, and past 1 % axial strain the mean and the 95th
// percentile of |gap| of the internal lateral stress from the confining pressure and from the boundary's.
TEST_F(CliBiaxial, QuasiStaticFiguresFollowFromTheHistory) {
  ASSERT_EQ(rc_, 0);
  const Table h = read_table(dir_ / "history.csv");
  const auto s = nlohmann::json::parse(slurp(dir_ / "summary.json"));
  const double sc = 2e6;
  double i_max = 0.0, i_sum = 0.0;
  int n = 0;
  std::vector<double> target, boundary;
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    if (h.rows[r][h.col("stage")] != "shear") continue;
    i_max = std::max(i_max, h.num(r, "inertial_number"));
    i_sum += h.num(r, "inertial_number");
    ++n;
    // The default servo holds the internal stress, so the main columns are the internal ones.
    EXPECT_EQ(h.num(r, "sxx_pa"), h.num(r, "sxx_internal_pa")) << r;
    if (h.num(r, "axial_strain") <= 0.01) continue;
    target.push_back((h.num(r, "sxx_internal_pa") - sc) / sc);
    boundary.push_back((h.num(r, "sxx_internal_pa") - h.num(r, "sxx_boundary_pa")) / sc);
  }
  ASSERT_GT(target.size(), 20U);  // a row at every 0.1 % of axial strain
  auto mean = [](const std::vector<double>& x) {
    double m = 0.0;
    for (double v : x) m += v;
    return m / static_cast<double>(x.size());
  };
  auto p95 = [](std::vector<double> x) {
    for (double& v : x) v = std::abs(v);
    std::sort(x.begin(), x.end());
    return x[static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(x.size()))) - 1];
  };
  EXPECT_NEAR(s["effective_inertial_number"].get<double>(), i_max, 1e-9 * i_max);
  EXPECT_NEAR(s["effective_inertial_number_mean"].get<double>(), i_sum / n, 1e-9 * i_max);
  EXPECT_NEAR(s["stress_gap_mean"].get<double>(), mean(target), 1e-9);
  EXPECT_NEAR(s["stress_gap_p95"].get<double>(), p95(target), 1e-9);
  EXPECT_NEAR(s["boundary_stress_gap_mean"].get<double>(), mean(boundary), 1e-9);
  EXPECT_NEAR(s["boundary_stress_gap_p95"].get<double>(), p95(boundary), 1e-9);
  EXPECT_EQ(s["quasi_static_rows"].get<std::size_t>(), target.size());
  const bool verdict = i_max <= 1e-3 && std::abs(mean(target)) <= 0.02 && std::abs(mean(boundary)) <= 0.02;
  EXPECT_EQ(s["quasi_static"].get<bool>(), verdict);
  // The specific volume at the start of shear is the first shear row's.
  for (std::size_t r = 0; r < h.rows.size(); ++r) {
    if (h.rows[r][h.col("stage")] != "shear") continue;
    EXPECT_NEAR(s["specific_volume_start_of_shear"].get<double>(), h.num(r, "specific_volume"), 1e-12);
    break;
  }
}

// The grading files and Marsal's Bg recomputed from their definitions (docs/method.md): sieving
// particles_final.csv by min Feret width with mass proportional to area, and Bg = sum max(dW, 0) over the
// percent retained on each sieve and in the pan.
TEST_F(CliBiaxial, GradingAndMarsalFromDefinitions) {
  ASSERT_EQ(rc_, 0);
  const Table p0 = read_table(dir_ / "psd_initial.csv");
  const Table p1 = read_table(dir_ / "psd_final.csv");
  ASSERT_EQ(p0.rows.size(), p1.rows.size());
  ASSERT_GE(p0.rows.size(), 3U);
  const Table parts = read_table(dir_ / "particles_final.csv");
  double total = 0.0;
  for (std::size_t r = 0; r < parts.rows.size(); ++r) total += parts.num(r, "area_m2");
  std::vector<double> passing0, passing1;
  for (std::size_t k = 0; k < p1.rows.size(); ++k) {
    const double sieve = p1.num(k, "sieve_size_m");
    EXPECT_EQ(sieve, p0.num(k, "sieve_size_m"));
    double finer = 0.0;
    for (std::size_t r = 0; r < parts.rows.size(); ++r) {
      if (parts.num(r, "min_feret_m") < sieve) finer += parts.num(r, "area_m2");
    }
    EXPECT_NEAR(p1.num(k, "percent_passing"), 100.0 * finer / total, 1e-9) << "sieve " << sieve;
    passing0.push_back(p0.num(k, "percent_passing"));
    passing1.push_back(p1.num(k, "percent_passing"));
    if (k) {
      EXPECT_GE(passing0[k], passing0[k - 1]);
    }
  }
  EXPECT_NEAR(passing0.back(), 100.0, 1e-9);  // the top sieve retains nothing
  auto retained = [](const std::vector<double>& pass, std::size_t k) {
    return k == 0 ? pass[0] : pass[k] - pass[k - 1];  // k = 0: the pan
  };
  double bg = 0.0;
  for (std::size_t k = 0; k < passing0.size(); ++k) {
    bg += std::max(retained(passing0, k) - retained(passing1, k), 0.0);
  }
  bg += std::max((100.0 - passing0.back()) - (100.0 - passing1.back()), 0.0);
  const auto s = nlohmann::json::parse(slurp(dir_ / "summary.json"));
  EXPECT_NEAR(s["marsal_bg_final"].get<double>(), bg, 1e-9);
}

// breakage.stages (docs/method.md): with "compaction" listed a weak rock breaks while the walls close in;
// by default (confining and shear) nothing breaks before the confining stage. Walls throughout (a
// ring needs more particles, and the fragments of so weak a rock slip out of a small one). The first step of
// each stage is read from history.csv's first row of it.
TEST(CliBiaxialStages, BreakageInCompactionOnlyWhenListed) {
  const fs::path dir = talus_test::scratch_path("talus_cli_biaxial_stages");
  fs::remove_all(dir);
  auto run = [&](const std::string& name, const std::string& stages) {
    const std::string args =
        std::string("run ") + TALUS_EXAMPLES +
        "/demo.toml --quiet --set sample.n_particles=30 --set test.axial_strain_max=0.002 "
        "--set breakage.check_every=5 "
        "--set rock.sigma_c=\"15 MPa\" --set test.confining_pressure=\"4 MPa\" "
        "--set test.boundary=walls " +
        stages + " --out " + (dir / name).string();
    EXPECT_EQ(talus_test::talus(args, dir / (name + ".log")), 0) << slurp(dir / (name + ".log"));
    const Table h = read_table(dir / name / "history.csv");
    double relaxation_start = -1.0;
    for (std::size_t r = 0; r < h.rows.size() && relaxation_start < 0.0; ++r) {
      if (h.rows[r][h.col("stage")] == "relaxation") relaxation_start = h.num(r, "step");
    }
    const Table b = read_table(dir / name / "breaks.csv");
    int in_compaction = 0;
    for (std::size_t r = 0; r < b.rows.size(); ++r) in_compaction += b.num(r, "step") < relaxation_start;
    // The breakage at the start of shear in summary.json is that of the first shear row.
    const auto s = nlohmann::json::parse(slurp(dir / name / "summary.json"));
    std::size_t first_shear = 0;
    while (first_shear < h.rows.size() && h.rows[first_shear][h.col("stage")] != "shear") ++first_shear;
    EXPECT_LT(first_shear, h.rows.size());
    if (first_shear < h.rows.size()) {
      EXPECT_DOUBLE_EQ(s["breakage_percent_start_of_shear"].get<double>(),
                       h.num(first_shear, "breakage_percent"));
      EXPECT_DOUBLE_EQ(s["marsal_bg_start_of_shear"].get<double>(), h.num(first_shear, "marsal_bg"));
      if (in_compaction > 0) {
        EXPECT_GT(s["breakage_percent_start_of_shear"].get<double>(), 0.0);
      }
    }
    return in_compaction;
  };
  fs::create_directories(dir);
  EXPECT_GT(run("listed", "--set breakage.stages='[\"compaction\", \"shear\"]'"), 0);
  EXPECT_EQ(run("default", ""), 0);
  talus_test::remove_unless_failed(dir);
}

}  // namespace
