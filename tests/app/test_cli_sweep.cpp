// `talus sweep` end to end on a four-case sweep of a tiny biaxial test: the same sweep.csv (wall times
// aside) with --jobs 1, --jobs 2, under `mpirun -np 2` and in parts; a failed case is recorded while the
// others finish; a sweep killed mid-way and run again completes with the same sweep.csv as an uninterrupted
// one; bad sweep files exit 2 with one line and write nothing; `talus plot` draws the study figures.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include "cli_helpers.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus_test::count_lines;
using talus_test::slurp;
using talus_test::talus;

namespace {

const fs::path kRoot = talus_test::scratch_path("talus_cli_sweep");

// A few tenths of a second a case: a loose 24-particle sample between walls (too few for a ring of
// particles), preparation stages cut at 5000 steps each (the sweep's machinery, not the sample, is under
// test), 1 % axial strain, about 8000 steps in all, with breaks at 8 MPa; a checkpoint every 2000 steps, so
// a killed sweep has something to resume.
const char* const kBase = R"(name = "tiny"
[sample]
n_particles = 24
seed = 3
[test]
kind = "biaxial"
boundary = "walls"
confining_pressure = "1 MPa"
axial_strain_max = 0.01
inertial_number = 0.01
stage_max_steps = 5000
[breakage]
check_every = 5
[output]
every = 500
checkpoint_every = 2000
)";

const char* const kSweep = R"(base = "tiny.toml"
[set]
"output.every" = 1000
[vary]
"test.confining_pressure" = ["2 MPa", "8 MPa"]
"breakage.enabled" = [true, false]
)";

const std::vector<std::string> kCases = {
    "confining_pressure=2MPa_enabled=true", "confining_pressure=2MPa_enabled=false",
    "confining_pressure=8MPa_enabled=true", "confining_pressure=8MPa_enabled=false"};

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

std::string sweep_args(const std::string& out, const std::string& extra = "") {
  return "sweep " + (kRoot / "sweep.toml").string() + " --out " + (kRoot / out).string() + " --quiet " +
         extra;
}

// sweep.csv without its last column, wall_time_s, the one figure that varies between identical runs.
std::string without_wall_time(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::string out;
  while (std::getline(in, line)) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

bool completed(const fs::path& case_dir) {
  return slurp(case_dir / "summary.json").find("\"status\": \"completed\"") != std::string::npos;
}

class CliSweep : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kRoot);
    fs::create_directories(kRoot);
    write(kRoot / "tiny.toml", kBase);
    write(kRoot / "sweep.toml", kSweep);
    ASSERT_EQ(talus(sweep_args("j1"), kRoot / "j1.log"), 0) << slurp(kRoot / "j1.log");
  }
  static void TearDownTestSuite() { talus_test::remove_unless_failed(kRoot); }
  static std::string reference() { return without_wall_time(slurp(kRoot / "j1" / "sweep.csv")); }
};

}  // namespace

TEST_F(CliSweep, EveryCaseInItsFolderAndSweepCsvInCaseOrder) {
  const std::vector<std::string> rows = lines_of(slurp(kRoot / "j1" / "sweep.csv"));
  ASSERT_EQ(rows.size(), 5U);
  EXPECT_EQ(rows[0],
            "case,status,output.every,test.confining_pressure,breakage.enabled,phi_max_deg,q_max_pa,"
            "breakage_percent_final,marsal_bg_final,n_break_events,wall_time_s");
  for (std::size_t k = 0; k < kCases.size(); ++k) {
    EXPECT_EQ(rows[k + 1].rfind(kCases[k] + ",completed,1000,", 0), 0U) << rows[k + 1];
    for (const char* f : {"config.resolved.toml", "history.csv", "summary.json", "breaks.csv"})
      EXPECT_TRUE(fs::exists(kRoot / "j1" / kCases[k] / f)) << kCases[k] << "/" << f;
  }
  EXPECT_NE(rows[1].find(",2000000,true,"), std::string::npos) << rows[1];
  // Each case is named after its values in its own summary, and ran with one thread.
  EXPECT_NE(slurp(kRoot / "j1" / kCases[3] / "summary.json").find("\"case\": \"" + kCases[3] + "\""),
            std::string::npos);
  EXPECT_NE(slurp(kRoot / "j1" / kCases[3] / "config.resolved.toml").find("threads = 1"), std::string::npos);
  EXPECT_NE(slurp(kRoot / "j1" / "sweep.resolved.toml").find("name = \"" + kCases[2] + "\""),
            std::string::npos);
  // A case's log is kept only when it said something: here each tiny case warns that its shear (at
  // inertial number 0.01, for speed) was not quasi-static, and says nothing else.
  if (fs::exists(kRoot / "j1" / "logs")) {
    for (const auto& e : fs::directory_iterator(kRoot / "j1" / "logs")) {
      const std::string log = slurp(e.path());
      EXPECT_NE(log.find("warning: the shear was not quasi-static"), std::string::npos) << e.path();
      EXPECT_EQ(std::count(log.begin(), log.end(), '\n'), 1) << log;
    }
  }
}

