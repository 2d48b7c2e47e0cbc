#include "protocols/biaxial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/rothenburg.hpp"
#include "geometry/hull.hpp"
#include "protocols/box.hpp"
#include "protocols/membrane_boundary.hpp"
#include "protocols/stepper.hpp"

namespace talus::protocols {

std::vector<std::uint32_t> select_ring(const dem::World& w, double gap_fraction) {
  const dem::Particles& p = w.particles();
  std::vector<std::uint32_t> ring;
  for (std::uint32_t i = 0; i < p.size_n(); ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const dem::Wall& wall : w.walls()) {
      for (const Vec2 v : p.world(i)) nearest = std::min(nearest, dot(wall.normal, v - wall.point));
    }
    if (nearest <= gap_fraction * p.size[i]) ring.push_back(i);
  }
  // A particle whose centroid lies outside the hull of the members' centroids (a loose corner) is on the
  // boundary too: with it left free, the ring would start with a particle outside the specimen.
  for (bool grown = true; grown && ring.size() >= 3;) {
    Polygon centroids;
    for (const std::uint32_t i : ring) centroids.push_back(p.position[i]);
    const Polygon hull = convex_hull(centroids);
    grown = false;
    for (std::uint32_t i = 0; i < p.size_n(); ++i) {
      if (!std::binary_search(ring.begin(), ring.end(), i) && !contains(hull, p.position[i])) {
        ring.insert(std::lower_bound(ring.begin(), ring.end(), i), i);
        grown = true;
      }
    }
  }
  return ring;
}

dem::Motion ring_motion(const dem::World& w, std::uint32_t i, double gap_fraction) {
  const dem::Particles& p = w.particles();
  double gap[4];
  for (int k = 0; k < 4; ++k) {
    const dem::Wall& wall = w.walls()[static_cast<std::size_t>(k)];
    gap[k] = std::numeric_limits<double>::infinity();
    for (const Vec2 v : p.world(i)) gap[k] = std::min(gap[k], dot(wall.normal, v - wall.point));
  }
  // Next to a wall within the ring's gap, or (a member taken in for the hull's sake) nearest to it.
  const double nearest = *std::min_element(gap, gap + 4);
  bool near[4];
  for (int k = 0; k < 4; ++k) near[k] = gap[k] <= gap_fraction * p.size[i] || gap[k] == nearest;
  const bool side = near[kLeft] || near[kRight];
  const bool end = near[kBottom] || near[kTop];
  return side && !end ? dem::Motion::kKinematicX : dem::Motion::kKinematic;
}

void switch_to_ring(dem::World& w, std::span<const std::uint32_t> ring, double tether) {
  const analysis::SampleOutline box = analysis::sample_outline(w);
  std::vector<dem::Motion> motion;
  for (const std::uint32_t i : ring) motion.push_back(ring_motion(w, i, kRingGapFraction));
  dem::Particles& p = w.particles();
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const std::uint32_t i = ring[k];
    p.motion[i] = motion[k];
    p.velocity[i] = {};
    p.omega[i] = 0.0;
    p.anchor[i] = p.position[i];
  }
  w.boundary_field() = {box.centre, 0.0, 0.0, tether};
  w.walls().clear();
}

std::optional<std::string> find_escape(const dem::World& w) {
  const analysis::SampleOutline o = analysis::sample_outline(w);
  const dem::Particles& p = w.particles();
  const Vec2 lo = o.centre - 0.5 * Vec2{o.width, o.height};
  const Vec2 hi = o.centre + 0.5 * Vec2{o.width, o.height};
  for (std::uint32_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] != dem::Motion::kFree) continue;
    const Vec2 x = p.position[i];
    const bool inside =
        o.ring || o.membrane ? contains(o.hull, x) : x.x >= lo.x && x.x <= hi.x && x.y >= lo.y && x.y <= hi.y;
    if (!inside) {
      return "particle " + std::to_string(p.id[i]) + " left the specimen (its centroid at (" +
             std::to_string(x.x) + ", " + std::to_string(x.y) + ") m is outside the boundary)";
    }
  }
  return std::nullopt;
}

