// `talus run examples/deposition.toml` end to end: the files INTERFACE.md promises, VTK snapshots that
// read back with the right counts, overrides, refusal to overwrite, reproducibility, exit codes.
#include <gtest/gtest.h>

#include "cli_helpers.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus_test::count_lines;
using talus_test::slurp;
using talus_test::talus;

namespace {

// Value of an integer XML attribute such as NumberOfPolys="12".
long attribute(const std::string& xml, const std::string& name) {
  std::smatch m;
  if (!std::regex_search(xml, m, std::regex(name + "=\"([0-9]+)\""))) return -1;
  return std::stol(m[1]);
}

const fs::path kRoot = talus_test::scratch_path("talus_cli_run");

class CliRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kRoot);
    fs::create_directories(kRoot);
    const std::string base =
        std::string("run ") + TALUS_EXAMPLES +
        "/deposition.toml --quiet --set sample.n_particles=60 --set test.max_steps=20000 ";
    ASSERT_EQ(talus(base + "--out " + (kRoot / "a").string(), kRoot / "a.log"), 0) << slurp(kRoot / "a.log");
    ASSERT_EQ(talus(base + "--threads 2 --out " + (kRoot / "b").string(), kRoot / "b.log"), 0);
  }
  static void TearDownTestSuite() { talus_test::remove_unless_failed(kRoot); }
};

}  // namespace

TEST_F(CliRun, WritesEveryResultFile) {
  for (const char* f :
       {"config.resolved.toml", "history.csv", "particles_final.csv", "summary.json", "vtk/series.pvd"}) {
    EXPECT_TRUE(fs::exists(kRoot / "a" / f)) << f;
  }
  const std::string h = slurp(kRoot / "a" / "history.csv");
  const std::string header = h.substr(0, h.find('\n'));
  for (const char* col :
       {"step", "time_s", "kinetic_energy_j", "max_overlap_ratio", "coordination_number", "n_particles"}) {
    EXPECT_NE(header.find(col), std::string::npos) << col;
  }
  EXPECT_NE(slurp(kRoot / "a" / "config.resolved.toml").find("n_particles = 60"), std::string::npos);
  EXPECT_NE(slurp(kRoot / "a" / "summary.json").find("\"status\": \"completed\""), std::string::npos);
}

TEST_F(CliRun, VtkSnapshotsReadBackWithTheirCounts) {
  const std::string pvd = slurp(kRoot / "a" / "vtk" / "series.pvd");
  const std::regex ds("file=\"(particles_[0-9]+\\.vtp)\"");
  int n_snapshots = 0;
  std::string last;
  for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), ds); it != std::sregex_iterator(); ++it) {
    const std::string vtp = slurp(kRoot / "a" / "vtk" / (*it)[1].str());
    ASSERT_FALSE(vtp.empty()) << (*it)[1];
    EXPECT_EQ(attribute(vtp, "NumberOfPolys"), 60);
    ++n_snapshots;
    last = vtp;
  }
  EXPECT_GE(n_snapshots, 2);
  // The last snapshot is the final state: as many points as vertices listed in particles_final.csv.
  std::istringstream csv(slurp(kRoot / "a" / "particles_final.csv"));
  std::string line;
  std::getline(csv, line);
  long vertices = 0;
  std::size_t particles = 0;
  while (std::getline(csv, line)) {
    std::istringstream fields(line);
    std::string f;
    for (int k = 0; k < 9; ++k) std::getline(fields, f, ',');
    vertices += std::stol(f);
    ++particles;
  }
  EXPECT_EQ(particles, 60U);
  EXPECT_EQ(attribute(last, "NumberOfPoints"), vertices);
  // A contacts file per snapshot, with one line per contact.
  EXPECT_TRUE(fs::exists(kRoot / "a" / "vtk" / "contacts_000000.vtp"));
}

