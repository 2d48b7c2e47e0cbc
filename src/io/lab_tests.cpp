#include "io/lab_tests.hpp"

#include <numbers>

#include "io/toml_reader.hpp"

namespace talus::io {

const char* to_string(LabTestType t) {
  switch (t) {
    case LabTestType::kTriaxial:
      return "triaxial";
    case LabTestType::kBrazilian:
      return "brazilian";
    case LabTestType::kUnconfined:
      break;
  }
  return "unconfined";
}

namespace {

// A specimen between platens: bottom face clamped (a rough platen), the axial force as a uniform traction
// on the top face, and for a triaxial test the confining stress on both sides.
void build_specimen(LabTest& t) {
  FeaSpec& s = t.spec;
  const double w = t.width, h = t.height, th = s.model.elastic.thickness;
  s.body = rectangle(w, h);
  s.support = FeaSupport::kGiven;
  s.loads.push_back({{0.0, 0.5 * h}, {0.0, -t.failure_load}, w});
  s.fixes.push_back({{0.0, -0.5 * h}, true, true, w, true});
  if (t.type == LabTestType::kTriaxial) {
    const double f = t.confining_stress * h * th;
    s.loads.push_back({{-0.5 * w, 0.0}, {f, 0.0}, h});
    s.loads.push_back({{0.5 * w, 0.0}, {-f, 0.0}, h});
  }
  t.deviatoric = t.failure_load / (w * th) - t.confining_stress;
}

void build_disc(LabTest& t, long segments) {
  FeaSpec& s = t.spec;
  const double r = 0.5 * t.diameter;
  s.body = regular_polygon(static_cast<int>(segments), r, {}, 0.5 * std::numbers::pi);
  s.support = FeaSupport::kEquilibrium;  // the two loads balance each other
  s.loads.push_back({{0.0, r}, {0.0, -t.failure_load}, t.loading_width});
  s.loads.push_back({{0.0, -r}, {0.0, t.failure_load}, t.loading_width});
  t.deviatoric = 8.0 * t.failure_load / (std::numbers::pi * t.diameter * s.model.elastic.thickness);
}

}  // namespace

std::vector<LabTest> read_lab_tests(const std::string& path) {
  TomlDocument doc = TomlDocument::load(path);
  TomlView root = doc.root();
  FeaSpec base;
  base.file = path;
  base.model.stress_influence = false;
  TomlView fem = root.table("fem");
  base.model.mesh.target_elements = static_cast<int>(fem.integer("elements", 200, 2, 2000000));
  base.model.elastic.plane = fem.choice("plane", {"strain", "stress"}, "strain") == "stress"
                                 ? fem::Plane::kStress
                                 : fem::Plane::kStrain;
  fem.finish();
  read_breakage(root.table("breakage"), base);
  const bool has_rock = root.has("rock");
  if (has_rock) read_rock(root.table("rock"), base);
  std::vector<LabTest> tests;
  for (TomlView v : root.tables("test")) {
    LabTest t;
    t.spec = base;
    t.name = v.string("name");
    const std::string type = v.choice("type", {"unconfined", "triaxial", "brazilian"});
    t.type = type == "triaxial"    ? LabTestType::kTriaxial
             : type == "brazilian" ? LabTestType::kBrazilian
                                   : LabTestType::kUnconfined;
    t.spec.model.elastic.thickness = v.number("thickness", Dim::kLength, 0.01, Range::positive());
    if (v.has("rock")) {
      read_rock(v.table("rock"), t.spec);
    } else if (!has_rock) {
      v.fail("rock", "no rock parameters", "a [test.rock] table or a top-level [rock] table");
    }
    t.failure_load = v.number("failure_load", Dim::kForce, std::nullopt, Range::positive());
    if (t.type == LabTestType::kBrazilian) {
      t.diameter = v.number("diameter", Dim::kLength, std::nullopt, Range::positive());
      t.loading_width = v.number("loading_width", Dim::kLength, t.diameter / 20, Range::non_negative());
      build_disc(t, v.integer("segments", 48, 8, 4096));
    } else {
      t.width = v.number("width", Dim::kLength, std::nullopt, Range::positive());
      t.height = v.number("height", Dim::kLength, std::nullopt, Range::positive());
      t.confining_stress = t.type == LabTestType::kTriaxial ? v.number("confining_stress", Dim::kPressure,
                                                                       std::nullopt, Range::non_negative())
                                                            : 0.0;
      build_specimen(t);
    }
    // As for an FE-spec body: sizes at the ends of the double range give a degenerate outline.
    if (const PolygonIssue issue = check_convex(t.spec.body); issue != PolygonIssue::kNone)
      v.fail(t.type == LabTestType::kBrazilian ? "diameter" : "width",
             std::string("the specimen outline of this size is degenerate: ") + describe(issue),
             "a size whose outline has a finite, non-zero area in double precision");
    v.finish();
    tests.push_back(std::move(t));
  }
  if (tests.empty()) root.fail("test", "no [[test]] given", "one [[test]] table per lab test");
  root.finish();
  return tests;
}

}  // namespace talus::io