TEST_F(CliSweep, TwoJobsGiveTheSameResults) {
  ASSERT_EQ(talus(sweep_args("j2", "--jobs 2"), kRoot / "j2.log"), 0) << slurp(kRoot / "j2.log");
  EXPECT_EQ(without_wall_time(slurp(kRoot / "j2" / "sweep.csv")), reference());
  for (const std::string& c : kCases)
    EXPECT_EQ(slurp(kRoot / "j2" / c / "history.csv"), slurp(kRoot / "j1" / c / "history.csv")) << c;
}

TEST_F(CliSweep, MpiRanksGiveTheSameResults) {
  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun is not on PATH";
  const std::string cmd = std::string("mpirun ") + (getuid() == 0 ? "--allow-run-as-root " : "") +
                          "-np 2 --oversubscribe " + TALUS_BIN + " " + sweep_args("mpi") + " >" +
                          (kRoot / "mpi.log").string() + " 2>&1";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << slurp(kRoot / "mpi.log");
  EXPECT_EQ(without_wall_time(slurp(kRoot / "mpi" / "sweep.csv")), reference());
  EXPECT_FALSE(fs::exists(kRoot / "mpi" / ".sweep" / "rank-1.json"));  // rank 0 consumed it
}

TEST_F(CliSweep, PartsOfAJobArrayThenOneSweepGiveTheSameResults) {
  EXPECT_EQ(talus(sweep_args("parts", "--part 1/2"), kRoot / "part1.log"), 0) << slurp(kRoot / "part1.log");
  EXPECT_EQ(talus(sweep_args("parts", "--part 0/2 --jobs 2"), kRoot / "part0.log"), 0);
  EXPECT_FALSE(fs::exists(kRoot / "parts" / "sweep.csv"));  // a part leaves the table to the last sweep
  const std::string second = slurp(kRoot / "parts" / kCases[1] / "summary.json");
  EXPECT_EQ(talus(sweep_args("parts"), kRoot / "parts.log"), 0) << slurp(kRoot / "parts.log");
  EXPECT_EQ(slurp(kRoot / "parts" / kCases[1] / "summary.json"), second);  // nothing ran again
  EXPECT_EQ(without_wall_time(slurp(kRoot / "parts" / "sweep.csv")), reference());
  EXPECT_EQ(talus(sweep_args("parts", "--part 2/2"), kRoot / "part2.log"), 2);
}

