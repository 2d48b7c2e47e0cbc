// Golden regression cases (docs/validation.md, "Golden regression cases"): one small deterministic
// assembly per combination of normal law (depth, area) and damping (none, viscous normal, local), plus one
// with breakage, run in-process for a fixed number of steps; the state after the last step is compared
// with data stored once in tests/golden/data/<case>.csv. They detect unintended changes of results; they
// prove nothing about the physics (the closed-form tests do).
//
// Regenerate (never automatic; review the diff of the .csv files before committing it), from the release
// build:
//   TALUS_UPDATE_GOLDEN=1 build/bin/test_golden       (or `make update-golden`) every case
//   TALUS_UPDATE_GOLDEN=1 build/bin/test_golden --gtest_filter='golden/GoldenCase.MatchesStoredData/breakage'
// Each regenerated case also rewrites its provenance file <case>.txt (command, date, commit, machine). A
// missing data file fails the test.
//
// Tolerances. A run is bit-reproducible with one binary on one machine (regenerating gives byte-identical
// files), but CI runs on another machine: the FE kernels of the breakage check are compiled twice (AVX2 and
// SSE2, core/simd.hpp) and picked at load time, glibc picks its libm variants (sin, cos) by CPU too, and a
// different compiler may round differently. So the comparison allows round-off-level differences:
//   x, y           kPositionTol x the mean particle size (min Feret width) of the stored state
//   angle          kAngleTol rad (moves a vertex by 1e-9 x its distance from the centroid: about the same)
//   vx, vy         kVelocityTol x the largest particle speed of the stored state
//   omega          kVelocityTol x that speed / (mean size / 2): the same bound on the speed omega gives a
//                  point half a size from the centroid
//   kinetic energy, force sums, mean size   kTotalTol relative
//   counts (particles, contacts, wall contacts, sliding contacts and contact-steps, break events)  exact
// Round-off grows with the number of steps, so the run lengths come from a measurement:
// GoldenDrift.DISABLED_OneUlpPerturbation runs every case next to a copy whose first particle starts 1 ulp
// further right, and next to one whose kn is 1 ulp larger, and prints the largest differences every 50
// steps in the units above. Over the cases, both perturbations and the sampled steps (every 50th and the
// last) of each run:
//   positions 9.6e-14, angles 1.8e-13 rad, velocities 4.4e-10, omega 3.1e-10, totals 5.1e-11,
// all counts equal: every tolerance is at least 229 times the drift (the local-damping cases set the
// worst figures; the per-case table is in docs/validation.md). Run it with
//   build/bin/test_golden --gtest_also_run_disabled_tests --gtest_filter='GoldenDrift.*'
// The ASan build (no SIMD clones, -O1) reproduces the data bit for bit on the development VM, so the test
// also runs there (label unit).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "coupling/crusher.hpp"
#include "dem/health.hpp"
#include "dem/world.hpp"
#include "geometry/polygon.hpp"
#include "protocols/box.hpp"

#include "golden_state.hpp"

using namespace talus;
using namespace talus_golden;

