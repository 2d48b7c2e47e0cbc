#include "io/fea_spec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "io/toml_reader.hpp"

namespace talus::io {

const char* to_string(FeaSupport s) {
  switch (s) {
    case FeaSupport::kEquilibrium:
      return "equilibrium";
    case FeaSupport::kPaper:
      return "paper";
    case FeaSupport::kPaperRoller:
      return "paper-roller";
    case FeaSupport::kGiven:
      break;
  }
  return "given";
}

namespace {

Polygon read_body(TomlView& body, double& thickness) {
  thickness = body.number("thickness", Dim::kLength, 0.01, Range::positive());
  Polygon p;
  if (body.has("polygon")) {
    p = body.points("polygon", Dim::kLength);
    const PolygonIssue issue = check_convex(p);
    if (issue != PolygonIssue::kNone)
      body.fail("polygon", describe(issue), "at least 3 distinct vertices of a convex polygon");
    return make_ccw(p);
  }
  const std::string shape = body.choice("shape", {"disc", "rectangle"});
  const Vec2 c = body.point("center", Dim::kLength, Vec2{});
  const char* size_key = shape == "disc" ? "diameter" : "width";
  if (shape == "disc") {
    const double d = body.number("diameter", Dim::kLength, std::nullopt, Range::positive());
    const long n = body.integer("segments", 48, 8, 4096);
    // A vertex at the top and the bottom, so diametral loads sit on corners of the outline.
    p = regular_polygon(static_cast<int>(n), 0.5 * d, c, 0.5 * std::numbers::pi);
  } else {
    const double w = body.number("width", Dim::kLength, std::nullopt, Range::positive());
    const double h = body.number("height", Dim::kLength, std::nullopt, Range::positive());
    p = rectangle(w, h, c);
  }
  // Sizes near the ends of the double range (1e-160 m, 1e200 m), or tiny against the centre's distance
  // from the origin, give an outline whose area under- or overflows or whose vertices coincide: refused
  // here, at the key, instead of in the mesher.
  if (const PolygonIssue issue = check_convex(p); issue != PolygonIssue::kNone)
    body.fail(size_key, std::string("the outline of this size and centre is degenerate: ") + describe(issue),
              "a size whose outline has a finite, non-zero area in double precision");
  return p;
}

// The most elements a spec may ask for, by count or by size.
constexpr long kMaxElements = 2000000;

void read_fem(TomlView fem, FeaSpec& spec) {
  auto& m = spec.model;
  if (fem.has("element_size")) {
    m.mesh.element_size = fem.number("element_size", Dim::kLength, std::nullopt, Range::positive());
    // Refused here rather than left to the mesher, which would run out of memory on a size meant in
    // other units (1 um for 1 mm). Counted as equilateral triangles of that edge, fewer than the mesher
    // makes (the size bounds its longest edges).
    const double h = m.mesh.element_size;
    const double count = area(spec.body) / (0.25 * std::sqrt(3.0) * h * h);
    if (count > static_cast<double>(kMaxElements)) {
      const double h_min =
          std::sqrt(area(spec.body) / (0.25 * std::sqrt(3.0) * static_cast<double>(kMaxElements)));
      fem.fail(
          "element_size",
          fmt::format("element size {:g} m makes more than {:.3g} elements on this body", h, count),
          fmt::format("an element size of at least {:.3g} m, for {} elements at most", h_min, kMaxElements));
    }
  } else {
    m.mesh.target_elements = static_cast<int>(fem.integer("elements", 200, 2, kMaxElements));
  }
  m.elastic.plane = fem.choice("plane", {"strain", "stress"}, "strain") == "stress" ? fem::Plane::kStress
                                                                                    : fem::Plane::kStrain;
  read_formulation(fem, m);
  const std::string sup = fem.choice("support", {"given", "equilibrium", "paper", "paper-roller"}, "given");
  spec.support = sup == "paper"          ? FeaSupport::kPaper
                 : sup == "paper-roller" ? FeaSupport::kPaperRoller
                 : sup == "equilibrium"  ? FeaSupport::kEquilibrium
                                         : FeaSupport::kGiven;
  fem.finish();
}

double distance_to_outline(const Polygon& p, Vec2 x) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 a = p[i], e = p[(i + 1) % p.size()] - a;
    const double t = std::clamp(dot(x - a, e) / length_squared(e), 0.0, 1.0);
    best = std::min(best, length(a + t * e - x));
  }
  return best;
}

void check_on_outline(TomlView& v, const Polygon& body, Vec2 at) {
  const double size = std::sqrt(area(body));
  if (distance_to_outline(body, at) > 0.02 * size)
    v.fail("at", "point is not on the body's outline", "a point within 2 % of the body size of its boundary");
}

}  // namespace

void read_formulation(TomlView& fem, fem::BodyModelOptions& model) {
  model.edge_smoothing = fem.boolean("edge_smoothing", false);
  const std::string r =
      fem.choice("stress_recovery", {"compatible", "edge_mean", "edge_area_weighted"}, "compatible");
  model.stress_recovery = r == "edge_mean"            ? fem::StressRecovery::kEdgeMean
                          : r == "edge_area_weighted" ? fem::StressRecovery::kEdgeAreaWeighted
                                                      : fem::StressRecovery::kCompatible;
}