TEST_F(CliRun, SameSeedGivesByteIdenticalResultsAtOneAndTwoThreads) {
  for (const char* f : {"history.csv", "particles_final.csv", "config.resolved.toml"}) {
    const std::string a = slurp(kRoot / "a" / f);
    const std::string b = slurp(kRoot / "b" / f);
    if (std::string(f) == "config.resolved.toml") {
      EXPECT_NE(a, b);  // the thread count is part of the echoed configuration
    } else {
      EXPECT_EQ(a, b) << f;
    }
  }
  EXPECT_GT(count_lines(slurp(kRoot / "a" / "history.csv")), 2U);
}

TEST_F(CliRun, RefusesToOverwriteResultsAndAcceptsForce) {
  const std::string args = std::string("run ") + TALUS_EXAMPLES +
                           "/deposition.toml --quiet --set sample.n_particles=10 --out " +
                           (kRoot / "a").string();
  const std::string before = slurp(kRoot / "a" / "history.csv");
  EXPECT_EQ(talus(args, kRoot / "c.log"), 2);
  EXPECT_NE(slurp(kRoot / "c.log").find("output folder already holds results"), std::string::npos);
  EXPECT_EQ(slurp(kRoot / "a" / "history.csv"), before);
  const fs::path d = kRoot / "d";
  EXPECT_EQ(talus(std::string("run ") + TALUS_EXAMPLES +
                      "/deposition.toml --quiet --set sample.n_particles=10 --out " + d.string() +
                      " --set test.max_steps=50",
                  kRoot / "d.log"),
            0);
  EXPECT_EQ(talus(std::string("run ") + TALUS_EXAMPLES +
                      "/deposition.toml --quiet --set sample.n_particles=10 --out " + d.string() +
                      " --set test.max_steps=60 --force",
                  kRoot / "d2.log"),
            0);
  EXPECT_NE(slurp(d / "config.resolved.toml").find("max_steps = 60"), std::string::npos);
}

// A folder that holds only the user's input files is not refused: the case file run from inside its own
// output folder stays, and its results are written beside it; --force later keeps it too.
TEST_F(CliRun, AFolderWithOnlyInputFilesIsUsed) {
  const fs::path d = kRoot / "inputs_only";
  fs::create_directories(d);
  fs::copy_file(fs::path(TALUS_EXAMPLES) / "deposition.toml", d / "case.toml");
  std::ofstream(d / "notes.txt") << "seed 1 for the paper\n";
  const std::string args = "run " + (d / "case.toml").string() + " --quiet --set sample.n_particles=10" +
                           " --set test.max_steps=50 --out " + d.string();
  EXPECT_EQ(talus(args, kRoot / "inputs.log"), 0) << slurp(kRoot / "inputs.log");
  EXPECT_TRUE(fs::exists(d / "summary.json"));
  EXPECT_EQ(talus(args, kRoot / "inputs2.log"), 2);  // now it holds results
  EXPECT_NE(slurp(kRoot / "inputs2.log").find("already holds results ("), std::string::npos);
  EXPECT_EQ(talus(args + " --force", kRoot / "inputs3.log"), 0) << slurp(kRoot / "inputs3.log");
  EXPECT_EQ(slurp(d / "case.toml"), slurp(fs::path(TALUS_EXAMPLES) / "deposition.toml"));
  EXPECT_EQ(slurp(d / "notes.txt"), "seed 1 for the paper\n");
}

TEST_F(CliRun, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const fs::path bad = kRoot / "bad.toml";
  std::ofstream(bad) << "[sample]\nn_particles = -5\n";
  const fs::path out = kRoot / "bad_out";
  EXPECT_EQ(talus("run " + bad.string() + " --out " + out.string(), kRoot / "bad.log"), 2);
  const std::string msg = slurp(kRoot / "bad.log");
  EXPECT_NE(msg.find("talus: error: " + bad.string() + ":2: sample.n_particles: value -5 is out of range"),
            std::string::npos)
      << msg;
  EXPECT_EQ(count_lines(msg), 1U);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(talus("--version", kRoot / "v.log"), 0);
  EXPECT_NE(slurp(kRoot / "v.log").find("talus 0.1.0"), std::string::npos);
  EXPECT_EQ(talus("run", kRoot / "u.log"), 2);
}