BoundaryLoad boundary_load(const dem::World& w, const analysis::SampleOutline& o) {
  BoundaryLoad r;
  if (!(o.area > 0.0)) return r;
  if (o.membrane) return membrane_boundary_load(w, o);
  const double kn = w.params().contact.kn;
  const double th = w.params().thickness;
  if (!o.ring) {
    const auto& walls = w.walls();
    r.sxx = 0.5 * (dem::wall_stress(walls[kLeft], th) + dem::wall_stress(walls[kRight], th));
    r.syy = 0.5 * (dem::wall_stress(walls[kBottom], th) + dem::wall_stress(walls[kTop], th));
    r.kxx = kn * (walls[kLeft].n_contacts + walls[kRight].n_contacts) * 0.25 * o.width / (o.height * th);
    r.kyy = kn * (walls[kBottom].n_contacts + walls[kTop].n_contacts) * 0.25 * o.height / (o.width * th);
    return r;
  }
  const analysis::Stress2 s = analysis::boundary_stress(w, o);
  r.sxx = s.xx;
  r.syy = s.yy;
  const dem::Particles& p = w.particles();
  double sxx = 0.0, syy = 0.0;
  for (const dem::Contact& c : w.contacts()) {
    const bool ki = dem::is_boundary(p.motion[c.i]);
    const bool kj = dem::is_boundary(p.motion[c.j]);
    if (ki == kj) continue;  // inner-inner (ring-ring contacts are not computed)
    const Vec2 rr = p.position[ki ? c.i : c.j] - o.centre;
    const Vec2 n = c.geom.normal;
    sxx += n.x * n.x * rr.x * rr.x;
    syy += n.y * n.y * rr.y * rr.y;
  }
  const double scale = kn / (o.area * th);
  r.kxx = scale * sxx;
  r.kyy = scale * syy;
  return r;
}

double servo_strain_rate(double measured, double target, double k, double gain, double dt, double max_rate) {
  const double gap = target - measured;  // > 0: the boundary must close in
  const double rate = k > 0.0 ? -gain * gap / (k * dt) : (gap > 0.0 ? -max_rate : max_rate);
  return std::clamp(rate, -max_rate, max_rate);
}

double Servo::rate(double measured, double target, double k, double gain, double integral, double dt,
                   double max_rate) {
  const double p = servo_strain_rate(measured, target, k, gain, dt, max_rate);
  learned_rate = std::clamp(learned_rate + integral * p, -max_rate, max_rate);
  return std::clamp(p + learned_rate, -max_rate, max_rate);
}

