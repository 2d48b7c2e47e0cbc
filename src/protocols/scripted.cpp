#include "protocols/scripted.hpp"

#include <string>

#include "core/error.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

namespace talus::protocols {

ScriptedTest::ScriptedTest(Case c)
    : case_(std::move(c)),
      world_(build_world(case_)),
      stepper_(case_, state_),
      h0_(box_height(world_.walls())) {}

double ScriptedTest::axial_strain() const {
  return h0_ > 0.0 ? (h0_ - box_height(world_.walls())) / h0_ : 0.0;
}

void ScriptedTest::reset_axial_strain() {
  h0_ = box_height(world_.walls());
}

void ScriptedTest::step(std::int64_t n) {
  for (std::int64_t k = 0; k < n; ++k) {
    stepper_.step(world_, breaks_, axial_strain());
    update_box_lengths(world_.walls());
    if (!stepper_.report(world_, breaks_, {"scripted"}))
      throw RunError(stepper_.finish(world_, "").stop_reason);
  }
}

}  // namespace talus::protocols
