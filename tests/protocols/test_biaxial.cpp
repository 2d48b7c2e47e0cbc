// The biaxial protocol (docs/method.md): the stress servo against hand values and a toy model, and
// small four-stage runs with a particle ring and with walls, watched step by step by a test observer that
// measures the sample itself (the boundary stress, the Rothenburg stress of the contact network, the
// outline) rather than trusting what the protocol reports.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/sample.hpp"
#include "geometry/hull.hpp"
#include "protocols/biaxial.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::protocols;

// ---- servo: hand values ----------------------------------------------------------------------------

TEST(BiaxialServo, StrainRateByHand) {
  // rate = -gain (target - measured) / (k dt), capped at max_rate. gain 0.2, gap 1e5 Pa, k = 1e10 Pa,
  // dt = 1e-6 s: -0.2 x 1e5 / 1e4 = -2 /s (below the target: the boundary closes in, negative).
  EXPECT_DOUBLE_EQ(servo_strain_rate(0.9e6, 1e6, 1e10, 0.2, 1e-6, 10.0), -2.0);
  // Above the target by the same gap: opens at +2 /s.
  EXPECT_DOUBLE_EQ(servo_strain_rate(1.1e6, 1e6, 1e10, 0.2, 1e-6, 10.0), 2.0);
  // Proportional to the gap and the gain, inversely to k and dt: gap 2.5e4, gain 0.5, k 5e9, dt 2e-6:
  // -0.5 x 2.5e4 / 1e4 = -1.25.
  EXPECT_DOUBLE_EQ(servo_strain_rate(0.975e6, 1e6, 5e9, 0.5, 2e-6, 10.0), -1.25);
  // At the target: no motion.
  EXPECT_EQ(servo_strain_rate(1e6, 1e6, 1e10, 0.2, 1e-6, 10.0), 0.0);
  // Capped: the same gap on a 10 times softer boundary asks for -20 /s; the cap is 10 (both signs).
  EXPECT_DOUBLE_EQ(servo_strain_rate(0.9e6, 1e6, 1e9, 0.2, 1e-6, 10.0), -10.0);
  EXPECT_DOUBLE_EQ(servo_strain_rate(1.1e6, 1e6, 1e9, 0.2, 1e-6, 10.0), 10.0);
  // No stiffness (no contacts): closes in at the cap while below the target, opens at the cap above it.
  EXPECT_DOUBLE_EQ(servo_strain_rate(0.0, 1e6, 0.0, 0.2, 1e-6, 3.0), -3.0);
  EXPECT_DOUBLE_EQ(servo_strain_rate(2e6, 1e6, 0.0, 0.2, 1e-6, 3.0), 3.0);
}

TEST(BiaxialServo, IntegralPartByHand) {
  // The first call adds integral x the proportional rate to the learned rate and returns their sum:
  // p = -2 /s (as above), integral 0.02: learned -0.04, rate -2.04.
  Servo s;
  EXPECT_DOUBLE_EQ(s.rate(0.9e6, 1e6, 1e10, 0.2, 0.02, 1e-6, 10.0), -2.04);
  EXPECT_DOUBLE_EQ(s.learned_rate, -0.04);
  // The same gap again: learned -0.08, rate -2.08.
  EXPECT_DOUBLE_EQ(s.rate(0.9e6, 1e6, 1e10, 0.2, 0.02, 1e-6, 10.0), -2.08);
  // At the target the proportional part is zero and the learned rate carries on alone.
  EXPECT_DOUBLE_EQ(s.rate(1e6, 1e6, 1e10, 0.2, 0.02, 1e-6, 10.0), -0.08);
  EXPECT_DOUBLE_EQ(s.learned_rate, -0.08);
  // Without the integral part the servo is the proportional rate, and learns nothing.
  Servo p_only;
  EXPECT_DOUBLE_EQ(p_only.rate(0.9e6, 1e6, 1e10, 0.2, 0.0, 1e-6, 10.0), -2.0);
  EXPECT_EQ(p_only.learned_rate, 0.0);
  // A lasting gap drives the learned rate to the cap and no further; the total is capped too.
  Servo c;
  for (int k = 0; k < 2000; ++k) c.rate(0.9e6, 1e6, 1e10, 0.2, 0.02, 1e-6, 3.0);
  EXPECT_DOUBLE_EQ(c.learned_rate, -3.0);
  EXPECT_DOUBLE_EQ(c.rate(0.9e6, 1e6, 1e10, 0.2, 0.02, 1e-6, 3.0), -3.0);
}

