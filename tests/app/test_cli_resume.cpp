// Checkpoint and resume end to end (issue 7): a run killed with SIGKILL in the middle of the shear stage
// and resumed finishes with the same history.csv, breaks.csv and particles_final.csv bytes as an
// uninterrupted run; SIGTERM stops a run cleanly with a checkpoint and status "interrupted"; a corrupt
// newest checkpoint makes resume fall back to the previous one; a numerically unstable run stops with
// status "failed" and a message naming the step and the particles.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "cli_helpers.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus_test::slurp;

namespace {

// The demo case reduced: 60 particles with breakage, 6 % axial strain, a checkpoint every 2000 steps.
std::vector<std::string> case_args(const fs::path& out, bool quiet = true) {
  std::vector<std::string> args = {"run",   std::string(TALUS_EXAMPLES) + "/demo.toml",
                                   "--set", "sample.n_particles=60",
                                   "--set", "test.axial_strain_max=0.06",
                                   "--set", "output.checkpoint_every=2000",
                                   "--out", out.string()};
  if (quiet) args.push_back("--quiet");
  return args;
}

// Starts `talus ARGS` as a child process (stdout and stderr to `log`); returns its pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    std::string bin = TALUS_BIN;
    argv.push_back(bin.data());
    std::vector<std::string> copy = args;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(bin.c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Waits until the run's newest checkpoint is one of the shear stage (the history so far has shear rows:
// the unfinished history is the hidden temporary file), or the run ended.
bool wait_for_shear_checkpoint(pid_t pid, const fs::path& out) {
  for (int k = 0; k < 3000; ++k) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    const std::string h = slurp(out / ".history.csv.tmp");
    if (h.find(",shear,") != std::string::npos && fs::exists(out / "checkpoint" / "state.prev.bin")) {
      std::error_code ec;
      const auto t = fs::last_write_time(out / "checkpoint" / "state.bin", ec);
      // A checkpoint written after the first shear rows.
      if (!ec && t > fs::last_write_time(out / "psd_initial.csv")) return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

class CliResume : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    base_ = talus_test::scratch_path("talus_cli_resume");
    fs::remove_all(base_);
    fs::create_directories(base_);
    // The reference: an uninterrupted run.
    ref_rc_ = wait_exit(spawn(case_args(base_ / "ref"), base_ / "ref.log"));
  }
  static void TearDownTestSuite() { talus_test::remove_unless_failed(base_); }
  static void expect_same_results(const fs::path& dir) {
    for (const char* f : {"history.csv", "breaks.csv", "particles_final.csv", "psd_final.csv"}) {
      EXPECT_EQ(slurp(base_ / "ref" / f), slurp(dir / f)) << f << " differs from the uninterrupted run";
    }
    // The snapshots too, with their fields measured from the start of shear (the displacement reference
    // is part of the checkpoint), the series files and the peak snapshot.
    int n_vtk = 0;
    for (const auto& e : fs::directory_iterator(base_ / "ref" / "vtk")) {
      const fs::path name = e.path().filename();
      EXPECT_EQ(slurp(e.path()), slurp(dir / "vtk" / name)) << "vtk/" << name.string() << " differs";
      ++n_vtk;
    }
    EXPECT_GT(n_vtk, 10);
    EXPECT_TRUE(fs::exists(dir / "vtk" / "series_shear.pvd"));
  }
  static inline fs::path base_;
  static inline int ref_rc_ = -1;
};

TEST_F(CliResume, KilledInShearAndResumedGivesTheSameFiles) {
  ASSERT_EQ(ref_rc_, 0) << slurp(base_ / "ref.log");
  const fs::path dir = base_ / "killed";
  const pid_t pid = spawn(case_args(dir), base_ / "killed.log");
  ASSERT_TRUE(wait_for_shear_checkpoint(pid, dir)) << "the run ended before a shear checkpoint";
  kill(pid, SIGKILL);
  wait_exit(pid);
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
  EXPECT_EQ(talus_test::talus("resume " + dir.string() + " --quiet", base_ / "resume.log"), 0)
      << slurp(base_ / "resume.log");
  expect_same_results(dir);
  EXPECT_EQ(nlohmann::json::parse(slurp(dir / "summary.json"))["status"], "completed");
}

// Without --quiet: the stopped run ends with one line that says where it stopped and how to continue it;
// the resumed run's progress rate is that of its own steps (not the absolute step over its time).
TEST_F(CliResume, SigtermStopsWithACheckpointAndResumes) {
  ASSERT_EQ(ref_rc_, 0);
  const fs::path dir = base_ / "term";
  const pid_t pid = spawn(case_args(dir, false), base_ / "term.log");
  ASSERT_TRUE(wait_for_shear_checkpoint(pid, dir));
  kill(pid, SIGTERM);
  EXPECT_EQ(wait_exit(pid), 1) << slurp(base_ / "term.log");
  const auto s = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "state.bin"));
  const std::string log = slurp(base_ / "term.log");
  const std::string stop =
      "talus: interrupted at step " + std::to_string(s["steps"].get<long>()) + " (shear stage) after ";
  EXPECT_NE(log.find(stop), std::string::npos) << log;
  EXPECT_NE(log.find("`talus resume " + dir.string() + "` continues the run\n"), std::string::npos) << log;
  EXPECT_EQ(log.find("(interrupted)"), std::string::npos) << log;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(talus_test::talus("resume " + dir.string(), base_ / "term_resume.log"), 0)
      << slurp(base_ / "term_resume.log");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  expect_same_results(dir);
  // The last progress line's rate against the resumed steps over the command's whole time (which also
  // loads the checkpoint and writes the results, so the true stepping rate is somewhat higher).
  const std::string resumed = slurp(base_ / "term_resume.log");
  const auto end = resumed.rfind(" steps/s");
  ASSERT_NE(end, std::string::npos) << resumed;
  const double rate = std::stod(resumed.substr(resumed.rfind(' ', end - 1) + 1));
  const auto done = nlohmann::json::parse(slurp(dir / "summary.json"))["steps"].get<long>();
  const double own = static_cast<double>(done - s["steps"].get<long>()) / seconds;
  EXPECT_GT(rate, 0.5 * own) << resumed;
  EXPECT_LT(rate, 3.0 * own) << resumed;
  EXPECT_NE(resumed.find("talus: completed in "), std::string::npos) << resumed;
}

