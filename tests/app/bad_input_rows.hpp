#pragma once
// The bad-input table of test_cli_bad_input.cpp: one row per kind of bad input, each with the message
// INTERFACE.md's one-line error must carry (docs/robustness.md lists them).
#include <string>
#include <utility>
#include <vector>

namespace talus_test {

enum class Input {
  kText,       // a file holding `content`
  kMissing,    // a path that does not exist
  kDirectory,  // an empty folder where a file is expected
  kFolder,     // resume: a folder holding `files`
  kPath,       // the path in `content` as it is (a device)
  kNone,       // no input: the command line is `command` and `args` alone
};

struct Row {
  std::string name;     // gtest name: letters, digits, underscores
  std::string command;  // run | fea | calibrate | resume
  Input input = Input::kText;
  std::string content;                                     // the file (kText)
  std::vector<std::pair<std::string, std::string>> files;  // name and content of each file (kFolder)
  // Text whose (first) line the message must name as FILE:LINE; empty when no line applies.
  std::string at;
  std::vector<std::string> expect;  // substrings of the message: the key and what was expected
  int exit_code = 2;
  std::string args;  // extra arguments (--set overrides)
  // The FILE the message must start with when it is not the input path; a path relative to the input
  // folder (kFolder), "--set" or an option's name. With kNone and no `file` the message names no file.
  std::string file;
  // Set while the current code gets this row wrong and the fix lies outside the loaders: the row still
  // runs, and its problems are printed as a KNOWN BUG instead of failing; it fails once the row passes,
  // so the mark is removed with the fix.
  std::string known_bug;
};

std::vector<Row> bad_input_rows();
// The rows of the command line itself: commands, option values and --set (bad_input_rows_cli.cpp).
std::vector<Row> command_line_rows();

}  // namespace talus_test