namespace {

// Toy boundary: each step the stress grows by K dt (d - rate), i.e. d(sigma)/dt = -K rate + K d. A
// boundary that must keep moving at the disturbance rate d to hold its stress (a dilating sample).
// Returns the final stress; the servo's learned rate is left in `s`.
double toy(Servo& s, double d, double integral, int steps) {
  const double k = 1e9;  // Pa per unit strain
  const double dt = 1e-6;
  const double target = 1e6;
  double sigma = 0.8e6;
  for (int n = 0; n < steps; ++n) {
    const double rate = s.rate(sigma, target, k, 0.2, integral, dt, 5.0);
    sigma += k * dt * (d - rate);
  }
  return sigma;
}

}  // namespace

TEST(BiaxialServo, IntegralLearnsAConstantDisturbanceRate) {
  for (const double d : {0.5, -0.5, 2.0}) {
    SCOPED_TRACE(testing::Message() << "d = " << d);
    // PI: the learned rate tends to d and the gap to 0.
    Servo pi;
    const double sigma = toy(pi, d, 0.02, 20000);
    EXPECT_NEAR(pi.learned_rate, d, 1e-9 * std::abs(d));
    EXPECT_NEAR(sigma, 1e6, 1e-6);
    // Proportional only: the rate must equal d, so the gap stays at target - sigma = -d K dt / gain
    // (the lasting gap the header describes): 0.5 /s x 1e9 Pa x 1e-6 s / 0.2 = 2500 Pa above the target.
    Servo p;
    const double sigma_p = toy(p, d, 0.0, 20000);
    EXPECT_NEAR(1e6 - sigma_p, -d * 1e9 * 1e-6 / 0.2, 1e-6);
    EXPECT_EQ(p.learned_rate, 0.0);
  }
}

// ---- four-stage runs --------------------------------------------------------------------------------

namespace {

const std::vector<std::string> kStages{"compaction", "relaxation", "confining", "shear"};

// What the test observer measures after every step.
struct Record {
  int stage = -1;  // index into kStages (kStages.size() for an unknown stage)
  std::int64_t step = 0;
  double bxx = 0, byy = 0;           // boundary stresses the servo reads (boundary_load), Pa
  double rxx = 0, ryy = 0, rxy = 0;  // Rothenburg stress of the contact network (sample_stress), Pa
  double fxx = 0, fyy = 0;  // the full boundary stress, friction included, computed here (walls only)
  double unbalanced = 0;
  double width = 0, height = 0;  // outline, m
  double dt = 0;
};

// Free particles whose centroid lies outside the hull of the ring centroids (computed here with
// convex_hull, which tests/geometry/test_hull.cpp checks). All of them if the ring has no area.
int escaped_particles(const dem::World& w) {
  const dem::Particles& p = w.particles();
  Polygon centroids;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] == dem::Motion::kKinematic) centroids.push_back(p.position[i]);
  }
  const Polygon hull = convex_hull(centroids);
  int out = 0;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] != dem::Motion::kFree) continue;
    bool inside = hull.size() >= 3;
    for (std::size_t k = 0; inside && k < hull.size(); ++k) {
      inside = cross(hull[(k + 1) % hull.size()] - hull[k], p.position[i] - hull[k]) >= 0.0;
    }
    out += !inside;
  }
  return out;
}

