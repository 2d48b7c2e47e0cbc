#include "protocols/biaxial.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "analysis/rothenburg.hpp"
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
  return ring;
}

void switch_to_ring(dem::World& w, std::span<const std::uint32_t> ring) {
  const analysis::SampleOutline box = analysis::sample_outline(w);
  dem::Particles& p = w.particles();
  for (const std::uint32_t i : ring) {
    p.motion[i] = dem::Motion::kKinematic;
    p.velocity[i] = {};
    p.omega[i] = 0.0;
  }
  w.boundary_field() = {box.centre, 0.0, 0.0};
  w.walls().clear();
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
    const bool ki = p.motion[c.i] == dem::Motion::kKinematic;
    const bool kj = p.motion[c.j] == dem::Motion::kKinematic;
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

// Steps once, reports, and says whether the run may go on.
bool advance(Run& r, const StepInfo& info) {
  r.stepper.step(r.w, r.obs, r.st.axial_strain);
  if (r.w.walls().size() >= 4) update_box_lengths(r.w.walls());
  return r.stepper.report(r.w, r.obs, info);
}

// 1. Compaction: the four walls close in, then servo to the compaction stress (frictionless if asked, to
// give a dense sample); no breakage while the sample is prepared.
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
  return compact_box(r.w, k, r.st.compaction, [&]() { return r.stepper.report(r.w, r.obs, {"compaction"}); });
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
// engineering rate: the boundary's true rate grows as the sample shortens). Returns the boundary's
// lateral and axial stresses.
Vec2 control_boundary(Run& r, double axial_rate) {
  const TestParams& t = r.c.test;
  const double sc = t.confining_pressure;
  const double dt = r.w.dt();
  const analysis::SampleOutline o = analysis::sample_outline(r.w);
  const BoundaryLoad load = boundary_load(r.w, o);
  Servo sx{r.st.learned_x};
  Servo sy{r.st.learned_y};
  // The membrane carries the confining pressure itself: no lateral servo.
  const double exx =
      o.membrane ? 0.0 : sx.rate(load.sxx, sc, load.kxx, t.servo_gain, t.servo_integral, dt, r.st.max_rate);
  const double eyy = axial_rate > 0.0
                         ? -axial_rate * r.st.h0 / o.height
                         : sy.rate(load.syy, sc, load.kyy, t.servo_gain, t.servo_integral, dt, r.st.max_rate);
  r.st.learned_x = sx.learned_rate;
  r.st.learned_y = sy.learned_rate;
  if (o.ring) {
    dem::AffineField& f = r.w.boundary_field();
    f.exx = exx;
    f.eyy = eyy;
  } else if (o.membrane) {
    drive_platens(r.w, eyy, o.height);
  } else {
    // Each wall of a pair moves by half the change of the box size (positive speeds move inwards).
    auto& walls = r.w.walls();
    for (dem::Wall& wall : walls) wall.control = dem::WallControl::kVelocity;
    walls[kLeft].velocity = walls[kRight].velocity = -0.5 * exx * o.width;
    walls[kBottom].velocity = walls[kTop].velocity = -0.5 * eyy * o.height;
  }
  return {load.sxx, load.syy};
}

// Mean particle size (min Feret width), m: the d of the inertial number.
double mean_size(const dem::World& w) {
  const auto& size = w.particles().size;
  double d = 0.0;
  for (double s : size) d += s;
  return size.empty() ? 0.0 : d / static_cast<double>(size.size());
}

// The axial strain rate of the shear stage: explicit, or that of the target inertial number
// I = rate d sqrt(rho / p) at the confining pressure (rho the particle density, not a scaled one).
double shear_rate(const Case& c, const dem::World& w) {
  const TestParams& t = c.test;
  if (t.strain_rate > 0.0) return t.strain_rate;
  return t.inertial_number / (mean_size(w) * std::sqrt(c.dem.density / t.confining_pressure));
}

// 3. Isotropic confining: the boundary becomes the ring (or stays the walls) and the servo brings both
// boundary stresses to the confining pressure and holds them there, within the tolerance and in
// equilibrium, for hold_steps steps.
bool confining(Run& r) {
  const TestParams& t = r.c.test;
  if (r.st.stage_steps == 0) {
    if (t.boundary == Boundary::kParticles) switch_to_ring(r.w, select_ring(r.w));
    if (t.boundary == Boundary::kMembrane) switch_to_membrane(r.w, t);
    r.w.set_friction(r.c.dem.contact.friction);
    r.st.shear_rate = shear_rate(r.c, r.w);
    r.st.inertial_number =
        *analysis::inertial_number(r.st.shear_rate, mean_size(r.w), r.c.dem.density, t.confining_pressure);
    // The lateral boundary must keep pace with the dilation of shear. A cap of k times the axial rate
    // allows a dilatancy angle of atan((k - 1) / (k + 1)) (30 degrees for k = 3), which dense samples
    // exceed in bursts (the servo then sat at its cap and the lateral stress rose by up to 9 %); ten
    // times leaves room for 55 degrees, and the gain, not the cap, sets the servo's response.
    r.st.max_rate = t.servo_max_rate > 0.0 ? t.servo_max_rate : 10.0 * r.st.shear_rate;
    r.st.confining_converged = false;
    r.st.held = 0;
  }
  r.stepper.set_breakage(t.breakage_in_confining);
  while (r.st.stage_steps < t.stage_max_steps) {
    const Vec2 sigma = control_boundary(r, 0.0);
    // A membrane holds the lateral stress itself, not a servo: only the axial one has a target to reach.
    const double gap_x =
        t.boundary == Boundary::kMembrane ? 0.0 : std::abs(sigma.x / t.confining_pressure - 1.0);
    const double gap = std::max(gap_x, std::abs(sigma.y / t.confining_pressure - 1.0));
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
  r.stepper.set_breakage(true);
  const StepInfo info{"shear", r.st.shear_rate, r.st.inertial_number};
  if (r.st.stage_steps == 0) {
    r.st.h0 = analysis::sample_outline(r.w).height;
    r.st.axial_strain = 0.0;
    // The state strains are measured from, reported before the first shear step.
    r.obs.on_step(r.w, info);
  }
  while (r.w.step_count() < t.max_steps) {
    if (r.st.axial_strain >= t.axial_strain_max) return "strain reached";
    control_boundary(r, r.st.shear_rate);
    r.stepper.step(r.w, r.obs, r.st.axial_strain);
    if (r.w.walls().size() >= 4) update_box_lengths(r.w.walls());
    // The strain of this step is part of the state a checkpoint of this step holds.
    r.st.axial_strain = (r.st.h0 - analysis::sample_outline(r.w).height) / r.st.h0;
    if (!r.stepper.report(r.w, r.obs, info)) return "interrupted";
  }
  return "max_steps";
}

}  // namespace

RunOutcome run_biaxial(const Case& c, dem::World& world, Observer& obs, ProtocolState& st) {
  Run r{c, world, obs, st, Stepper(c, st)};
  // The stage functions return false when the run was interrupted; each continues from the state.
  if (st.stage == kCompaction) {
    r.stepper.set_breakage(false);
    if (!compaction(r)) return r.stepper.finish(world, "interrupted");
    r.stepper.next_stage();
  }
  if (st.stage == kRelaxation) {
    if (!relaxation(r)) return r.stepper.finish(world, "interrupted");
    r.stepper.next_stage();
  }
  if (st.stage == kConfining) {
    if (!confining(r)) return r.stepper.finish(world, "interrupted");
    r.stepper.next_stage();
  }
  RunOutcome out = r.stepper.finish(world, shear(r));
  for (const dem::Motion m : world.particles().motion)
    out.n_boundary_particles += m == dem::Motion::kKinematic;
  return out;
}

RunOutcome run_biaxial(const Case& c, dem::World& world, Observer& obs) {
  ProtocolState st;
  return run_biaxial(c, world, obs, st);
}

}  // namespace talus::protocols
