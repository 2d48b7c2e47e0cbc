// World::contacts_of: every particle's contacts by index into the contact lists, each contact listed once
// for each of its particles, in the order of a serial loop over the lists (the per-particle sums over the
// view are the step's own force sums, bit for bit), and up to date after a split and a restore.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/rng.hpp"
#include "dem/world.hpp"
#include "geometry/split.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

using namespace talus;
using namespace talus::dem;

namespace {

// A 6 x 6 grid of slightly turned 2 mm squares at a pitch of 1.98 mm, inside box walls that overlap the
// outer ones: every particle starts in contact with its neighbours and the outer ones with the walls.
World packed_world() {
  constexpr int kSide = 6;
  constexpr double kSize = 0.002, kPitch = 0.00198;
  Particles p;
  Rng rng(11);
  for (int r = 0; r < kSide; ++r)
    for (int c = 0; c < kSide; ++c) {
      NewParticle np;
      const Vec2 centre{kPitch * c + rng.uniform(-5e-6, 5e-6), kPitch * r + rng.uniform(-5e-6, 5e-6)};
      const double turn = rng.uniform(-0.05, 0.05);
      for (Vec2 v : rectangle(kSize, kSize))
        np.shape_world.push_back(centre + rotate(v, std::cos(turn), std::sin(turn)));
      np.id = kSide * r + c;
      append_particle(p, np, 2500.0, 0.01);
    }
  const double lo = -0.5 * kSize + 1e-5, hi = kPitch * (kSide - 1) + 0.5 * kSize - 1e-5;
  return World(DemParams{}, std::move(p), protocols::make_box_walls(lo, hi, lo, hi));
}

// Every contact appears in the views of exactly its two particles (each wall contact in its particle's),
// each view ascending and holding only the particle's own contacts. Returns the number of particles with
// at least one contact.
int check_coverage(const World& w) {
  const std::size_t n = w.particles().size_n();
  std::vector<int> seen(w.contacts().size(), 0), seen_walls(w.wall_contacts().size(), 0);
  int touching = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const ParticleContacts v = w.contacts_of(i);
    for (std::size_t q = 0; q < v.contacts.size(); ++q) {
      const Contact& c = w.contacts()[v.contacts[q]];
      EXPECT_TRUE(c.i == i || c.j == i) << i;
      if (q > 0) {
        EXPECT_LT(v.contacts[q - 1], v.contacts[q]) << i;
      }
      ++seen[v.contacts[q]];
    }
    for (std::uint32_t k = v.wall_begin; k < v.wall_end; ++k) {
      EXPECT_EQ(w.wall_contacts()[k].i, i);
      ++seen_walls[k];
    }
    touching += !v.contacts.empty() || v.wall_end > v.wall_begin;
  }
  for (int s : seen) EXPECT_EQ(s, 2);
  for (int s : seen_walls) EXPECT_EQ(s, 1);
  return touching;
}

bool same_bits(Vec2 a, Vec2 b) {
  return std::bit_cast<std::uint64_t>(a.x) == std::bit_cast<std::uint64_t>(b.x) &&
         std::bit_cast<std::uint64_t>(a.y) == std::bit_cast<std::uint64_t>(b.y);
}

}  // namespace

TEST(ContactView, EveryContactOnceForEachOfItsParticlesInTheSerialOrder) {
  World w = packed_world();
  for (int s = 0; s < 20; ++s) {
    w.step();
    ASSERT_EQ(check_coverage(w), 36) << "every particle should touch: the test would prove little";
    // The sums over each view, in its order, are the force the step summed for the particle.
    for (std::uint32_t i = 0; i < w.particles().size_n(); ++i) {
      const ParticleContacts v = w.contacts_of(i);
      Vec2 f{};
      for (const std::uint32_t k : v.contacts) {
        const Contact& c = w.contacts()[k];
        f += c.j == i ? c.force : -c.force;
      }
      for (std::uint32_t k = v.wall_begin; k < v.wall_end; ++k) f += w.wall_contacts()[k].force;
      ASSERT_TRUE(same_bits(f, w.particles().force[i])) << "step " << s << " particle " << i;
    }
  }
}

TEST(ContactView, FollowsASplitAndARestore) {
  World w = packed_world();
  w.step();
  check_coverage(w);
  // Split the particle with the most contacts: its contacts pass to the fragments, indices shift.
  std::uint32_t most = 0;
  for (std::uint32_t i = 0; i < w.particles().size_n(); ++i)
    if (w.contacts_of(i).contacts.size() > w.contacts_of(most).contacts.size()) most = i;
  const Particles& p = w.particles();
  auto cut = split_by_line(p.world(most), p.position[most], {1.0, 0.3});
  ASSERT_TRUE(cut);
  const Split split{most, cut->left, cut->right};
  w.apply_splits(std::span<const Split>(&split, 1));
  check_coverage(w);
  // A World rebuilt from its restart data has the same lists, and the view follows them.
  World copy(w.params(), w.particles(), w.walls());
  copy.restore(w.restart_data());
  EXPECT_EQ(copy.contacts().size(), w.contacts().size());
  EXPECT_EQ(check_coverage(copy), 37);
  copy.step();
  check_coverage(copy);
}