TEST_F(CliSweep, FailedCasesAreRecordedAndTheOthersFinish) {
  // One case that fails while running (the time step is too large: the numerical health check stops
  // it), and a file where another case's folder should be, so that it cannot start at all.
  write(kRoot / "fail.toml",
        std::string(kSweep) + "[[case]]\nname = \"unstable\"\nset = { \"dem.dt_safety\" = 1.0 }\n");
  fs::create_directories(kRoot / "fail");
  write(kRoot / "fail" / kCases[1], "in the way\n");
  const std::string args =
      "sweep " + (kRoot / "fail.toml").string() + " --out " + (kRoot / "fail").string() + " --quiet";
  EXPECT_EQ(talus(args, kRoot / "fail.log"), 1);
  const std::string log = slurp(kRoot / "fail.log");
  EXPECT_NE(log.find(kCases[1] + " failed (exit status 2): talus: error:"), std::string::npos) << log;
  EXPECT_NE(log.find("unstable failed (exit status 1): talus: error: the run failed at step"),
            std::string::npos)
      << log;
  const std::vector<std::string> rows = lines_of(without_wall_time(slurp(kRoot / "fail" / "sweep.csv")));
  const std::vector<std::string> ref = lines_of(reference());
  ASSERT_EQ(rows.size(), 6U);
  EXPECT_NE(rows[0].find(",breakage.enabled,dem.dt_safety,phi_max_deg,"), std::string::npos) << rows[0];
  EXPECT_EQ(rows[2], kCases[1] + ",failed,1000,2000000,false,0.1,,,,,");
  EXPECT_EQ(rows[5], "unstable,failed,1000,1000000,false,1,,,,,");
  // The others completed with the results of the reference sweep: the same five figures.
  const auto figures = [](const std::string& row) {
    std::size_t at = row.size();
    for (int k = 0; k < 5; ++k) at = row.rfind(',', at - 1);
    return row.substr(at);
  };
  for (std::size_t k : {1U, 3U, 4U}) {
    EXPECT_EQ(rows[k].rfind(kCases[k - 1] + ",completed,", 0), 0U) << rows[k];
    EXPECT_EQ(figures(rows[k]), figures(ref[k]));
  }
  // Out of the way, the sweep run again runs that case and the failed one, and only those.
  fs::remove(kRoot / "fail" / kCases[1]);
  const std::string before = slurp(kRoot / "fail" / kCases[0] / "summary.json");
  EXPECT_EQ(talus(args, kRoot / "fail2.log"), 1);
  EXPECT_EQ(slurp(kRoot / "fail" / kCases[0] / "summary.json"), before);
  const std::vector<std::string> again = lines_of(without_wall_time(slurp(kRoot / "fail" / "sweep.csv")));
  ASSERT_EQ(again.size(), 6U);
  EXPECT_EQ(figures(again[2]), figures(ref[2]));
  EXPECT_EQ(again[5], rows[5]);
}

TEST_F(CliSweep, ACaseThatRepeatsAnotherIsRunOnceAndGetsItsResults) {
  // "again" is the third case of the product under another name (the reference study repeats its base
  // rock and its base Rat_F this way).
  write(kRoot / "repeat.toml", std::string(kSweep) +
                                   "[[case]]\nname = \"again\"\nset = { \"test.confining_pressure\" = "
                                   "\"8e6 Pa\", \"breakage.enabled\" = true }\n");
  const fs::path out = kRoot / "repeat";
  const std::string args = "sweep " + (kRoot / "repeat.toml").string() + " --out " + out.string();
  ASSERT_EQ(talus(args, kRoot / "repeat.log"), 0) << slurp(kRoot / "repeat.log");
  const std::string log = slurp(kRoot / "repeat.log");
  EXPECT_NE(log.find("1 of 5 cases repeat the configuration of an earlier case"), std::string::npos) << log;
  EXPECT_NE(log.find("4 of 4 cases to run"), std::string::npos) << log;
  EXPECT_NE(log.find("again: the same configuration as " + kCases[2] + "; its results copied"),
            std::string::npos)
      << log;
  for (const char* f : {"history.csv", "breaks.csv", "particles_final.csv"})
    EXPECT_EQ(slurp(out / "again" / f), slurp(kRoot / "j1" / kCases[2] / f)) << f;
  const std::string summary = slurp(out / "again" / "summary.json");
  EXPECT_NE(summary.find("\"case\": \"again\""), std::string::npos) << summary;
  EXPECT_NE(summary.find("\"same_configuration_as\": \"" + kCases[2] + "\""), std::string::npos);
  EXPECT_NE(slurp(out / "again" / "config.resolved.toml").find("name = 'again'"), std::string::npos);
  const std::vector<std::string> rows = lines_of(without_wall_time(slurp(out / "sweep.csv")));
  const std::vector<std::string> ref = lines_of(reference());
  ASSERT_EQ(rows.size(), 6U);
  for (std::size_t k = 1; k < 5; ++k) EXPECT_EQ(rows[k], ref[k]);
  EXPECT_EQ(rows[5].substr(rows[5].find(',')), ref[3].substr(ref[3].find(',')));
  // Run again: nothing to run, and the copy is kept.
  ASSERT_EQ(talus(args, kRoot / "repeat2.log"), 0) << slurp(kRoot / "repeat2.log");
  EXPECT_NE(slurp(kRoot / "repeat2.log").find("0 of 4 cases to run"), std::string::npos);
  EXPECT_EQ(slurp(out / "again" / "summary.json"), summary);
}