class Recorder : public Observer {
 public:
  std::vector<Record> recs;
  std::vector<std::string> unknown_stages;
  int escaped = 0;  // free particles outside the ring hull, summed over the checked steps
  int ring_checks = 0;

  void on_step(const dem::World& w, const StepInfo& info) override {
    Record r;
    const auto it = std::find(kStages.begin(), kStages.end(), std::string(info.stage));
    if (it == kStages.end()) unknown_stages.emplace_back(info.stage);
    r.stage = static_cast<int>(it - kStages.begin());
    r.step = w.step_count();
    r.dt = w.dt();
    const analysis::SampleOutline o = analysis::sample_outline(w);
    const BoundaryLoad b = boundary_load(w, o);
    const analysis::SampleStress s = analysis::sample_stress(w, o);
    r.bxx = b.sxx;
    r.byy = b.syy;
    r.rxx = s.stress.xx;
    r.ryy = s.stress.yy;
    r.rxy = s.stress.xy;
    if (!o.ring && o.area > 0.0) {
      // (1 / (A t)) sum (c - centre)_a f_a over the wall contacts, f the force on the wall: the mean
      // stress the walls impose, their friction included.
      for (const dem::WallContact& c : w.wall_contacts()) {
        r.fxx -= (c.geom.point.x - o.centre.x) * c.force.x;
        r.fyy -= (c.geom.point.y - o.centre.y) * c.force.y;
      }
      r.fxx /= o.area * w.params().thickness;
      r.fyy /= o.area * w.params().thickness;
    }
    r.unbalanced = w.stats().unbalanced_force_ratio;
    r.width = o.width;
    r.height = o.height;
    if (o.ring && w.step_count() % 100 == 0) {
      escaped += escaped_particles(w);
      ++ring_checks;
    }
    recs.push_back(r);
  }
};

// A small biaxial case in code: 80 particles of 2-4 mm, mass scaling to a 2 us step as in
// examples/crush_box.toml, frictionless compaction to the confining pressure of 1 MPa, no breakage,
// then friction 0.5 and shear at 0.5 /s to 3 % axial strain.
Case small_case(Boundary boundary, std::uint64_t seed) {
  Case c;
  c.sample.n_particles = 80;
  c.sample.seed = seed;
  c.sample.d_min = 2e-3;
  c.sample.d_max = 4e-3;
  c.dem.local_damping = 0.7;
  c.dem.target_dt = 2e-6;
  c.dem.contact.friction = 0.5;
  c.breakage.enabled = false;
  c.test.kind = TestKind::kBiaxial;
  c.test.boundary = boundary;
  // As the case loader's default: walls hold their own stress, a ring the sample's internal stress.
  c.test.servo_stress =
      boundary == Boundary::kWalls ? protocols::ServoStress::kBoundary : protocols::ServoStress::kInternal;
  c.test.confining_pressure = 1e6;
  c.test.compaction_friction = 0.0;
  c.test.strain_rate = 0.5;
  c.test.axial_strain_max = 0.03;
  c.test.max_steps = 400000;
  c.test.stage_max_steps = 100000;
  return c;
}

struct BiaxialRun {
  Case c;
  RunOutcome out;
  Recorder rec;
  int escaped_final = 0;
  std::int64_t kinematic_final = 0;
  double seconds = 0;
};

BiaxialRun run(Boundary boundary, std::uint64_t seed = 3) {
  omp_set_num_threads(1);
  BiaxialRun r;
  r.c = small_case(boundary, seed);
  dem::World w = build_world(r.c);
  const auto t0 = std::chrono::steady_clock::now();
  r.out = run_biaxial(r.c, w, r.rec);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.escaped_final = escaped_particles(w);
  for (const dem::Motion m : w.particles().motion) r.kinematic_final += dem::is_boundary(m);
  return r;
}

// Index one past the last record of stage s (the stages are checked to be contiguous first).
std::size_t stage_end(const std::vector<Record>& recs, int s) {
  std::size_t end = 0;
  for (std::size_t k = 0; k < recs.size(); ++k) {
    if (recs[k].stage == s) end = k + 1;
  }
  return end;
}

