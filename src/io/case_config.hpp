#pragma once
// Case config files (INTERFACE.md "Case config keys") -> protocols::Case, validated.
#include <string>
#include <vector>

#include "io/toml_reader.hpp"
#include "protocols/case.hpp"

namespace talus::io {

struct LoadedCase {
  protocols::Case value;
  std::string resolved_toml;  // the effective configuration, SI, defaults included
};

// Reads a case file, applies `--set KEY=VALUE` overrides, validates every key and value.
LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides);
// Same, from text (for tests).
LoadedCase load_case_text(const std::string& text, const std::string& name,
                          const std::vector<std::string>& overrides);

}  // namespace talus::io
