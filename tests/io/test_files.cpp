// Output safety: atomic writes and the refusal to overwrite results.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"
#include "scratch.hpp"

using namespace talus;
namespace fs = std::filesystem;

TEST(Files, RefusesAFolderWithResultsUnlessForced) {
  const fs::path dir = talus_test::scratch_path("talus_test_files");
  fs::remove_all(dir);
  io::prepare_output_dir(dir, false);  // new folder: fine
  io::write_file_atomic(dir / "summary.json", "{}\n");
  EXPECT_THROW(io::prepare_output_dir(dir, false), InputError);
  EXPECT_TRUE(fs::exists(dir / "summary.json"));  // nothing lost
  io::prepare_output_dir(dir, true);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

// A folder that holds only the user's own files (the case file beside its results-to-be) is not one that
// "holds results": it is used as it is, and --force removes only what talus wrote, never those files.
TEST(Files, InputFilesAreNotResults) {
  const fs::path dir = talus_test::scratch_path("talus_test_files_inputs");
  fs::remove_all(dir);
  fs::create_directories(dir / "notes");
  std::ofstream(dir / "case.toml") << "name = \"x\"\n";
  io::prepare_output_dir(dir, false);
  EXPECT_TRUE(fs::exists(dir / "case.toml"));
  for (const char* name : {"history.csv", ".history.csv.tmp", "vtk", "report.html"}) {
    if (std::string(name) == "vtk") {
      fs::create_directories(dir / name);
    } else {
      std::ofstream(dir / name) << "";
    }
    try {
      io::prepare_output_dir(dir, false);
      ADD_FAILURE() << name << " was not taken for a result";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("already holds results"), std::string::npos) << e.what();
    }
    fs::remove_all(dir / name);
  }
  std::ofstream(dir / "history.csv") << "step\n";
  fs::create_directories(dir / "checkpoint");
  io::prepare_output_dir(dir, true);
  EXPECT_FALSE(fs::exists(dir / "history.csv"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));
  EXPECT_TRUE(fs::exists(dir / "case.toml"));
  EXPECT_TRUE(fs::is_directory(dir / "notes"));
  EXPECT_TRUE(io::is_result_entry(".summary.json.tmp"));
  EXPECT_FALSE(io::is_result_entry(".case.toml.tmp"));
  EXPECT_FALSE(io::is_result_entry(".tmp"));
  EXPECT_FALSE(io::is_result_entry("history.csv.bak"));
  fs::remove_all(dir);
}

TEST(Files, AtomicWriteLeavesNoTemporary) {
  const fs::path dir = talus_test::scratch_path("talus_test_atomic");
  fs::remove_all(dir);
  fs::create_directories(dir);
  io::write_file_atomic(dir / "a.txt", "one");
  io::write_file_atomic(dir / "a.txt", "two");
  std::ifstream in(dir / "a.txt");
  std::string s;
  in >> s;
  EXPECT_EQ(s, "two");
  int n = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++n;
  EXPECT_EQ(n, 1);
  fs::remove_all(dir);
}

TEST(Files, DoublesRoundTrip) {
  for (double v : {0.1, 1.0 / 3.0, 2e7, -1.2345678901234567e-300, 1000.0}) {
    EXPECT_EQ(std::stod(io::format_double(v)), v);
  }
  EXPECT_EQ(io::format_double(1000.0), "1000");
}

TEST(Files, CheckpointsRotateAndLeaveNoTemporaryFile) {
  // Two checkpoints of different steps: the newest is state.bin, the one before state.prev.bin, and both
  // read back; no temporary file is left.
  const fs::path dir = talus_test::scratch_path("talus_test_checkpoint_rotation");
  fs::remove_all(dir);
  io::Checkpoint c;
  c.restart.step = 100;
  io::write_checkpoint(dir, c);
  EXPECT_FALSE(fs::exists(dir / "checkpoint" / "state.prev.bin"));
  c.restart.step = 200;
  io::write_checkpoint(dir, c);
  EXPECT_EQ(io::read_checkpoint(dir, nullptr).restart.step, 200);
  fs::remove(dir / "checkpoint" / "state.bin");
  std::string note;
  EXPECT_EQ(io::read_checkpoint(dir, &note).restart.step, 100);
  for (const auto& e : fs::directory_iterator(dir / "checkpoint"))
    EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
  fs::remove_all(dir);
}
