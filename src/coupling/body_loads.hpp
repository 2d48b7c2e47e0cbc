#pragma once
// A particle's contacts as the loads of its FE model: each contact's point, force and zone in the
// particle's body frame (x_body = R(-theta) (x - x_i)), its particle contacts in the World's list order,
// then its wall contacts (the order build_load_case's stable sort sees).
#include <cstdint>
#include <vector>

#include "breakage/analyse.hpp"
#include "dem/world.hpp"

namespace talus::coupling {

// Appends particle i's loads to `out`.
void append_body_loads(const dem::World& world, std::uint32_t i, std::vector<breakage::ContactLoad>& out);

}  // namespace talus::coupling
