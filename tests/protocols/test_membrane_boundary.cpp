// The membrane boundary of the biaxial test (protocols/membrane_boundary, test.boundary = "membrane") on a
// small sample: after the confining stage the sample's internal (Rothenburg) stress is the pressure the
// membrane carries, isotropic; the membrane is in equilibrium with the particles pressing on it; no
// particle leaves it; a checkpoint taken in shear resumes bit for bit; and the run is the same at one and
// two threads.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "analysis/sample.hpp"
#include "io/checkpoint.hpp"
#include "protocols/biaxial.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::protocols;

namespace {

// 40 particles of 2-4 mm, mass scaling to a 2 us step, frictionless compaction to the confining pressure
// of 1 MPa by the four walls, then the membrane; shear at 2 /s to 1 % axial strain.
Case small_case() {
  Case c;
  c.sample.n_particles = 40;
  c.sample.seed = 5;
  c.dem.local_damping = 0.7;
  c.dem.target_dt = 2e-6;
  c.breakage.enabled = false;
  c.test.kind = TestKind::kBiaxial;
  c.test.boundary = Boundary::kMembrane;
  c.test.confining_pressure = 1e6;
  c.test.compaction_friction = 0.0;
  c.test.strain_rate = 2.0;
  c.test.axial_strain_max = 0.01;
  c.test.stage_max_steps = 50000;
  return c;
}

// Whether x lies inside the simple polygon (crossing number).
bool inside(std::span<const Vec2> poly, Vec2 x) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > x.y) != (b.y > x.y) && x.x < a.x + (x.y - a.y) * (b.x - a.x) / (b.y - a.y)) in = !in;
  }
  return in;
}

// Stops at the first shear step and keeps the state of the end of confining; counts, every 100 steps with
// a membrane, the free particles whose centroid is outside it.
class UntilShear : public Observer {
 public:
  bool stop = false;
  int checks = 0;
  int escaped = 0;
  void on_step(const dem::World& w, const StepInfo& info) override {
    if (std::string(info.stage) == "shear") stop = true;
    const dem::Membrane* m = w.membrane();
    if (!m || w.step_count() % 100 != 0) return;
    ++checks;
    const dem::Particles& p = w.particles();
    for (std::size_t i = 0; i < p.size_n(); ++i) escaped += !inside(m->position, p.position[i]);
  }
  bool stop_requested() override { return stop; }
};

}  // namespace

TEST(MembraneBoundary, ConfinesASampleIsotropicallyAtItsPressure) {
  omp_set_num_threads(1);
  const Case c = small_case();
  dem::World w = build_world(c);
  UntilShear obs;
  ProtocolState st;
  run_biaxial(c, w, obs, st);
  ASSERT_TRUE(w.membrane());
  EXPECT_TRUE(st.confining_converged);
  EXPECT_EQ(w.walls().size(), 2U);  // the platens; the side walls gave way to the membrane
  const double p = c.test.confining_pressure;
  const analysis::SampleOutline o = analysis::sample_outline(w);
  ASSERT_TRUE(o.membrane);
  const analysis::Stress2 s = analysis::sample_stress(w, o).stress;
  std::printf("internal stress (%.5g, %.5g, %.3g) Pa at %.3g Pa; %d checks, %d escapes\n", s.xx, s.yy, s.xy,
              p, obs.checks, obs.escaped);
  // Isotropic at the pressure: the membrane carries p laterally, the platens' servo holds p axially. The
  // membrane's own hoop stress and the sample's fluctuations leave well under 2 %.
  EXPECT_NEAR(s.xx / p, 1.0, 0.02);
  EXPECT_NEAR(s.yy / p, 1.0, 0.02);
  EXPECT_LT(std::abs(s.xy) / p, 0.02);
  // No particle left the membrane while it was there.
  EXPECT_GT(obs.checks, 5);
  EXPECT_EQ(obs.escaped, 0);

  // The membrane's equilibrium, chain by chain across the sample: the x forces of the particles on it
  // balance the pressure's resultant on it, p t times its end-to-end vector turned inwards (the springs'
  // and the dashpots' forces are internal to a chain, and the platens hold its ends along y only).
  const dem::Membrane& m = *w.membrane();
  const double t = w.params().thickness;
  double on_chain[2] = {0.0, 0.0};
  for (const dem::WallContact& wc : w.wall_contacts()) {
    if (!dem::is_membrane_code(wc.wall)) continue;
    on_chain[dem::segment_of(wc.wall) < m.n_right ? 0 : 1] -= wc.force.x;
  }
  const Vec2 right = p * t * perp(m.position[m.n_right - 1] - m.position[0]);
  const Vec2 left = p * t * perp(m.position[dem::node_count(m) - 1] - m.position[m.n_right]);
  std::printf("x forces on the chains: right %.4g N against pressure %.4g N, left %.4g N against %.4g N\n",
              on_chain[0], right.x, on_chain[1], left.x);
  double corr = 0.0;
  for (std::size_t k = 0; k < dem::node_count(m); ++k) {
    if (!dem::is_segment(m, k)) continue;
    const Vec2 e = m.position[k + 1] - m.position[k];
    corr += dem::axial_force(m, k, t) * e.x * e.x / length(e);
  }
  corr /= o.area * t;
  const double boundary = analysis::boundary_stress(w, o).xx;
  std::printf("tension correction %.4g Pa, boundary stress xx %.6g Pa\n", corr, boundary);
  // In equilibrium the boundary stress (the membrane's and the platens' contact forces) is the internal
  // one. Its excess over p is the membrane correction: the membrane's tension, sum N L e_x^2 / (A t) over
  // its segments (here about half of it, from stretching into the voids between the boundary particles),
  // and what is left of its nodes' motion in a sample only the particles' equilibrium stops.
  EXPECT_NEAR(boundary / s.xx, 1.0, 0.005);
  EXPECT_GT(corr, 0.0);
  EXPECT_LT(corr, s.xx - p);
  EXPECT_NEAR(on_chain[0], -right.x, 0.02 * std::abs(right.x));
  EXPECT_NEAR(on_chain[1], -left.x, 0.02 * std::abs(left.x));
}