namespace {

// ---------------------------------------------------------------------------------------------------
// The cases

enum class Damping { kNone, kViscous, kLocal };

struct CaseSpec {
  const char* name;
  dem::NormalLaw law;
  Damping damping;
  bool breakage;
  int steps;
};

void PrintTo(const CaseSpec& c, std::ostream* os) {
  *os << c.name;
}

// Damping of the cases: viscous normal damping ratio 0.3; Cundall's local damping 0.3 (the deposition
// tests' value). With 0.7, the quasi-static default, the damping force switches with the sign of each
// velocity component at full strength and amplifies round-off about a hundredfold every 100 steps in this
// packing (velocity drift 1.8e-10 of the largest speed at step 100, 1.3e-9 at 150, 8.6e-7 at 300), so a
// case with it would have to end after about 100 steps.
constexpr double kViscousDamping = 0.3;
constexpr double kLocalDamping = 0.3;

// Steps per case: see the drift measurement at the top. The breakage case checks every kCheckEvery steps;
// its first break comes at the check of step 200 and it ends before the next check, so fragments are
// never analysed (their FE meshes, which CGAL's refinement builds from the fragment outline, can change
// discretely with a round-off change of the outline, and with them the decision). The test checks that
// this still holds.
constexpr int kCheckEvery = 100;
constexpr CaseSpec kCases[] = {
    {"depth_none", dem::NormalLaw::kDepth, Damping::kNone, false, 500},
    {"depth_viscous", dem::NormalLaw::kDepth, Damping::kViscous, false, 500},
    {"depth_local", dem::NormalLaw::kDepth, Damping::kLocal, false, 300},
    {"area_none", dem::NormalLaw::kArea, Damping::kNone, false, 500},
    {"area_viscous", dem::NormalLaw::kArea, Damping::kViscous, false, 500},
    {"area_local", dem::NormalLaw::kArea, Damping::kLocal, false, 300},
    {"breakage", dem::NormalLaw::kDepth, Damping::kViscous, true, 299},
};

// The assembly: a jittered triangular lattice of kColumns x kRows sites in a box, each particle the
// site's Voronoi cell (convex, 4 to 8 vertices; the cells tile the box), enlarged about its centroid by
// kGrow, so that every pair of neighbours overlaps by about 2.6 um (0.1 % of the size) along their common
// edge: a dense, prestressed packing (5.1 contacts per particle, walls included) from the first step. Two
// cells are left out (kVacancies): the particles around a vacancy carry their loads on part of their
// outline only, which gives the breakage case tensile stresses (the full tessellation is loaded so
// evenly that even a 10 MPa rock does not break). The box's four walls hold the packing and the
// top wall moves down at kTopSpeed (one-dimensional compression; side and bottom walls fixed, wall
// friction = mu). No trigonometry is used, so the shapes are the same bits with any libm (the breakage
// case meshes them).
constexpr int kColumns = 6;
constexpr int kRows = 7;
constexpr double kPitch = 3e-3;                                    // m
constexpr double kRowHeight = 0.5 * std::numbers::sqrt3 * kPitch;  // m
constexpr double kJitter = 0.15;                                   // x pitch, each coordinate
constexpr double kGrow = 1.001;
constexpr std::size_t kVacancies[] = {16, 25};
constexpr double kTopSpeed = 0.1;  // m/s: 0.2 um per 2 us step
constexpr std::uint64_t kSeed = 20261213;

// The part of a convex polygon with dot(x - a, n) <= 0.
Polygon clip(const Polygon& poly, Vec2 a, Vec2 n) {
  Polygon out;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 p = poly[k];
    const Vec2 q = poly[(k + 1) % poly.size()];
    const double dp = dot(p - a, n);
    const double dq = dot(q - a, n);
    if (dp <= 0.0) out.push_back(p);
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  return out;
}

dem::Particles tessellated_assembly(double density, double thickness) {
  Rng rng(kSeed);
  std::vector<Vec2> sites;
  for (int r = 0; r < kRows; ++r) {
    for (int i = 0; i < kColumns; ++i) {
      const double x = (i + 0.25 + 0.5 * (r % 2)) * kPitch + rng.uniform(-kJitter, kJitter) * kPitch;
      const double y = (r + 0.5) * kRowHeight + rng.uniform(-kJitter, kJitter) * kPitch;
      sites.push_back({x, y});
    }
  }
  const Polygon box =
      rectangle(kColumns * kPitch, kRows * kRowHeight, {0.5 * kColumns * kPitch, 0.5 * kRows * kRowHeight});
  dem::Particles p;
  for (std::size_t k = 0; k < sites.size(); ++k) {
    if (std::find(std::begin(kVacancies), std::end(kVacancies), k) != std::end(kVacancies)) continue;
    Polygon cell = box;
    for (std::size_t m = 0; m < sites.size(); ++m) {
      if (m != k) cell = clip(cell, 0.5 * (sites[k] + sites[m]), sites[m] - sites[k]);
    }
    const Vec2 c = centroid(cell);
    for (Vec2& v : cell) v = c + kGrow * (v - c);
    dem::NewParticle np;
    np.shape_world = cell;
    np.id = static_cast<std::int64_t>(k);
    dem::append_particle(p, np, density, thickness);
  }
  return p;
}

coupling::BreakageConfig breakage_config(double thickness) {
  // The reference Hoek-Brown constants, the rat criterion (rat_f = 0.4) and paper supports, but a weak
  // rock (a tenth of the reference strength) so that the short squeeze breaks a particle, and 100
  // elements per particle.
  coupling::BreakageConfig b;
  b.enabled = true;
  b.model.elastic.thickness = thickness;
  b.model.mesh.target_elements = 100;
  b.params.rock.sigma_c = 30e6;
  return b;
}

// A small change of one input, for the drift measurement.
enum class Perturbation { kNone, kFirstX, kStiffness };

dem::World make_world(const CaseSpec& gc, Perturbation pert) {
  dem::DemParams params;               // reference kn = ks = 2e7 N/m, mu = 0.5, density 2500 kg/m^3, t = 1 cm
  params.contact.normal_law = gc.law;  // area: l_ref = 0, i.e. the mean particle size
  params.contact.viscous_damping = gc.damping == Damping::kViscous ? kViscousDamping : 0.0;
  params.local_damping = gc.damping == Damping::kLocal ? kLocalDamping : 0.0;
  params.target_dt = 2e-6;  // mass scaling, as the quasi-static tests use
  if (pert == Perturbation::kStiffness)
    params.contact.kn = std::nextafter(params.contact.kn, std::numeric_limits<double>::infinity());
  dem::Particles p = tessellated_assembly(params.density, params.thickness);
  if (pert == Perturbation::kFirstX)
    p.position[0].x = std::nextafter(p.position[0].x, std::numeric_limits<double>::infinity());
  std::vector<dem::Wall> walls = protocols::make_box_walls(0.0, kColumns * kPitch, 0.0, kRows * kRowHeight);
  walls[protocols::kTop].velocity = kTopSpeed;
  return dem::World(params, std::move(p), std::move(walls));
}

// One case, step by step.
class CaseRun {
 public:
  explicit CaseRun(const CaseSpec& gc, Perturbation pert = Perturbation::kNone)
      : case_(gc), world_(make_world(gc, pert)) {
    if (gc.breakage)
      crusher_ = std::make_unique<coupling::Crusher>(breakage_config(world_.params().thickness));
  }
  void step() {
    world_.step();
    protocols::update_box_lengths(world_.walls());
    for (const dem::Contact& c : world_.contacts()) sliding_contact_steps_ += c.slipped ? 1 : 0;
    if (crusher_ && world_.step_count() % kCheckEvery == 0) {
      const std::vector<coupling::BreakEvent> events = crusher_->check(world_, 0.0);
      break_events_ += static_cast<std::int64_t>(events.size());
      if (!events.empty() && first_break_step_ < 0) first_break_step_ = world_.step_count();
    }
  }
  void run() {
    while (world_.step_count() < case_.steps) step();
  }
  const dem::World& world() const { return world_; }
  std::int64_t break_events() const { return break_events_; }
  std::int64_t first_break_step() const { return first_break_step_; }
  // Particle-particle contacts at the Coulomb cap, summed over the steps.
  std::int64_t sliding_contact_steps() const { return sliding_contact_steps_; }

