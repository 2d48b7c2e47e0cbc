#pragma once
// The FE spec of `talus fea` (INTERFACE.md "FE spec"): one body, its rock, mesh, loads, supports, weak
// zones and breakage settings, validated and in SI.
#include <string>
#include <vector>

#include "breakage/params.hpp"
#include "fem/options.hpp"
#include "geometry/polygon.hpp"

namespace talus::io {

enum class FeaSupport { kGiven, kEquilibrium, kPaper, kPaperRoller };
const char* to_string(FeaSupport s);

struct FeaLoad {
  Vec2 at;             // m; projected onto the boundary
  Vec2 force;          // N
  double width = 0.0;  // m of boundary over which the force is spread as a uniform traction (0: point)
};

struct FeaFix {
  Vec2 at;
  bool fix_x = true;
  bool fix_y = true;
  double width = 0.0;  // m; the support holds the mean displacement over this length (0: a point)
  bool rigid = false;  // hold every boundary node within the width instead (a clamped face)
};

struct FeaSpec {
  std::string file;
  Polygon body;                       // counter-clockwise, m
  fem::BodyModelOptions model;        // mesh (target count or size, weak zones) and elasticity
  breakage::BreakageParams breakage;  // rock strength, criterion, thresholds
  FeaSupport support = FeaSupport::kGiven;
  std::vector<FeaLoad> loads;
  std::vector<FeaFix> fixes;
};

// Reads and validates a spec file; throws talus::InputError (FILE:LINE: KEY: ...) on any problem.
FeaSpec read_fea_spec(const std::string& path);
// Same, from text (tests and the fuzz target); `name` stands for the file in messages.
FeaSpec read_fea_spec_text(const std::string& text, const std::string& name);

class TomlView;
// The [rock], [fem] and [breakage] tables, shared with the lab-test file.
void read_rock(TomlView rock, FeaSpec& spec);
void read_breakage(TomlView b, FeaSpec& spec);
// The element formulation keys of [fem], shared with the case file: `edge_smoothing` (ES-FEM stiffness)
// and `stress_recovery` ("compatible" | "edge_mean" | "edge_area_weighted"), docs/fem.md.
void read_formulation(TomlView& fem, fem::BodyModelOptions& model);

}  // namespace talus::io
