// libFuzzer target: the case-config loader (load_case_text) on arbitrary bytes. Bad input must end as a
// talus::InputError, which the program turns into exit 2 and one line; a crash, a sanitizer report or any
// other exception is a bug. Leading lines "#set KEY=VALUE" (TOML comments, so the seeds stay valid
// configs) are also applied as --set overrides.
// An accepted config must also read back from its own config.resolved.toml text to the same settings,
// since `talus resume` continues a run from that file.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.hpp"
#include "io/case_config.hpp"

namespace {

std::vector<std::string> overrides_of(std::string_view text) {
  std::vector<std::string> out;
  constexpr std::string_view kTag = "#set ";
  while (text.substr(0, kTag.size()) == kTag) {
    const auto eol = text.find('\n');
    out.emplace_back(text.substr(kTag.size(), eol == std::string_view::npos ? eol : eol - kTag.size()));
    text = eol == std::string_view::npos ? std::string_view{} : text.substr(eol + 1);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string resolved;
  try {
    resolved = talus::io::load_case_text(text, "fuzz.toml", overrides_of(text)).resolved_toml;
  } catch (const talus::InputError&) {
    return 0;  // the expected outcome for bad input
  }
  try {
    const std::string again = talus::io::load_case_text(resolved, "config.resolved.toml", {}).resolved_toml;
    if (again != resolved) {
      std::fprintf(stderr, "config.resolved.toml does not read back to itself:\n%s\n----\n%s\n",
                   resolved.c_str(), again.c_str());
      std::abort();
    }
  } catch (const talus::InputError& e) {
    std::fprintf(stderr, "config.resolved.toml of an accepted config is refused: %s\n%s\n", e.what(),
                 resolved.c_str());
    std::abort();
  }
  return 0;
}