 private:
  CaseSpec case_;
  dem::World world_;
  std::unique_ptr<coupling::Crusher> crusher_;
  std::int64_t break_events_ = 0;
  std::int64_t first_break_step_ = -1;
  std::int64_t sliding_contact_steps_ = 0;
};

GoldenState capture(const CaseRun& r) {
  const dem::World& w = r.world();
  const dem::Particles& p = w.particles();
  GoldenState g;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    g.particles.push_back(
        {p.id[i],
         {p.position[i].x, p.position[i].y, p.angle[i], p.velocity[i].x, p.velocity[i].y, p.omega[i]}});
    g.mean_size += p.size[i] / static_cast<double>(p.size_n());
  }
  double contact_sum = 0.0;
  std::int64_t sliding = 0;
  for (const dem::Contact& c : w.contacts()) {
    contact_sum += length(c.force);
    sliding += c.slipped ? 1 : 0;
  }
  double wall_sum = 0.0;
  for (const dem::WallContact& c : w.wall_contacts()) wall_sum += length(c.force);
  auto count = [](std::size_t n) { return static_cast<double>(n); };
  g.totals = {
      {"mean_size_m", g.mean_size, false},
      {"kinetic_energy_j", w.stats().kinetic_energy, false},
      {"contact_force_sum_n", contact_sum, false},
      {"wall_contact_force_sum_n", wall_sum, false},
      {"top_wall_force_n", w.walls()[protocols::kTop].normal_force, false},
      {"particles", count(p.size_n()), true},
      {"contacts", count(w.contacts().size()), true},
      {"wall_contacts", count(w.wall_contacts().size()), true},
      {"sliding_contacts", static_cast<double>(sliding), true},
      {"sliding_contact_steps", static_cast<double>(r.sliding_contact_steps()), true},
      {"break_events", static_cast<double>(r.break_events()), true},
  };
  return g;
}

// ---------------------------------------------------------------------------------------------------
// The tests

class GoldenCase : public ::testing::TestWithParam<CaseSpec> {};