TEST_F(CliResume, CorruptNewestCheckpointFallsBackToThePreviousOne) {
  ASSERT_EQ(ref_rc_, 0);
  const fs::path dir = base_ / "corrupt";
  const pid_t pid = spawn(case_args(dir), base_ / "corrupt.log");
  ASSERT_TRUE(wait_for_shear_checkpoint(pid, dir));
  kill(pid, SIGKILL);
  wait_exit(pid);
  // Flip a byte in the middle of the newest checkpoint: its checksum no longer matches.
  const fs::path newest = dir / "checkpoint" / "state.bin";
  std::string bytes = slurp(newest);
  ASSERT_GT(bytes.size(), 100U);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x5a);
  // A new file, not a rewrite in place: the rotation hard-links state.bin to state.prev.bin before it
  // renames the new checkpoint over state.bin, so a run killed between the two leaves both names on one
  // inode, and writing through one would corrupt the other as well.
  fs::remove(newest);
  std::ofstream(newest, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_EQ(talus_test::talus("resume " + dir.string(), base_ / "corrupt_resume.log"), 0)
      << slurp(base_ / "corrupt_resume.log");
  EXPECT_NE(slurp(base_ / "corrupt_resume.log").find("previous checkpoint"), std::string::npos);
  expect_same_results(dir);
  // Both checkpoints unusable: resume says why and fails.
  const fs::path both = base_ / "both";
  fs::create_directories(both / "checkpoint");
  fs::copy_file(dir / "config.resolved.toml", both / "config.resolved.toml");
  std::ofstream(both / "checkpoint" / "state.bin") << "garbage";
  EXPECT_EQ(talus_test::talus("resume " + both.string(), base_ / "both.log"), 1);
  const std::string msg = slurp(base_ / "both.log");
  EXPECT_NE(msg.find("state.bin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("state.prev.bin"), std::string::npos) << msg;
}

TEST_F(CliResume, UnstableRunFailsWithAMessageNamingStepAndParticles) {
  // A time step far above the critical one (dt_safety 1 is 2 sqrt(m/k)), no damping: the explicit
  // scheme blows up within the compaction.
  const fs::path dir = base_ / "unstable";
  const int rc = talus_test::talus(
      std::string("run ") + TALUS_EXAMPLES +
          "/demo.toml --quiet --set sample.n_particles=30 --set test.boundary=walls --set dem.dt_safety=1.0 "
          "--set dem.target_dt=0 --set material.local_damping=0 --out " +
          dir.string(),
      base_ / "unstable.log");
  EXPECT_EQ(rc, 1);
  const std::string msg = slurp(base_ / "unstable.log");
  EXPECT_NE(msg.find("failed at step"), std::string::npos) << msg;
  EXPECT_NE(msg.find("particle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("time step"), std::string::npos) << msg;
  const nlohmann::json summary = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(summary["status"], "failed");
  EXPECT_EQ(summary["failure_cause"], "time_step");  // nothing breaks in the compaction
  // It fails after step 10000, so the default checkpoint interval left a checkpoint of the last good
  // state, and the message names it. Resumed from it, the run fails again at the same step, the same way.
  ASSERT_GT(summary["steps"].get<std::int64_t>(), 10000);
  EXPECT_TRUE(fs::exists(dir / "checkpoint" / "state.bin"));
  EXPECT_NE(msg.find("the last good checkpoint is " + (dir / "checkpoint" / "state.bin").string()),
            std::string::npos)
      << msg;
  EXPECT_EQ(talus_test::talus("resume " + dir.string() + " --quiet", base_ / "unstable_resume.log"), 1);
  const nlohmann::json again = nlohmann::json::parse(slurp(dir / "summary.json"));
  EXPECT_EQ(again["stop_reason"], summary["stop_reason"]);
  EXPECT_EQ(again["failure_cause"], "time_step");
}

TEST_F(CliResume, ResumeRefusesACompletedRun) {
  ASSERT_EQ(ref_rc_, 0);
  EXPECT_EQ(talus_test::talus("resume " + (base_ / "ref").string(), base_ / "done.log"), 2);
  EXPECT_NE(slurp(base_ / "done.log").find("completed"), std::string::npos);
}

}  // namespace
