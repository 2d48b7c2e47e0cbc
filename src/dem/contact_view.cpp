// World::contacts_of: the contact lists indexed by particle.
#include <algorithm>

#include "core/assert.hpp"
#include "dem/world.hpp"

namespace talus::dem {

void World::index_contacts() const {
  // A counting sort by particle of both lists, in list order: each particle's entries come out ascending.
  const std::size_t n = p_.size_n();
  ContactIndex& x = index_;
  x.by_particle_start.assign(n + 1, 0);
  x.wall_start.assign(n + 1, 0);
  for (const Contact& c : contacts_) {
    if (c.i < n) ++x.by_particle_start[c.i + 1];
    if (c.j < n) ++x.by_particle_start[c.j + 1];
  }
  for (std::size_t k = 0; k < wall_contacts_.size(); ++k) {
    const WallContact& c = wall_contacts_[k];
    // Sorted by particle id, hence by index: each particle's wall contacts are one run of the list.
    TALUS_ASSERT(k == 0 || wall_contacts_[k - 1].i <= c.i);
    if (c.i < n) ++x.wall_start[c.i + 1];
  }
  for (std::size_t i = 0; i < n; ++i) {
    x.by_particle_start[i + 1] += x.by_particle_start[i];
    x.wall_start[i + 1] += x.wall_start[i];
  }
  x.by_particle.resize(x.by_particle_start[n]);
  std::vector<std::uint32_t> fill(x.by_particle_start.begin(), x.by_particle_start.end() - 1);
  for (std::uint32_t k = 0; k < contacts_.size(); ++k) {
    const Contact& c = contacts_[k];
    if (c.i < n) x.by_particle[fill[c.i]++] = k;
    if (c.j < n) x.by_particle[fill[c.j]++] = k;
  }
  x.valid = true;
}

ParticleContacts World::contacts_of(std::uint32_t i) const {
  if (!index_.valid) index_contacts();
  const ContactIndex& x = index_;
  const std::uint32_t b = x.by_particle_start[i], e = x.by_particle_start[i + 1];
  return {{x.by_particle.data() + b, e - b}, x.wall_start[i], x.wall_start[i + 1]};
}

}  // namespace talus::dem
