#include "cli_checks.hpp"

#include <charconv>
#include <set>

#include "io/toml_reader.hpp"

namespace talus::app {

CLI::Validator integer_at_least(long min) {
  const std::string expected = "(expected an integer >= " + std::to_string(min) + ")";
  return CLI::Validator(
      [min, expected](std::string& text) -> std::string {
        long v = 0;
        const char* end = text.data() + text.size();
        const auto [p, ec] = std::from_chars(text.data(), end, v);
        if (ec != std::errc{} || p != end) return "'" + text + "' is not an integer " + expected;
        if (v < min) return "value " + text + " is out of range " + expected;
        return {};
      },
      "INT>=" + std::to_string(min));
}

std::optional<std::string> unknown_command(const CLI::App& app, int argc, const char* const* argv) {
  std::set<std::string> names;
  std::string list;
  for (const CLI::App* c : app.get_subcommands({})) {
    names.insert(c->get_name());
    list += (list.empty() ? "" : ", ") + c->get_name();
  }
  const std::string expected = " (expected one of " + list + "; see talus --help)";
  if (argc < 2) return "no command given" + expected;
  const std::string word = argv[1];
  if (word.starts_with("-") || names.count(word)) return std::nullopt;
  const std::string near = io::nearest(word, names);
  return "unknown command '" + word + "'" + (near.empty() ? "" : "; did you mean '" + near + "'?") + expected;
}

}  // namespace talus::app
