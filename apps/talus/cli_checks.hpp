#pragma once
// Command-line checks shared by the commands, with messages in INTERFACE.md's form: a count option's range
// said plainly, and an unknown command answered with the nearest one.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace talus::app {

// An integer option of at least `min` (threads, jobs): "value 0 is out of range (expected an integer >=
// 1)", "'two' is not an integer (expected an integer >= 1)".
CLI::Validator integer_at_least(long min);

// For `talus WORD ...` where WORD is not one of the app's commands (or no command is given), the message
// to print: "unknown command 'runn'; did you mean 'run'? (expected one of ...)". Empty when the command is
// known or the first argument is an option (--help, --version).
std::optional<std::string> unknown_command(const CLI::App& app, int argc, const char* const* argv);

}  // namespace talus::app