namespace {

// Keeps the first checkpoint the protocol offers in the shear stage, and the state hash after every step.
class Recorder : public Observer {
 public:
  std::vector<std::uint64_t> hashes;
  std::string checkpoint;  // encoded
  std::uint64_t checkpoint_hash = 0;
  void on_step(const dem::World& w, const StepInfo&) override { hashes.push_back(w.state_hash()); }
  void on_checkpoint(const dem::World& w, const ProtocolState& st) override {
    if (!checkpoint.empty() || st.stage != 3) return;
    checkpoint = io::encode_checkpoint(io::make_checkpoint(w, st, ""));
    checkpoint_hash = w.state_hash();
  }
};

struct MembraneRun {
  RunOutcome out;
  std::uint64_t hash = 0;
  Recorder rec;
};

MembraneRun run_membrane_case(int threads) {
  omp_set_num_threads(threads);
  Case c = small_case();
  c.threads = threads;
  c.output.checkpoint_every = 1000;
  dem::World w = build_world(c);
  MembraneRun r;
  r.out = run_case(c, w, r.rec);
  r.hash = w.state_hash();
  omp_set_num_threads(1);
  return r;
}

}  // namespace

TEST(MembraneBoundary, CheckpointInShearResumesBitForBitAndThreadsDoNotMatter) {
  const MembraneRun one = run_membrane_case(1);
  ASSERT_TRUE(one.out.completed) << one.out.stop_reason;
  EXPECT_EQ(one.out.stop_reason, "strain reached");
  ASSERT_FALSE(one.rec.checkpoint.empty());

  // Resumed from the shear checkpoint (the membrane, its contacts and the protocol's state restored from
  // the bytes), the run takes the same steps to the same final state.
  io::Checkpoint cp = io::decode_checkpoint(one.rec.checkpoint, "membrane checkpoint");
  ASSERT_TRUE(cp.restart.membrane.has_value());
  const ProtocolState resume = cp.protocol;
  dem::World w = io::restore_world(cp);
  EXPECT_EQ(w.state_hash(), one.rec.checkpoint_hash);
  Recorder rec;
  const Case c = small_case();
  const RunOutcome out = run_case(c, w, rec, &resume);
  EXPECT_TRUE(out.completed);
  EXPECT_EQ(w.state_hash(), one.hash);
  EXPECT_EQ(out.steps, one.out.steps);

  const MembraneRun two = run_membrane_case(2);
  EXPECT_EQ(two.hash, one.hash);
  EXPECT_EQ(two.rec.hashes, one.rec.hashes);
}
