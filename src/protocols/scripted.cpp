#include "protocols/scripted.hpp"

#include <string>

#include "core/error.hpp"
#include "dem/health.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

namespace talus::protocols {
namespace {
constexpr std::int64_t kHealthEvery = 50;  // steps, as protocols/stepper.hpp
}  // namespace

ScriptedTest::ScriptedTest(Case c) : case_(std::move(c)), world_(build_world(case_)) {
  if (case_.breakage.enabled) crusher_ = std::make_unique<coupling::Crusher>(case_.breakage);
  h0_ = box_height(world_.walls());
}

double ScriptedTest::axial_strain() const {
  return h0_ > 0.0 ? (h0_ - box_height(world_.walls())) / h0_ : 0.0;
}

void ScriptedTest::reset_axial_strain() {
  h0_ = box_height(world_.walls());
}

void ScriptedTest::step(std::int64_t n) {
  for (std::int64_t k = 0; k < n; ++k) {
    world_.step();
    update_box_lengths(world_.walls());
    if (breakage_on() && world_.step_count() % case_.breakage.check_every == 0) {
      const std::vector<coupling::BreakEvent> events = crusher_->check(world_, axial_strain());
      breaks_.insert(breaks_.end(), events.begin(), events.end());
    }
    if (world_.step_count() % kHealthEvery == 0) {
      if (auto issue = dem::check_health(world_))
        throw RunError("step " + std::to_string(issue->step) + ": " + issue->what);
    }
  }
}

}  // namespace talus::protocols