namespace {

// The stages, in order; ProtocolState::stage holds one of them.
enum Stage : int { kCompaction = 0, kRelaxation, kConfining, kShear };

// What the stages share.
struct Run {
  const Case& c;
  dem::World& w;
  Observer& obs;
  ProtocolState& st;
  Stepper stepper;
};

// Every this many steps of the confining and shear stages the protocol checks that no particle left the
// specimen (a fraction of the steps a particle needs to cross a gap of its own size).
constexpr std::int64_t kEscapeCheckEvery = 50;

// Fails the run if a particle has left the specimen (checked every kEscapeCheckEvery steps).
void check_escape(Run& r) {
  if (r.w.step_count() % kEscapeCheckEvery != 0) return;
  if (auto escape = find_escape(r.w))
    r.stepper.fail("step " + std::to_string(r.w.step_count()) + ": " + *escape,
                   FailureCause::kParticleLeftSpecimen);
}

// Steps once, reports, and says whether the run may go on.
bool advance(Run& r, const StepInfo& info) {
  r.stepper.step(r.w, r.obs, r.st.axial_strain);
  if (r.w.walls().size() >= 4) update_box_lengths(r.w.walls());
  if (r.st.stage >= kConfining) check_escape(r);
  return r.stepper.report(r.w, r.obs, info);
}

// 1. Compaction: the four walls close in, then servo to the compaction stress (frictionless if asked, to
// give a dense sample); breakage is checked if breakage.stages lists the stage.
bool compaction(Run& r) {
  const TestParams& t = r.c.test;
  Compaction k;
  k.target_stress = t.compaction_stress > 0.0 ? t.compaction_stress : t.confining_pressure;
  k.wall_speed = 0.5 * t.compaction_rate * box_width(r.w.walls());
  k.servo_max_speed = 0.5 * k.wall_speed;
  k.tolerance = t.servo_tolerance;
  k.max_unbalanced = t.max_unbalanced;
  k.max_steps = t.stage_max_steps;
  if (!r.st.compaction.started) {
    if (t.compaction_friction >= 0.0) r.w.set_friction(t.compaction_friction);
    r.w.set_wall_friction(t.wall_friction);
  }
  return compact_box(
      r.w, k, r.st.compaction, [&]() { return r.stepper.report(r.w, r.obs, {"compaction"}); },
      [&]() { r.stepper.step(r.w, r.obs, 0.0); });
}

// 2. Relaxation: the walls stop and the particles settle until the assembly is in equilibrium.
bool relaxation(Run& r) {
  if (r.st.stage_steps == 0) {
    for (dem::Wall& wall : r.w.walls()) {
      wall.control = dem::WallControl::kVelocity;
      wall.velocity = 0.0;
    }
    r.st.relaxation_converged = false;
  }
  while (r.st.stage_steps < r.c.test.stage_max_steps) {
    if (r.st.stage_steps >= 100 && r.w.stats().unbalanced_force_ratio <= r.c.test.max_unbalanced) {
      r.st.relaxation_converged = true;
      break;
    }
    if (!advance(r, {"relaxation"})) return false;
  }
  return true;
}

// Sets the boundary for the next step from the stresses of the last one. Laterally the servo holds the
// confining pressure; axially it does too (confining) or the boundary shortens at `axial_rate` (shear,
// engineering rate: the boundary's true rate grows as the sample shortens). The servo reads the stress
// TestParams::servo_stress names, on the boundary's immediate stiffness either way (the internal stress
// follows the boundary's through the same contacts). Returns the lateral and axial stresses of both
// measures (Pa, compression positive).
// The world's boundary field is the boundary's affine deformation rate for a walled sample too: local
// damping measures the particles' velocities against it (dem::DampingFrame).
struct StressReading {
  Vec2 internal;
  Vec2 boundary;
};
StressReading control_boundary(Run& r, double axial_rate) {
  const TestParams& t = r.c.test;
  const double sc = t.confining_pressure;
  const double dt = r.w.dt();
  const analysis::SampleOutline o = analysis::sample_outline(r.w);
  const BoundaryLoad load = boundary_load(r.w, o);
  const analysis::Stress2 in = analysis::sample_stress(r.w, o).stress;
  const StressReading reading{{in.xx, in.yy}, {load.sxx, load.syy}};
  const Vec2 sigma = t.servo_stress == ServoStress::kInternal ? reading.internal : reading.boundary;
  Servo sx{r.st.learned_x};
  Servo sy{r.st.learned_y};
  // The membrane carries the confining pressure itself: no lateral servo.
  const double exx =
      o.membrane ? 0.0 : sx.rate(sigma.x, sc, load.kxx, t.servo_gain, t.servo_integral, dt, r.st.max_rate);
  const double eyy = axial_rate > 0.0
                         ? -axial_rate * r.st.h0 / o.height
                         : sy.rate(sigma.y, sc, load.kyy, t.servo_gain, t.servo_integral, dt, r.st.max_rate);
  r.st.learned_x = sx.learned_rate;
  r.st.learned_y = sy.learned_rate;
  // The boundary's affine deformation rate, which local damping measures velocities against; a membrane
  // sample's lateral rate is left at zero (its sides move with the particles, not at an imposed rate).
  dem::AffineField& f = r.w.boundary_field();
  f.exx = exx;
  f.eyy = eyy;
  if (!o.ring) f.center = o.centre;
  if (o.membrane) {
    drive_platens(r.w, eyy, o.height);
  } else if (!o.ring) {
    // Each wall of a pair moves by half the change of the box size (positive speeds move inwards).
    auto& walls = r.w.walls();
    for (dem::Wall& wall : walls) wall.control = dem::WallControl::kVelocity;
    walls[kLeft].velocity = walls[kRight].velocity = -0.5 * exx * o.width;
    walls[kBottom].velocity = walls[kTop].velocity = -0.5 * eyy * o.height;
  }
  return reading;
}

// The axial strain rate of the shear stage: explicit, or that of the target effective inertial number
// at the confining pressure, I = rate x analysis::inertial_time (the masses the DEM integrates, so mass
// scaling slows the shear rather than making it less quasi-static).
double shear_rate(const Case& c, const dem::World& w) {
  const TestParams& t = c.test;
  if (t.strain_rate > 0.0) return t.strain_rate;
  return t.inertial_number / analysis::inertial_time(w.particles(), c.dem.thickness, t.confining_pressure);
}

// 3. Isotropic confining: the boundary becomes the ring (or stays the walls) and the servo brings both
// stresses, internal and boundary, to the confining pressure and holds them there, within the tolerance
// and in equilibrium, for hold_steps steps.
bool confining(Run& r) {
  const TestParams& t = r.c.test;
  if (r.st.stage_steps == 0) {
    if (t.boundary == Boundary::kParticles) {
      switch_to_ring(r.w, select_ring(r.w), t.ring_tether * t.confining_pressure * r.c.dem.thickness);
    }
    if (t.boundary == Boundary::kMembrane) switch_to_membrane(r.w, t);
    r.w.set_friction(r.c.dem.contact.friction);
    r.st.shear_rate = shear_rate(r.c, r.w);
    r.st.inertial_number =
        r.st.shear_rate * analysis::inertial_time(r.w.particles(), r.c.dem.thickness, t.confining_pressure);
    // The lateral boundary must keep pace with the dilation of shear. A cap of k times the axial rate
    // allows a dilatancy angle of atan((k - 1) / (k + 1)) (30 degrees for k = 3), which dense samples
    // exceed in bursts (the servo then sat at its cap and the lateral stress rose by up to 9 %); ten
    // times leaves room for 55 degrees, and the gain, not the cap, sets the servo's response.
    r.st.max_rate = t.servo_max_rate > 0.0 ? t.servo_max_rate : 10.0 * r.st.shear_rate;
    r.st.confining_converged = false;
    r.st.held = 0;
  }
  r.stepper.set_breakage(r.c.breakage.stages[kConfining]);
  while (r.st.stage_steps < t.stage_max_steps) {
    // Reached when both measures, the one the servo holds and the other, are on target: their agreement
    // is the sample's equilibrium with its boundary. A membrane holds the lateral stress itself, not a
    // servo: only the axial stresses have a target to reach.
    const StressReading sigma = control_boundary(r, 0.0);
    const bool lateral = t.boundary != Boundary::kMembrane;
    auto off = [&](Vec2 s) {
      const double x = lateral ? std::abs(s.x / t.confining_pressure - 1.0) : 0.0;
      return std::max(x, std::abs(s.y / t.confining_pressure - 1.0));
    };
    const double gap = std::max(off(sigma.internal), off(sigma.boundary));
    const bool ok = gap <= t.servo_tolerance && r.w.stats().unbalanced_force_ratio <= t.max_unbalanced;
    r.st.held = ok ? r.st.held + 1 : 0;
    if (r.st.held >= t.hold_steps) {
      r.st.confining_converged = true;
      break;
    }
    if (!advance(r, {"confining"})) return false;
  }
  return true;
}

// 4. Shear: axial shortening at a constant rate to axial_strain_max, lateral stress held by the servo.
// Returns the reason it stopped.
std::string shear(Run& r) {
  const TestParams& t = r.c.test;
  r.stepper.set_breakage(r.c.breakage.stages[kShear]);
  StepInfo info{"shear", r.st.shear_rate, r.st.inertial_number, r.st.axial_strain};
  if (r.st.stage_steps == 0) {
    r.st.h0 = analysis::sample_outline(r.w).height;
    r.st.axial_strain = info.axial_strain = 0.0;
    // The state strains are measured from, reported before the first shear step.
    r.obs.on_step(r.w, info);
  }
  while (r.w.step_count() < t.max_steps) {
    if (r.st.axial_strain >= t.axial_strain_max) return "strain reached";
    control_boundary(r, r.st.shear_rate);
    r.stepper.step(r.w, r.obs, r.st.axial_strain);
    if (r.w.walls().size() >= 4) update_box_lengths(r.w.walls());
    // The strain of this step is part of the state a checkpoint of this step holds.
    r.st.axial_strain = info.axial_strain = (r.st.h0 - analysis::sample_outline(r.w).height) / r.st.h0;
    check_escape(r);
    if (!r.stepper.report(r.w, r.obs, info)) return "interrupted";
  }
  return "max_steps";
}

}  // namespace

RunOutcome run_biaxial(const Case& c, dem::World& world, Observer& obs, ProtocolState& st) {
  Run r{c, world, obs, st, Stepper(c, st)};
  // The stage functions return false when the run was interrupted; each continues from the state.
  if (st.stage == kCompaction) {
    r.stepper.set_breakage(c.breakage.stages[kCompaction]);
    if (!compaction(r)) return r.stepper.finish(world, "interrupted");
    r.stepper.next_stage();
  }
  if (st.stage == kRelaxation) {
    r.stepper.set_breakage(c.breakage.stages[kRelaxation]);
    if (!relaxation(r)) return r.stepper.finish(world, "interrupted");
    r.stepper.next_stage();
  }
  if (st.stage == kConfining) {
    if (!confining(r)) return r.stepper.finish(world, "interrupted");
    r.stepper.next_stage();
  }
  RunOutcome out = r.stepper.finish(world, shear(r));
  for (const dem::Motion m : world.particles().motion) out.n_boundary_particles += dem::is_boundary(m);
  return out;
}

RunOutcome run_biaxial(const Case& c, dem::World& world, Observer& obs) {
  ProtocolState st;
  return run_biaxial(c, world, obs, st);
}

}  // namespace talus::protocols