double rel(double a, double b) {
  return std::abs(a / b - 1.0);
}

void check_run(const BiaxialRun& r, Boundary boundary) {
  const std::vector<Record>& recs = r.rec.recs;
  const TestParams& t = r.c.test;
  const double sc = t.confining_pressure;
  std::printf("%zu records in %.2f s, stop '%s'\n", recs.size(), r.seconds, r.out.stop_reason.c_str());

  // Stages: only the four, in order, each in one block.
  EXPECT_TRUE(r.rec.unknown_stages.empty()) << r.rec.unknown_stages.front();
  std::vector<int> order;
  for (const Record& x : recs) {
    if (order.empty() || order.back() != x.stage) order.push_back(x.stage);
  }
  ASSERT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(r.out.completed);
  EXPECT_EQ(r.out.stop_reason, "strain reached");
  EXPECT_TRUE(r.out.relaxation_converged);
  EXPECT_TRUE(r.out.confining_converged);
  if (boundary == Boundary::kParticles) {
    EXPECT_GT(r.out.n_boundary_particles, 10);
    EXPECT_EQ(r.out.n_boundary_particles, r.kinematic_final);
  } else {
    EXPECT_EQ(r.out.n_boundary_particles, 0);
  }

  // The settled sample at the end of relaxation (still in the walls for both kinds, frictionless) and at
  // the end of confining: the Rothenburg stress of the contacts equals the boundary stress within 2 %
  // (they are equal in static equilibrium; with friction the walls' normal stresses are not the whole
  // boundary stress, but in an isotropic state the wall friction is small).
  const Record& relaxed = recs[stage_end(recs, 1) - 1];
  const std::size_t conf_end = stage_end(recs, 2);
  const Record& confined = recs[conf_end - 1];
  for (const Record* x : {&relaxed, &confined}) {
    const char* when = x == &relaxed ? "end of relaxation" : "end of confining";
    std::printf(
        "%s: unbalanced %.3g; boundary (%.6g, %.6g) Pa, Rothenburg (%.6g, %.6g, %.3g) Pa: %.3f %%, %.3f %%\n",
        when, x->unbalanced, x->bxx, x->byy, x->rxx, x->ryy, x->rxy, 100.0 * rel(x->rxx, x->bxx),
        100.0 * rel(x->ryy, x->byy));
    EXPECT_LE(x->unbalanced, t.max_unbalanced) << when;
    EXPECT_NEAR(x->rxx / x->bxx, 1.0, 0.02) << when;
    EXPECT_NEAR(x->ryy / x->byy, 1.0, 0.02) << when;
  }

  // Confining: both stresses the servo holds (the internal ones by default, TestParams::servo_stress)
  // within 1 % of the confining pressure over the last hold_steps steps, and at the end, in equilibrium,
  // within 0.1 % (the servo reaches its target, not just the band).
  const bool internal = t.servo_stress == protocols::ServoStress::kInternal;
  auto held_xx = [&](const Record& x) { return internal ? x.rxx : x.bxx; };
  auto held_yy = [&](const Record& x) { return internal ? x.ryy : x.byy; };
  const auto hold = static_cast<std::size_t>(t.hold_steps);
  ASSERT_GE(conf_end, hold);
  double worst = 0.0;
  for (std::size_t k = conf_end - hold; k < conf_end; ++k) {
    worst = std::max({worst, rel(held_xx(recs[k]), sc), rel(held_yy(recs[k]), sc)});
  }
  std::printf("confining: largest servo error over the last %zu steps %.4f %%, at the end (%.4f, %.4f) %%\n",
              hold, 100.0 * worst, 100.0 * rel(held_xx(confined), sc), 100.0 * rel(held_yy(confined), sc));
  EXPECT_LE(worst, 0.01);
  EXPECT_LE(rel(held_xx(confined), sc), 1e-3);
  EXPECT_LE(rel(held_yy(confined), sc), 1e-3);

  // Shear. The first shear record is the state before the first step (the one strains start from).
  const std::size_t shear0 = conf_end;
  const Record& start = recs[shear0];
  const Record& last = recs.back();
  EXPECT_EQ(start.step, confined.step);
  // The lateral stress the servo holds, averaged over windows of 200 steps, stays within 2 % of the confining
  // pressure. Tolerance: the PI servo closes 20 % of a gap per step and learns the dilation rate, so its
  // systematic lag is nil; what is left is the noise of an 80-particle sample (single steps scatter by
  // up to about 3 %, contact rearrangements last some hundreds of steps), measured at 0.7-0.9 % for
  // 200-step means (0.7-1.3 %). 2 % leaves room for that noise without admitting a servo that lags or
  // drifts: the proportional servo alone (servo_integral = 0) lags behind the dilation of this sample by
  // more than 4 %. The servo's rate is capped (servo_max_rate: 10 x the shear rate by default), and a
  // sample that dilates faster than the cap lets the lateral stress rise above the target (seed 6).
  double worst_window = 0.0;
  double worst_step = 0.0;
  int windows = 0;
  for (std::size_t k0 = shear0 + 1; k0 + 200 <= recs.size(); k0 += 200) {
    double mean = 0.0;
    for (std::size_t k = k0; k < k0 + 200; ++k) {
      mean += held_xx(recs[k]) / 200.0;
      worst_step = std::max(worst_step, rel(held_xx(recs[k]), sc));
    }
    worst_window = std::max(worst_window, rel(mean, sc));
    ++windows;
  }
  std::printf("shear: %d windows, largest 200-step mean lateral error %.3f %%, largest single step %.3f %%\n",
              windows, 100.0 * worst_window, 100.0 * worst_step);
  EXPECT_GT(windows, 100);
  EXPECT_LE(worst_window, 0.02);

  // Axial strain: the boundary shortens at the engineering rate, H = h0 (1 - rate t), so 3 % takes
  // 0.03 / (rate dt) = 30000 steps of dt = 2 us (the mass-scaled step) and ends within a step of 3 %.
  const double h0 = start.height;
  const double strain = (h0 - last.height) / h0;
  const double per_step = t.strain_rate * last.dt;
  std::printf("axial strain %.6f after %lld shear steps (dt %.3g s)\n", strain,
              static_cast<long long>(last.step - start.step), last.dt);
  EXPECT_DOUBLE_EQ(last.dt, 2e-6);
  EXPECT_GE(strain, t.axial_strain_max);
  EXPECT_LE(strain, t.axial_strain_max + 1.01 * per_step);
  EXPECT_NEAR(static_cast<double>(last.step - start.step), std::ceil(t.axial_strain_max / per_step), 1.0);

  // The equilibrium cross-check goes on in quasi-static shear: the Rothenburg stress equals the whole
  // boundary stress (for the ring: boundary_load; for walls: their forces with friction, computed in the
  // recorder) within 3 % of the mean stress, averaged over the same windows.
  double worst_eq = 0.0;
  for (std::size_t k0 = shear0 + 1; k0 + 200 <= recs.size(); k0 += 200) {
    double dxx = 0.0, dyy = 0.0, p = 0.0;
    for (std::size_t k = k0; k < k0 + 200; ++k) {
      const bool ring = boundary == Boundary::kParticles;
      dxx += recs[k].rxx - (ring ? recs[k].bxx : recs[k].fxx);
      dyy += recs[k].ryy - (ring ? recs[k].byy : recs[k].fyy);
      p += 0.5 * (recs[k].rxx + recs[k].ryy);
    }
    worst_eq = std::max({worst_eq, std::abs(dxx) / p, std::abs(dyy) / p});
  }
  std::printf("shear: largest window difference Rothenburg - boundary %.3f %% of p2d\n", 100.0 * worst_eq);
  EXPECT_LE(worst_eq, 0.03);
  std::printf("end of shear: boundary_load (%.4g, %.4g) Pa, Rothenburg (%.4g, %.4g, %.3g) Pa", last.bxx,
              last.byy, last.rxx, last.ryy, last.rxy);
  if (boundary == Boundary::kWalls) std::printf(", walls with friction (%.4g, %.4g) Pa", last.fxx, last.fyy);
  std::printf("\n");

  // The ring stays closed: no free particle's centroid outside the hull of the ring centroids, checked
  // every 100 steps while there is a ring and at the end.
  if (boundary == Boundary::kParticles) {
    std::printf("ring: %d checks, %d escapes, %d at the end\n", r.rec.ring_checks, r.rec.escaped,
                r.escaped_final);
    EXPECT_GT(r.rec.ring_checks, 300);
    EXPECT_EQ(r.rec.escaped, 0);
    EXPECT_EQ(r.escaped_final, 0);
  }
}

}  // namespace

