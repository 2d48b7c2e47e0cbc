#include "progress_estimate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace talus::app {

double steps_to_target(const StageMeasure& m) {
  const double gap = m.target - m.value;
  if (gap == 0.0) return 0.0;
  if (m.per_step == 0.0) return -1.0;
  const double steps = gap / m.per_step;
  return steps >= 0.0 ? steps : -1.0;
}

namespace {

using protocols::TestKind;

// The loading stage's steps for the axial strain still to go, at rate x dt per step.
StageOutlook loading_prior(std::string name, const protocols::Case& c, const RunMeasurements& m) {
  const double per_step = m.shear_rate * m.dt;
  const double left = std::max(c.test.axial_strain_max - std::max(m.axial_strain, 0.0), 0.0);
  return {std::move(name), per_step > 0.0 ? left / per_step : 0.0, per_step > 0.0, c.breakage.enabled};
}

// The current stage with a measure: at its recent pace, or the prior while it has none.
StageOutlook measured(StageOutlook prior, const RunMeasurements& m) {
  const double left = steps_to_target(m.measure);
  if (left >= 0.0) {
    prior.steps_left = left;
    prior.known = true;
  }
  return prior;
}

// A compaction closing in toward the dense state; once the volume is there (or stops falling while below
// it) only the servo's settling is left, which is not predicted.
StageOutlook compaction(const RunMeasurements& m, bool current) {
  StageOutlook s{"compaction", 0.0, false, false};
  if (!current) return s;
  if (m.measure.value <= m.measure.target) {
    s.known = true;
    return s;
  }
  return measured(s, m);
}

std::vector<StageOutlook> biaxial(const protocols::Case& c, const RunMeasurements& m) {
  const bool breaks = c.breakage.enabled;
  const std::vector<std::string_view> order = {"compaction", "relaxation", "confining", "shear"};
  const auto at = std::find(order.begin(), order.end(), m.stage);
  const std::size_t current = at == order.end() ? 0 : static_cast<std::size_t>(at - order.begin());
  const double steps = static_cast<double>(m.stage_steps);
  const double confining_steps = 2.0 * static_cast<double>(c.test.hold_steps);
  std::vector<StageOutlook> out;
  for (std::size_t k = current; k < order.size(); ++k) {
    const bool now = k == current;
    if (k == 0) out.push_back(compaction(m, now));
    if (k == 1) out.push_back({"relaxation", std::max(kRelaxationSteps - (now ? steps : 0.0), 0.0)});
    if (k == 2) {
      out.push_back({"confining", std::max(confining_steps - (now ? steps : 0.0), 0.0), true,
                     breaks && c.breakage.stages[2]});
    }
    if (k == 3) out.push_back(now ? measured(loading_prior("shear", c, m), m) : loading_prior("shear", c, m));
  }
  return out;
}

std::vector<StageOutlook> compression(const protocols::Case& c, const RunMeasurements& m) {
  std::vector<StageOutlook> out;
  if (m.stage == "compaction") out.push_back(compaction(m, true));
  StageOutlook load = loading_prior("compression", c, m);
  out.push_back(m.stage == "compression" ? measured(load, m) : load);
  return out;
}

std::vector<StageOutlook> deposition(const protocols::Case& c, const RunMeasurements& m) {
  StageOutlook s = measured({"deposition", 0.0, false, c.breakage.enabled}, m);
  const double to_min = static_cast<double>(c.test.min_steps - m.step);
  if (s.known) s.steps_left = std::max(s.steps_left, to_min);
  return {s};
}

}  // namespace

std::vector<StageOutlook> stage_outlook(const protocols::Case& c, const RunMeasurements& m) {
  switch (c.test.kind) {
    case TestKind::kBiaxial:
      return biaxial(c, m);
    case TestKind::kCompression:
      return compression(c, m);
    case TestKind::kDeposition:
      return deposition(c, m);
  }
  return {};
}

ProgressEstimate estimate_progress(std::int64_t step, std::span<const StageOutlook> stages, double rate,
                                   std::int64_t max_steps) {
  ProgressEstimate e;
  double left = 0.0;
  for (const StageOutlook& s : stages) {
    if (!s.known) return e;
    left += s.steps_left;
  }
  const double done = static_cast<double>(step);
  if (max_steps > 0) left = std::clamp(static_cast<double>(max_steps) - done, 0.0, left);
  e.known = true;
  e.percent = done + left > 0.0 ? 100.0 * done / (done + left) : 100.0;
  if (rate <= 0.0 && left > 0.0) return e;
  e.eta_known = true;
  e.eta_s = left > 0.0 ? left / rate : 0.0;
  const bool now_checks = !stages.empty() && stages.front().checks_breakage;
  for (const StageOutlook& s : stages)
    e.eta_lower_bound = e.eta_lower_bound || (s.checks_breakage && !now_checks);
  return e;
}

double current_rate(std::span<const ProgressSample> window, std::int64_t stage) {
  auto first = window.begin();
  while (first != window.end() && first->stage != stage) ++first;
  if (window.end() - first < 2) first = window.begin();
  if (window.end() - first < 2) return 0.0;
  const ProgressSample& a = *first;
  const ProgressSample& b = window.back();
  return b.t > a.t ? static_cast<double>(b.step - a.step) / (b.t - a.t) : 0.0;
}

std::string format_duration(double seconds) {
  const auto s = static_cast<std::int64_t>(std::llround(std::max(seconds, 0.0)));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

}  // namespace talus::app
