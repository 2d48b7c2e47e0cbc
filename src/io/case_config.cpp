#include "io/case_config.hpp"

#include <algorithm>
#include <cmath>

#include "io/fea_spec.hpp"

namespace talus::io {
namespace {

void read_sample(TomlView t, dem::GenerationParams& g, double& thickness) {
  g.n_particles = static_cast<int>(t.integer("n_particles", 500, 1, 1000000));
  g.seed = static_cast<std::uint64_t>(t.integer("seed", 1, 0));
  g.d_min = t.number("d_min", Dim::kLength, 0.002, Range::positive());
  g.d_max = t.number("d_max", Dim::kLength, 0.004, Range::positive());
  if (g.d_min > g.d_max) t.fail("d_min", "d_min is larger than d_max", "d_min <= d_max");
  g.vertices_min = static_cast<int>(t.integer("vertices_min", 5, 3, 16));
  g.vertices_max = static_cast<int>(t.integer("vertices_max", 8, 3, 16));
  if (g.vertices_min > g.vertices_max) {
    t.fail("vertices_min", "vertices_min is larger than vertices_max", "vertices_min <= vertices_max");
  }
  g.aspect_min = t.number("aspect_min", Dim::kNone, 0.6, {0.0, 1.0, false, true});
  g.aspect_max = t.number("aspect_max", Dim::kNone, 1.0, {0.0, 1.0, false, true});
  if (g.aspect_min > g.aspect_max)
    t.fail("aspect_min", "aspect_min is larger than aspect_max", "aspect_min <= aspect_max");
  thickness = t.number("thickness", Dim::kLength, 0.01, Range::positive());
  const std::string dist = t.choice("distribution", {"uniform", "log_uniform", "gradation"}, "uniform");
  g.distribution = dist == "uniform"       ? dem::SizeDistribution::kUniform
                   : dist == "log_uniform" ? dem::SizeDistribution::kLogUniform
                                           : dem::SizeDistribution::kGradation;
  if (g.distribution == dem::SizeDistribution::kGradation) {
    const std::vector<Vec2> pts = t.points("gradation", Dim::kLength, Dim::kNone);
    if (pts.size() < 2)
      t.fail("gradation", "needs at least two [size_m, percent_passing] points", "[[size_m, percent], ...]");
    for (std::size_t k = 0; k < pts.size(); ++k) {
      if (pts[k].x <= 0.0 || pts[k].y < 0.0 || pts[k].y > 100.0 ||
          (k && (pts[k].x <= pts[k - 1].x || pts[k].y < pts[k - 1].y))) {
        t.fail("gradation", "point " + std::to_string(k + 1) + " is invalid",
               "sizes > 0 ascending, percent passing in [0, 100] non-decreasing");
      }
      g.gradation.push_back({pts[k].x, pts[k].y});
    }
    g.d_min = g.gradation.front().size;
    g.d_max = g.gradation.back().size;
  }
  g.spacing = t.number("spacing", Dim::kNone, 1.1, {1.0, 10.0, false, true});
  g.box_aspect = t.number("box_aspect", Dim::kNone, 1.0, {0.05, 20.0, true, true});
  t.finish();
}

void read_material(TomlView t, dem::DemParams& d) {
  d.density = t.number("density", Dim::kDensity, 2500.0, Range::positive());
  d.contact.kn = t.number("kn", Dim::kStiffness, 2e7, Range::positive());
  d.contact.ks = t.number("ks", Dim::kStiffness, 2e7, Range::non_negative());
  d.contact.friction = t.number("friction", Dim::kNone, 0.5, Range::non_negative());
  const std::string law = t.choice("normal_law", {"depth", "area"}, "depth");
  d.contact.normal_law = law == "depth" ? dem::NormalLaw::kDepth : dem::NormalLaw::kArea;
  d.contact.area_ref_length = t.number("area_ref_length", Dim::kLength, 0.0, Range::non_negative());
  d.contact.viscous_damping = t.number("viscous_damping", Dim::kNone, 0.0, Range::closed(0.0, 1.0));
  d.local_damping = t.number("local_damping", Dim::kNone, 0.7, Range::half_open(0.0, 1.0));
  d.damping_frame = t.choice("local_damping_frame", {"affine", "rest"}, "affine") == "affine"
                        ? dem::DampingFrame::kBoundaryField
                        : dem::DampingFrame::kRest;
  t.finish();
}

void read_dem(TomlView t, dem::DemParams& d, protocols::TestKind kind) {
  d.dt_safety = t.number("dt_safety", Dim::kNone, 0.1, {0.0, 1.0, false, true});
  d.target_dt = t.number("target_dt", Dim::kTime, 0.0, Range::non_negative());
  // A deposition settles under gravity; the laboratory tests are weightless as in the reference.
  const Vec2 g0 = kind == protocols::TestKind::kDeposition ? Vec2{0.0, -9.81} : Vec2{0.0, 0.0};
  d.gravity = t.point("gravity", Dim::kAcceleration, g0);
  t.finish();
}

// The biaxial test's own keys (docs/method.md).
void read_biaxial(TomlView& t, protocols::TestParams& p) {
  using protocols::Boundary;
  const std::string boundary = t.choice("boundary", {"particles", "walls", "membrane"}, "particles");
  p.boundary = boundary == "particles" ? Boundary::kParticles
               : boundary == "walls"   ? Boundary::kWalls
                                       : Boundary::kMembrane;
  if (t.has("strain_rate") && t.has("inertial_number"))
    t.fail("inertial_number", "both strain_rate and inertial_number are given", "one of the two");
  // Only the one that sets the shear rate is read (and so echoed into config.resolved.toml): with both
  // there, `talus resume` would refuse the resolved file of a run given strain_rate.
  if (t.has("strain_rate")) {
    p.strain_rate = t.number("strain_rate", Dim::kStrainRate, {}, Range::positive());
  } else {
    p.strain_rate = 0.0;
    p.inertial_number = t.number("inertial_number", Dim::kNone, 7.5e-4, {0.0, 1.0, false, true});
  }
  p.compaction_stress = t.number("compaction_stress", Dim::kPressure, 0.0, Range::non_negative());
  p.compaction_rate = t.number("compaction_rate", Dim::kStrainRate, 5.0, Range::positive());
  p.servo_gain = t.number("servo_gain", Dim::kNone, 0.3, {0.0, 1.0, false, true});
  p.servo_integral = t.number("servo_integral", Dim::kNone, 0.1, Range::closed(0.0, 1.0));
  p.servo_max_rate = t.number("servo_max_rate", Dim::kStrainRate, 0.0, Range::non_negative());
  // Walls carry exactly the traction they apply, so their servo holds their own stress; a ring (or a
  // membrane) is held to the sample's internal stress as in the reference.
  const std::string auto_servo = p.boundary == Boundary::kWalls ? "boundary" : "internal";
  p.servo_stress = t.choice("servo_stress", {"internal", "boundary"}, auto_servo) == "internal"
                       ? protocols::ServoStress::kInternal
                       : protocols::ServoStress::kBoundary;
  p.ring_tether = t.number("ring_tether", Dim::kNone, 20.0, Range::positive());
  p.servo_tolerance = t.number("servo_tolerance", Dim::kFraction, 0.01, {0.0, 0.5, false, true});
  p.max_unbalanced = t.number("max_unbalanced", Dim::kNone, 0.01, {0.0, 1.0, false, true});
  p.hold_steps = t.integer("hold_steps", 500, 1);
  p.stage_max_steps = t.integer("stage_max_steps", 200000, 1);
  p.wall_friction = t.number("wall_friction", Dim::kNone, 0.0, {-1.0, 10.0, true, true});
  if (p.boundary == Boundary::kMembrane)
    p.membrane_stiffness = t.number("membrane_stiffness", Dim::kNone, 0.01, Range::non_negative());
}

void read_test(TomlView t, protocols::TestParams& p) {
  const std::string kind = t.choice("kind", {"deposition", "compression", "biaxial"}, "deposition");
  p.kind = kind == "deposition"    ? protocols::TestKind::kDeposition
           : kind == "compression" ? protocols::TestKind::kCompression
                                   : protocols::TestKind::kBiaxial;
  const bool biaxial = p.kind == protocols::TestKind::kBiaxial;
  p.max_steps = t.integer("max_steps", biaxial ? 20000000 : 200000, 1);
  p.min_steps = t.integer("min_steps", 1000, 0);
  p.settle_ratio = t.number("settle_ratio", Dim::kNone, 1e-6, {0.0, 1.0, false, false});
  p.axial_strain_max =
      t.number("axial_strain_max", Dim::kFraction, biaxial ? 0.2 : 0.05, {0.0, 0.9, false, true});
  p.confining_pressure = t.number("confining_pressure", Dim::kPressure, biaxial ? 1e6 : 0.0,
                                  biaxial ? Range::positive() : Range::non_negative());
  p.compaction_friction = t.number("compaction_friction", Dim::kNone, -1.0, {-1.0, 10.0, true, true});
  if (biaxial) {
    read_biaxial(t, p);
  } else {
    p.strain_rate = t.number("strain_rate", Dim::kStrainRate, 0.05, Range::positive());
  }
  t.finish();
}

// [rock], [fem] and [breakage]: the per-particle FE model and the breakage criterion. The rock and the
// criterion tables are the ones of the FE spec (shared readers); [fem] and the DEM-only breakage keys
// are read here.
void read_breakage_tables(TomlView& root, coupling::BreakageConfig& b, double thickness) {
  FeaSpec rock;
  read_rock(root.table("rock"), rock);
  TomlView fem = root.table("fem");
  b.model.mesh.target_elements = static_cast<int>(fem.integer("elements_per_particle", 200, 8, 100000));
  b.model.elastic = rock.model.elastic;
  b.model.elastic.thickness = thickness;
  b.model.elastic.plane = fem.choice("plane", {"strain", "stress"}, "strain") == "stress"
                              ? fem::Plane::kStress
                              : fem::Plane::kStrain;
  read_formulation(fem, b.model);
  const std::string support = fem.choice("support", {"paper", "paper-roller", "equilibrium"}, "paper");
  fem.finish();
  b.model.stress_influence = true;  // every particle is checked every step: cache its influence data
  TomlView t = root.table("breakage");
  b.enabled = t.boolean("enabled", false);
  b.check_every = t.integer("check_every", 1, 1);
  b.min_fragment_size = t.number("min_fragment_size", Dim::kLength, 0.0005, Range::positive());
  b.max_vertices = static_cast<int>(t.integer("max_vertices", 24, 4, 64));
  b.min_contacts = static_cast<int>(t.integer("min_contacts", 2, 2, 100));
  b.fragment_settle_steps =
      t.integer_or_auto("fragment_settle_steps", 0).value_or(coupling::kSettleOneContactPeriod);
  const std::vector<std::string> names = {"compaction", "relaxation", "confining", "shear"};
  const std::vector<std::string> stages =
      t.choices("stages", {"compaction", "relaxation", "confining", "shear"}, {"confining", "shear"});
  for (std::size_t k = 0; k < names.size(); ++k)
    b.stages[k] = std::find(stages.begin(), stages.end(), names[k]) != stages.end();
  read_breakage(t, rock);
  b.params = rock.breakage;
  b.params.support = support == "paper"          ? breakage::Support::kPaper
                     : support == "paper-roller" ? breakage::Support::kPaperRoller
                                                 : breakage::Support::kEquilibrium;
}

// A biaxial sample bounded by a ring of its own particles needs enough particles inside the ring. After
// compaction the sample is a box of n particles of about one mean size d squared each, at a porosity of
// about 0.15; the ring takes the particles within 0.3 of their size of a wall, about 3.6 sqrt(n f) of them
// with f = (1 + a)^2 / (4 a) for a box of height / width a (measured: 26 of 60, 50 of 200, 92 of 500
// particles for a = 1). Refused when the ring would take half the sample or more: n < 52 f.
void check_ring_sample(TomlView sample, const dem::GenerationParams& g, const protocols::TestParams& t) {
  if (t.kind != protocols::TestKind::kBiaxial || t.boundary != protocols::Boundary::kParticles) return;
  const double a = g.box_aspect;
  const double f = (1.0 + a) * (1.0 + a) / (4.0 * a);
  const int n_min = static_cast<int>(std::ceil(52.0 * f));
  if (g.n_particles >= n_min) return;
  const double ring = std::min(3.6 * std::sqrt(g.n_particles * f), static_cast<double>(g.n_particles));
  sample.fail("n_particles",
              "too few particles for a biaxial test bounded by a ring of particles (about " +
                  std::to_string(static_cast<int>(ring)) + " of " + std::to_string(g.n_particles) +
                  " would be boundary members)",
              "at least " + std::to_string(n_min) + ", or test.boundary = \"walls\"");
}

LoadedCase load(TomlDocument doc, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) doc.set_override(o);
  LoadedCase out;
  protocols::Case& c = out.value;
  TomlView root = doc.root();
  c.name = root.string("name", "case");
  read_sample(root.table("sample"), c.sample, c.dem.thickness);
  read_material(root.table("material"), c.dem);
  read_test(root.table("test"), c.test);
  check_ring_sample(root.table("sample"), c.sample, c.test);
  read_dem(root.table("dem"), c.dem, c.test.kind);
  read_breakage_tables(root, c.breakage, c.dem.thickness);
  TomlView output = root.table("output");
  c.output.every = output.integer("every", 1000, 1);
  c.output.every_strain = output.number("every_strain", Dim::kFraction, 0.001, Range::positive());
  c.output.vtk_every = output.integer("vtk_every", 0, 0);
  c.output.checkpoint_every = output.integer("checkpoint_every", protocols::kDefaultCheckpointEvery, 0);
  output.finish();
  TomlView run = root.table("run");
  c.threads = static_cast<int>(run.integer("threads", 1, 1, 1024));
  run.finish();
  root.finish();
  out.resolved_toml = doc.resolved_toml();
  return out;
}

}  // namespace

LoadedCase load_case(const std::string& path, const std::vector<std::string>& overrides) {
  return load(TomlDocument::load(path), overrides);
}

LoadedCase load_case_text(const std::string& text, const std::string& name,
                          const std::vector<std::string>& overrides) {
  return load(TomlDocument::parse(text, name), overrides);
}

}  // namespace talus::io