TEST_F(CliSweep, AKilledSweepRunAgainGivesTheSameResults) {
  const fs::path out = kRoot / "killed";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string log = (kRoot / "killed.log").string();
    if (!std::freopen(log.c_str(), "w", stderr)) _exit(127);
    const std::string sweep = (kRoot / "sweep.toml").string();
    execl(TALUS_BIN, "talus", "sweep", sweep.c_str(), "--out", out.c_str(), "--quiet",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Killed once the first case has completed and a later one has written a checkpoint.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  const auto midway = [&out] {
    if (!completed(out / kCases[0])) return false;
    for (const std::string& c : kCases) {
      if (!completed(out / c) && fs::exists(out / c / "checkpoint" / "state.bin")) return true;
    }
    return false;
  };
  while (!midway() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(completed(out / kCases[0]));
  EXPECT_FALSE(completed(out / kCases[3])) << "the sweep was not killed mid-way";
  EXPECT_FALSE(fs::exists(out / "sweep.csv"));
  const std::string first = slurp(out / kCases[0] / "summary.json");
  // Run again at once: it waits for the killed sweep's running case to stop, then resumes it from its
  // checkpoint and runs the cases that never started.
  const std::string again = "sweep " + (kRoot / "sweep.toml").string() + " --out " + out.string();
  ASSERT_EQ(talus(again, kRoot / "killed2.log"), 0) << slurp(kRoot / "killed2.log");
  EXPECT_NE(slurp(kRoot / "killed2.log").find("from its checkpoint"), std::string::npos)
      << slurp(kRoot / "killed2.log");
  EXPECT_EQ(slurp(out / kCases[0] / "summary.json"), first);  // completed cases are not run again
  EXPECT_EQ(without_wall_time(slurp(out / "sweep.csv")), reference());
  for (const std::string& c : kCases)
    EXPECT_EQ(slurp(out / c / "history.csv"), slurp(kRoot / "j1" / c / "history.csv")) << c;
}

// Cells of a sweep.csv row (no quoted cells in these tables).
std::vector<std::string> cells_of(const std::string& row) {
  std::vector<std::string> out;
  std::size_t from = 0;
  for (std::size_t at; (at = row.find(',', from)) != std::string::npos; from = at + 1)
    out.push_back(row.substr(from, at - from));
  out.push_back(row.substr(from));
  return out;
}

TEST_F(CliSweep, SeedsOfAConfigurationAreAggregatedOverTheCompletedCases) {
  // Two pressures, three seeds each; one case cannot start (a file where its folder goes), so its
  // configuration has two completed seeds.
  write(kRoot / "seeds.toml",
        "base = \"tiny.toml\"\n[set]\n\"breakage.enabled\" = false\n"
        "[vary]\n\"test.confining_pressure\" = [\"2 MPa\", \"8 MPa\"]\n"
        "\"sample.seed\" = [3, 4, 5]\n");
  const fs::path out = kRoot / "seeds";
  fs::create_directories(out);
  write(out / "confining_pressure=8MPa_seed=5", "in the way\n");
  EXPECT_EQ(talus("sweep " + (kRoot / "seeds.toml").string() + " --out " + out.string() + " --quiet",
                  kRoot / "seeds.log"),
            1);
  const std::vector<std::string> rows = lines_of(slurp(out / "sweep.csv"));
  const std::vector<std::string> agg = lines_of(slurp(out / "sweep_aggregate.csv"));
  ASSERT_EQ(rows.size(), 7U) << slurp(kRoot / "seeds.log");
  ASSERT_EQ(agg.size(), 3U);
  const std::vector<std::string> head = cells_of(agg[0]);
  EXPECT_EQ(agg[0].substr(0, agg[0].find(",phi_max_deg_mean")),
            "configuration,n_cases,n_seeds,breakage.enabled,test.confining_pressure");
  EXPECT_EQ(agg[0].find("wall_time_s"), std::string::npos);  // it varies between identical runs
  const std::vector<std::string> columns = cells_of(rows[0]);
  const std::vector<std::string> figures = {"phi_max_deg", "q_max_pa", "breakage_percent_final",
                                            "marsal_bg_final", "n_break_events"};
  // By hand from sweep.csv: mean, sample sd, and mean -+ t sd / sqrt(n), with t(0.975) = tan(0.475 pi)
  // for one degree of freedom and sqrt(2 0.95^2 / (1 - 0.95^2)) for two.
  const double pi = 3.14159265358979323846;
  const double t_of[] = {0.0, std::tan(0.475 * pi), std::sqrt(2.0 * 0.9025 / (1.0 - 0.9025))};
  for (int g = 0; g < 2; ++g) {
    const std::vector<std::string> a = cells_of(agg[static_cast<std::size_t>(g + 1)]);
    EXPECT_EQ(a[0], g == 0 ? "confining_pressure=2MPa" : "confining_pressure=8MPa");
    EXPECT_EQ(a[1], "3");
    EXPECT_EQ(a[2], g == 0 ? "3" : "2");
    EXPECT_EQ(a[4], g == 0 ? "2000000" : "8000000");
    for (const std::string& f : figures) {
      const std::size_t col =
          static_cast<std::size_t>(std::find(columns.begin(), columns.end(), f) - columns.begin());
      ASSERT_LT(col, columns.size()) << f;
      std::vector<double> v;
      for (int k = 0; k < 3; ++k) {
        const std::vector<std::string> r = cells_of(rows[static_cast<std::size_t>(1 + 3 * g + k)]);
        if (r[1] == "completed") v.push_back(std::stod(r[col]));
      }
      ASSERT_EQ(v.size(), g == 0 ? 3U : 2U);
      double mean = 0, ss = 0;
      for (double x : v) mean += x / static_cast<double>(v.size());
      for (double x : v) ss += (x - mean) * (x - mean);
      const double sd = std::sqrt(ss / static_cast<double>(v.size() - 1));
      const double half = t_of[v.size() - 1] * sd / std::sqrt(static_cast<double>(v.size()));
      const std::size_t at =
          static_cast<std::size_t>(std::find(head.begin(), head.end(), f + "_mean") - head.begin());
      ASSERT_LT(at + 3, head.size()) << f;
      const double tol = 1e-9 * (std::abs(mean) + sd + 1.0);
      EXPECT_NEAR(std::stod(a[at]), mean, tol) << f;
      EXPECT_NEAR(std::stod(a[at + 1]), sd, tol) << f;
      EXPECT_NEAR(std::stod(a[at + 2]), mean - half, tol) << f;
      EXPECT_NEAR(std::stod(a[at + 3]), mean + half, tol) << f;
    }
  }
  // The seeds were really different samples: φmax differs between them.
  EXPECT_NE(cells_of(rows[1])[5], cells_of(rows[2])[5]);
}

TEST_F(CliSweep, BadSweepFilesExitTwoWithOneLineAndWriteNothing) {
  const struct {
    const char* name;
    const char* text;
    const char* message;
  } bad[] = {
      {"unknown_key", "base = \"tiny.toml\"\n[set]\n\"sample.n_partcles\" = 20\n",
       ":3: sample.n_partcles: unknown key; did you mean 'sample.n_particles'?"},
      {"wrong_type", "base = \"tiny.toml\"\n[vary]\n\"breakage.enabled\" = [true, \"no\"]\n",
       ":3: breakage.enabled: found a string (expected true or false)"},
      {"no_base", "base = \"missing.toml\"\n[vary]\n\"sample.seed\" = [1, 2]\n", ":1: base: case file "},
      {"same_names", "base = \"tiny.toml\"\n[[case]]\nname = \"a\"\n[[case]]\nname = \"a\"\n",
       ":4: case: two cases are named 'a' (the other at line 2)"},
  };
  for (const auto& b : bad) {
    const fs::path file = kRoot / (std::string(b.name) + ".toml");
    write(file, b.text);
    const fs::path out = kRoot / (std::string(b.name) + "_out");
    const fs::path log = kRoot / (std::string(b.name) + ".log");
    EXPECT_EQ(talus("sweep " + file.string() + " --out " + out.string(), log), 2) << b.name;
    const std::string msg = slurp(log);
    EXPECT_EQ(msg.rfind("talus: error: " + file.string() + b.message, 0), 0U) << msg;
    EXPECT_EQ(count_lines(msg), 1U) << msg;
    EXPECT_FALSE(fs::exists(out)) << b.name;
  }
}

TEST_F(CliSweep, PlotDrawsTheStudyFigures) {
  ASSERT_EQ(talus("plot " + (kRoot / "j1").string(), kRoot / "plot.log"), 0) << slurp(kRoot / "plot.log");
  for (const char* f : {"sweep_curves.png", "sweep_paths.png", "sweep_phi_max.png", "sweep_breakage.png",
                        "sweep_bg_ratio.png"})
    EXPECT_TRUE(fs::exists(kRoot / "j1" / "figures" / f)) << f;
}
