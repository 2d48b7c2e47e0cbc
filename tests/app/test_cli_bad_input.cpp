// Bad input end to end (issue 7): every command refuses each kind of bad input with exit status 2 and the
// one line of INTERFACE.md on stderr, `talus: error: FILE:LINE: KEY: what is wrong (expected ...)`, and
// writes nothing to its output folder. One table row per bad input (docs/robustness.md lists them).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "bad_input_rows.hpp"
#include "cli_helpers.hpp"
#include "scratch.hpp"

namespace fs = std::filesystem;
using talus_test::bad_input_rows;
using talus_test::count_lines;
using talus_test::Input;
using talus_test::Row;
using talus_test::slurp;

namespace {

const fs::path& scratch_root() {
  static const fs::path root = [] {
    const fs::path r = talus_test::scratch_path("talus_bad_input");
    fs::remove_all(r);
    fs::create_directories(r);
    return r;
  }();
  return root;
}

// The folder's entries, recursively, as relative paths.
std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out.insert(fs::relative(e.path(), dir).string());
  return out;
}

std::size_t line_of(const std::string& text, const std::string& what) {
  const auto pos = text.find(what);
  if (pos == std::string::npos) return 0;
  std::size_t line = 1;
  for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n';
  return line;
}

// Runs the row and returns what it got wrong (empty when it behaves as the row says).
std::vector<std::string> check(const Row& row) {
  std::vector<std::string> problems;
  const fs::path dir = scratch_root() / row.name;
  fs::create_directories(dir);
  const char* ext = row.command == "run" ? "case.toml" : row.command == "fea" ? "spec.toml" : "lab.toml";
  fs::path input = row.command == "resume" ? dir / "result" : dir / ext;
  switch (row.input) {
    case Input::kText:
      std::ofstream(input, std::ios::binary) << row.content;
      break;
    case Input::kMissing:
      break;
    case Input::kDirectory:
      fs::create_directories(input);
      break;
    case Input::kFolder:
      fs::create_directories(input);
      for (const auto& [name, text] : row.files) std::ofstream(input / name, std::ios::binary) << text;
      break;
    case Input::kPath:
      input = row.content;
      break;
    case Input::kNone:
      break;
  }
  const fs::path out = dir / "out";
  std::string args = row.input == Input::kNone ? row.command : row.command + " '" + input.string() + "'";
  if (row.command == "run") args += " --out '" + out.string() + "' --quiet";
  if (row.command == "fea") args += " --out '" + out.string() + "' --quiet";
  if (row.command == "calibrate") args += " --out '" + out.string() + "' --quiet --no-plot";
  if (row.command == "resume") args += " --quiet";
  if (!row.args.empty()) args += " " + row.args;
  const std::set<std::string> before = listing(input);
  // A bound on the time, so that a row the loader wrongly accepts fails instead of running a whole case.
  const std::string cmd = "timeout 60 " + std::string(TALUS_BIN) + " " + args + " >'" +
                          (dir / "stdout").string() + "' 2>'" + (dir / "stderr").string() + "'";
  const int status = std::system(cmd.c_str());
  const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  const std::string err = slurp(dir / "stderr");
  const std::string out_text = slurp(dir / "stdout");
  if (rc != row.exit_code)
    problems.push_back("exit status " + std::to_string(rc) + ", expected " + std::to_string(row.exit_code) +
                       "; stderr: " + err);
  if (!out_text.empty()) problems.push_back("wrote to stdout: " + out_text);
  if (row.exit_code == 0) {
    if (!err.empty()) problems.push_back("wrote to stderr with --quiet: " + err);
    if (!fs::exists(out / "result.json")) problems.push_back("no result.json in the output folder");
    return problems;
  }
  if (count_lines(err) != 1 || err.back() != '\n')
    problems.push_back("stderr is not exactly one line: '" + err + "'");
  const std::string prefix = "talus: error: ";
  std::string file = !row.file.empty()           ? row.file
                     : row.input == Input::kNone ? std::string{}
                                                 : input.string();
  if (!row.file.empty() && row.input == Input::kFolder) file = (input / row.file).string();
  const std::string& text = row.input == Input::kFolder ? row.files.front().second : row.content;
  const std::size_t line = row.at.empty() ? 0 : line_of(text, row.at);
  if (!row.at.empty() && line == 0) problems.push_back("the row's `at` text is not in its content");
  const std::string location =
      file.empty() ? prefix : prefix + file + (line ? ":" + std::to_string(line) : std::string{}) + ": ";
  if (err.rfind(location, 0) != 0)
    problems.push_back("message does not start with '" + location + "': " + err);
  for (const std::string& e : row.expect) {
    if (err.find(e) == std::string::npos) problems.push_back("message lacks '" + e + "': " + err);
  }
  if (row.command == "resume") {
    if (listing(input) != before) problems.push_back("the folder given to resume was changed");
  } else if (!listing(out).empty()) {
    problems.push_back("files were written to the output folder " + out.string());
  }
  return problems;
}

class BadInput : public ::testing::TestWithParam<Row> {};

TEST_P(BadInput, ExitsTwoWithOneLineAndWritesNothing) {
  const Row& row = GetParam();
  const std::vector<std::string> problems = check(row);
  if (row.known_bug.empty()) {
    for (const std::string& p : problems) ADD_FAILURE() << row.name << ": " << p;
  } else if (problems.empty()) {
    ADD_FAILURE() << row.name << " now passes: remove its known_bug mark (" << row.known_bug << ")";
  } else {
    std::cout << "[ KNOWN BUG ] " << row.name << ": " << row.known_bug << "\n";
    for (const std::string& p : problems) std::cout << "              " << p << "\n";
  }
}

std::vector<Row> all_rows() {
  std::vector<Row> rows = bad_input_rows();
  for (Row& r : talus_test::command_line_rows()) rows.push_back(std::move(r));
  return rows;
}

INSTANTIATE_TEST_SUITE_P(Table, BadInput, ::testing::ValuesIn(all_rows()),
                         [](const ::testing::TestParamInfo<Row>& p) { return p.param.name; });

// The scratch folders stay for a look when something failed.
class RemoveScratchOnSuccess : public ::testing::Environment {
 public:
  void TearDown() override {
    if (!::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(scratch_root());
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new RemoveScratchOnSuccess);

TEST(BadInputTable, RowNamesAreUnique) {
  std::set<std::string> names;
  for (const Row& r : all_rows()) EXPECT_TRUE(names.insert(r.name).second) << r.name;
}

}  // namespace