// find_escape names the first free particle whose centroid lies outside the sample's outline: the box of
// four walls, or the hull of the ring members' centroids; a particle inside, or a boundary member, is none.
TEST(BiaxialEscape, AFreeParticleOutsideTheOutlineIsNamed) {
  dem::Particles p;
  auto add = [&](std::int64_t id, Vec2 c, dem::Motion m) {
    dem::NewParticle np;
    np.id = id;
    np.shape_world = rectangle(0.001, 0.001, c);
    np.motion = m;
    dem::append_particle(p, np, 2500.0, 0.01);
  };
  add(0, {0.005, 0.005}, dem::Motion::kFree);
  add(1, {0.012, 0.005}, dem::Motion::kFree);  // right of the box's x = 0.01
  dem::World boxed(dem::DemParams{}, p, make_box_walls(0.0, 0.01, 0.0, 0.01));
  const auto escape = find_escape(boxed);
  ASSERT_TRUE(escape.has_value());
  EXPECT_NE(escape->find("particle 1 left the specimen"), std::string::npos) << *escape;
  boxed.particles().position[1] = {0.009, 0.009};
  EXPECT_FALSE(find_escape(boxed).has_value());

  // A ring of four corner members around (0, 0)-(0.02, 0.02): a free particle at (0.01, 0.01) is inside,
  // one at (0.03, 0.01) is out.
  dem::Particles q;
  std::swap(p, q);
  add(0, {0.01, 0.01}, dem::Motion::kFree);
  add(1, {0.0, 0.0}, dem::Motion::kKinematic);
  add(2, {0.02, 0.0}, dem::Motion::kKinematic);
  add(3, {0.02, 0.02}, dem::Motion::kKinematicX);
  add(4, {0.0, 0.02}, dem::Motion::kKinematic);
  dem::World ring(dem::DemParams{}, p);
  EXPECT_FALSE(find_escape(ring).has_value());
  ring.particles().position[0] = {0.03, 0.01};
  const auto out = find_escape(ring);
  ASSERT_TRUE(out.has_value());
  EXPECT_NE(out->find("particle 0 left the specimen"), std::string::npos) << *out;
}

TEST(BiaxialRun, ParticleRing) {
  check_run(run(Boundary::kParticles), Boundary::kParticles);
}

TEST(BiaxialRun, Walls) {
  check_run(run(Boundary::kWalls), Boundary::kWalls);
}

// Seed 6 dilates in bursts, faster than a servo capped at 3 x the shear rate can follow (its 200-step mean
// lateral stress then rises 8-9 % above the confining pressure with the ring, 3-5 % with walls): with
// the default cap (10 x), gain (0.3) and integral (0.1) the servo keeps pace, within the 2 % of check_run.
TEST(BiaxialRun, LateralServoKeepsPaceWithDilationSeed6) {
  check_run(run(Boundary::kParticles, 6), Boundary::kParticles);
  check_run(run(Boundary::kWalls, 6), Boundary::kWalls);
}
