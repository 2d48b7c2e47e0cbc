#pragma once
// The breakage configuration of a DEM run (docs/fem.md): the criterion, the particles' FE
// model and the rules of the split. Plain data, free of Eigen, so that case descriptions can hold it.
#include <array>
#include <cstdint>

#include "breakage/params.hpp"
#include "fem/options.hpp"

namespace talus::coupling {

// fragment_settle_steps' value for "one contact period of the fragment" (the default).
inline constexpr std::int64_t kSettleOneContactPeriod = -1;

struct BreakageConfig {
  bool enabled = false;
  breakage::BreakageParams params;    // rock strength, support mode, criterion and thresholds
  fem::BodyModelOptions model;        // elements per particle, plane strain/stress, E, nu
  std::int64_t check_every = 1;       // steps between checks (the reference checks every step)
  double min_fragment_size = 0.0005;  // comminution limit: smallest min Feret width of a fragment, m
  int max_vertices = 24;              // a fragment with more vertices vetoes the split
  int min_contacts = 2;               // particles with fewer contacts are not analysed
  // Steps a fragment is integrated after its birth before it is first analysed (docs/fem.md): it inherits
  // its parent's overlaps, so the load that broke the parent needs time to be carried away. >= 0: that many
  // steps (0 and 1: from the next check on); kSettleOneContactPeriod: one contact period of the fragment
  // (contact_period_steps, crusher.hpp).
  std::int64_t fragment_settle_steps = kSettleOneContactPeriod;
  // The biaxial stages the check runs in, by index (compaction, relaxation, confining, shear): the
  // reference checks "in each time step of the DEM analysis".
  std::array<bool, 4> stages = {false, false, true, true};
};

}  // namespace talus::coupling