TEST_P(GoldenCase, MatchesStoredData) {
  omp_set_num_threads(1);
  const CaseSpec& gc = GetParam();
  const auto t0 = std::chrono::steady_clock::now();
  CaseRun run(gc);
  run.run();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const GoldenState now = capture(run);

  // What makes the case worth keeping: contacts at the Coulomb cap, a dense assembly, a sane state
  // (and, with breakage, at least one break).
  ASSERT_FALSE(dem::check_health(run.world())) << dem::check_health(run.world())->message();
  EXPECT_GT(total(now, "sliding_contact_steps"), 0.0) << "no contact reached the Coulomb cap";
  EXPECT_GT(total(now, "contacts"), 1.5 * total(now, "particles")) << "not a dense assembly";
  if (gc.breakage) {
    EXPECT_GT(total(now, "break_events"), 0.0) << "nothing broke";
    EXPECT_GT(run.first_break_step() + kCheckEvery, gc.steps)
        << "the first break came at step " << run.first_break_step()
        << ", so fragments were analysed in a later check: their meshes make the data fragile (see kCases)";
  } else {
    EXPECT_EQ(total(now, "break_events"), 0.0);
  }

  const std::filesystem::path csv = data_path(gc.name, ".csv");
  if (update_requested()) {
    ASSERT_FALSE(HasFailure()) << "not writing " << csv << ": the case itself failed";
    write_file(csv, to_csv(gc.name, now));
    write_file(data_path(gc.name, ".txt"), provenance(gc.name, seconds));
    std::printf("[golden] wrote %s (%.3f s)\n", csv.c_str(), seconds);
    return;
  }
  std::string text;
  ASSERT_TRUE(read_file(csv, text)) << "no golden data " << csv << " for case " << gc.name
                                    << ". Generate it (release build) with\n  " << regenerate_command(gc.name)
                                    << "\nand commit the .csv and .txt it writes.";
  GoldenState stored;
  std::string error;
  ASSERT_TRUE(parse_csv(text, stored, error)) << csv << ": " << error;
  const std::vector<std::string> diffs = compare(stored, now);
  std::string report;
  for (const std::string& d : diffs) report += "  " + d + "\n";
  EXPECT_TRUE(diffs.empty()) << "case " << gc.name << " differs from " << csv << ":\n"
                             << report << "If the change is intended, regenerate with\n  "
                             << regenerate_command(gc.name) << "\nand commit the new data with the change.";
}

INSTANTIATE_TEST_SUITE_P(golden, GoldenCase, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<CaseSpec>& p) { return p.param.name; });

// The measurement behind the run lengths and tolerances (see the top of this file): each case next to
// a copy with one input changed by 1 ulp, the largest differences every 50 steps in the units of the
// tolerances, and per case the largest over the run and both perturbations with the margin it leaves
// (tolerance / drift; at least 100 is the rule). TALUS_GOLDEN_DRIFT_STEPS=n continues every case to n
// steps, to see how the drift grows beyond the run.
TEST(GoldenDrift, DISABLED_OneUlpPerturbation) {
  omp_set_num_threads(1);
  const char* env = std::getenv("TALUS_GOLDEN_DRIFT_STEPS");
  const int extra = env ? std::atoi(env) : 0;
  std::printf("%-14s %-8s %5s %9s %9s %9s %9s %9s %s\n", "case", "changed", "step", "x/size", "angle",
              "v/vmax", "wr/vmax", "totals", "counts");
  for (const CaseSpec& gc : kCases) {
    Drift worst;
    std::int64_t breaks = 0;
    std::int64_t first_break = -1;
    for (Perturbation pert : {Perturbation::kFirstX, Perturbation::kStiffness}) {
      CaseRun a(gc);
      CaseRun b(gc, pert);
      for (int s = 1; s <= std::max(gc.steps, extra); ++s) {
        a.step();
        b.step();
        if (s % 50 != 0 && s != gc.steps) continue;
        const Drift d = drift_between(capture(a), capture(b));
        std::printf("%-14s %-8s %5d %9.2e %9.2e %9.2e %9.2e %9.2e %s%s\n", gc.name,
                    pert == Perturbation::kFirstX ? "x0+1ulp" : "kn+1ulp", s, d.position, d.angle, d.velocity,
                    d.omega, d.totals, d.counts_equal ? "equal" : "DIFFER",
                    s == gc.steps ? "  <- end of the case" : "");
        if (s <= gc.steps) {
          worst.position = std::max(worst.position, d.position);
          worst.angle = std::max(worst.angle, d.angle);
          worst.velocity = std::max(worst.velocity, d.velocity);
          worst.omega = std::max(worst.omega, d.omega);
          worst.totals = std::max(worst.totals, d.totals);
          worst.counts_equal = worst.counts_equal && d.counts_equal;
          breaks = a.break_events();
          first_break = a.first_break_step();
        }
      }
    }
    std::printf(
        "%-14s largest up to step %d: x %.2e angle %.2e v %.2e wr %.2e totals %.2e counts %s; "
        "margins x %.0f angle %.0f v %.0f wr %.0f totals %.0f; %ld break events from step %ld\n",
        gc.name, gc.steps, worst.position, worst.angle, worst.velocity, worst.omega, worst.totals,
        worst.counts_equal ? "equal" : "DIFFER", kPositionTol / worst.position, kAngleTol / worst.angle,
        kVelocityTol / worst.velocity, kVelocityTol / worst.omega, kTotalTol / worst.totals,
        static_cast<long>(breaks), static_cast<long>(first_break));
    EXPECT_TRUE(worst.counts_equal) << gc.name;
  }
}

}  // namespace
