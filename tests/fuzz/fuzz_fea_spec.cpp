// libFuzzer target: the FE-spec loader (read_fea_spec_text) on arbitrary bytes. Bad input must end as a
// talus::InputError (exit 2 and one line in `talus fea`); a crash, a sanitizer report or any other
// exception is a bug. An accepted spec must hold what the FE model relies on: a counter-clockwise convex
// body, convex weak zones, and at least one load.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/error.hpp"
#include "geometry/polygon.hpp"
#include "io/fea_spec.hpp"

namespace {

void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "accepted FE spec breaks an invariant: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  talus::io::FeaSpec spec;
  try {
    spec = talus::io::read_fea_spec_text(text, "fuzz.toml");
  } catch (const talus::InputError&) {
    return 0;  // the expected outcome for bad input
  }
  require(talus::check_convex(spec.body) == talus::PolygonIssue::kNone, "body is a convex polygon");
  require(talus::is_ccw(spec.body), "body is counter-clockwise");
  for (const auto& z : spec.model.mesh.zones)
    require(talus::check_convex(z.polygon) == talus::PolygonIssue::kNone, "weak zones are convex");
  require(!spec.loads.empty(), "at least one load");
  require(spec.model.mesh.element_size > 0.0 || spec.model.mesh.target_elements >= 2, "a mesh size");
  return 0;
}