void read_rock(TomlView rock, FeaSpec& spec) {
  auto& hb = spec.breakage.rock;
  hb.sigma_c = rock.number("sigma_c", Dim::kPressure, 300e6, Range::positive());
  hb.m_b = rock.number("m_b", Dim::kNone, 25.0, Range::positive());
  hb.s = rock.number("s", Dim::kNone, 1.0, Range::positive());
  hb.a = rock.number("a", Dim::kNone, 0.5, {0.0, 1.0, false, true});
  spec.model.elastic.youngs = rock.number("E", Dim::kPressure, 7e10, Range::positive());
  spec.model.elastic.poisson = rock.number("nu", Dim::kNone, 0.17, Range::half_open(0.0, 0.5));
  rock.finish();
}

void read_breakage(TomlView b, FeaSpec& spec) {
  auto& p = spec.breakage;
  const std::string c = b.choice("criterion", {"rat", "ind", "both"}, "rat");
  p.criterion = c == "ind"    ? breakage::Criterion::kInd
                : c == "both" ? breakage::Criterion::kBoth
                              : breakage::Criterion::kRat;
  // Rat_F = 0 would make the criterion Rat >= Rat_F hold for every particle, plastic or not.
  p.rat_f = b.number("rat_f", Dim::kFraction, 0.4, {0.0, 1.0, false, true});
  p.ind_f = b.number("ind_f", Dim::kNone, 1.0, Range::non_negative());
  p.count_by_area = b.boolean("count_by_area", false);
  p.weight_floor = b.number("weight_floor", Dim::kNone, 0.1, {0.0, 1.0, false, true});
  p.friction_stress = b.choice("friction_sigma3", {"element", "zero"}, "element") == "zero"
                          ? breakage::FrictionStress::kZero
                          : breakage::FrictionStress::kElement;
  b.finish();
}

namespace {

FeaSpec read_spec(TomlDocument doc) {
  TomlView root = doc.root();
  FeaSpec spec;
  spec.file = doc.file();
  double thickness = 0.01;
  TomlView body = root.table("body");
  spec.body = read_body(body, thickness);
  body.finish();
  spec.model.elastic.thickness = thickness;
  spec.model.stress_influence = false;  // one analysis: the direct solve, and any mesh size
  read_rock(root.table("rock"), spec);
  read_fem(root.table("fem"), spec);
  read_breakage(root.table("breakage"), spec);
  for (TomlView z : root.tables("weak_zone")) {
    fem::WeakZone zone;
    zone.polygon = z.points("polygon", Dim::kLength);
    if (check_convex(zone.polygon) != PolygonIssue::kNone)
      z.fail("polygon", describe(check_convex(zone.polygon)), "a convex polygon");
    zone.strength_factor = z.number("strength_factor", Dim::kFraction, std::nullopt, {0.0, 1e6, false, true});
    z.finish();
    spec.model.mesh.zones.push_back(std::move(zone));
  }
  for (TomlView l : root.tables("load")) {
    FeaLoad load;
    load.at = l.point("at", Dim::kLength);
    check_on_outline(l, spec.body, load.at);
    load.force = l.point("force", Dim::kForce);
    load.width = l.number("width", Dim::kLength, 0.0, Range::non_negative());
    l.finish();
    spec.loads.push_back(load);
  }
  for (TomlView s : root.tables("support")) {
    FeaFix fix;
    fix.at = s.point("at", Dim::kLength);
    check_on_outline(s, spec.body, fix.at);
    const std::string f = s.choice("fix", {"xy", "x", "y"}, "xy");
    fix.fix_x = f != "y";
    fix.fix_y = f != "x";
    fix.width = s.number("width", Dim::kLength, 0.0, Range::non_negative());
    fix.rigid = s.boolean("rigid", false);
    s.finish();
    spec.fixes.push_back(fix);
  }
  if (spec.loads.empty()) root.fail("load", "no [[load]] given", "at least one [[load]] table");
  if (spec.support == FeaSupport::kGiven && spec.fixes.empty())
    root.fail("support", "fem.support = \"given\" but no [[support]] given",
              "[[support]] tables, or fem.support = \"equilibrium\" | \"paper\" | \"paper-roller\"");
  if ((spec.support == FeaSupport::kPaper || spec.support == FeaSupport::kPaperRoller) &&
      spec.loads.size() < 2)
    root.fail(
        "load",
        fmt::format("fem.support = \"{}\" needs at least two loads (contacts)", to_string(spec.support)),
        "two or more [[load]]");
  root.finish();
  return spec;
}

}  // namespace

FeaSpec read_fea_spec(const std::string& path) {
  return read_spec(TomlDocument::load(path));
}

FeaSpec read_fea_spec_text(const std::string& text, const std::string& name) {
  return read_spec(TomlDocument::parse(text, name));
}

}  // namespace talus::io
