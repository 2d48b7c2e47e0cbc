#include "progress_meter.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "analysis/rothenburg.hpp"
#include "analysis/sample.hpp"

namespace talus::app {
namespace {
// The rate and the paces of the stage measures are taken over this many seconds: long enough to smooth the
// step-to-step cost of the breakage checks, short enough to follow a stage that slows down as it breaks.
constexpr double kWindow = 10.0;
constexpr double kSampleEvery = 0.25;  // s
}  // namespace

ProgressMeter::ProgressMeter(const protocols::Case& c, const RunHooks& hooks, double wall_before)
    : case_(c),
      quiet_(hooks.quiet),
      on_progress_(hooks.on_progress),
      tty_(isatty(STDERR_FILENO) != 0),
      wall_before_(wall_before),
      start_(std::chrono::steady_clock::now()) {}

double ProgressMeter::elapsed_s() const {
  return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

StageMeasure ProgressMeter::measure(const dem::World& w, const protocols::StepInfo& info,
                                    double strain) const {
  const std::string_view s = info.stage;
  if (s == "compaction") {
    double solid = 0.0;
    for (double a : w.particles().area) solid += a;
    const double area = analysis::sample_outline(w).area;
    return {solid > 0.0 ? area / solid : 0.0, kDenseSpecificVolume};
  }
  if (s == "shear" || s == "compression")
    return {info.axial_strain >= 0.0 ? info.axial_strain : strain, case_.test.axial_strain_max};
  if (s == "deposition") {
    const double ke = w.stats().kinetic_energy;
    const double target = case_.test.settle_ratio * peak_kinetic_energy_;
    if (ke > 0.0 && target > 0.0) return {std::log(ke), std::log(target)};
  }
  return {};
}

// The loading stage's axial strain rate: the protocol's once it runs, before that the one it will take
// (biaxial: test.strain_rate, or the rate of the target inertial number at the confining pressure, as the
// protocol computes it at the start of the confining stage).
RunMeasurements ProgressMeter::measurements(const dem::World& w, const protocols::StepInfo& info,
                                            double strain) const {
  const protocols::TestParams& t = case_.test;
  RunMeasurements m;
  m.stage = info.stage;
  m.step = w.step_count();
  m.stage_steps = w.step_count() - stage_first_step_;
  m.dt = w.dt();
  m.axial_strain = info.axial_strain >= 0.0 ? info.axial_strain : strain;
  if (info.axial_rate > 0.0) {
    m.shear_rate = info.axial_rate;
  } else if (t.strain_rate > 0.0) {
    m.shear_rate = t.strain_rate;
  } else if (t.kind == protocols::TestKind::kBiaxial) {
    const double ti = analysis::inertial_time(w.particles(), case_.dem.thickness, t.confining_pressure);
    m.shear_rate = ti > 0.0 ? t.inertial_number / ti : 0.0;
  }
  m.measure = measure(w, info, strain);
  // The pace of the measure over the window's samples of this stage.
  for (const ProgressSample& s : window_) {
    if (s.stage != stage_seq_ || s.step >= m.step) continue;
    m.measure.per_step = (m.measure.value - s.measure) / static_cast<double>(m.step - s.step);
    break;
  }
  return m;
}

void ProgressMeter::on_step(const dem::World& w, const protocols::StepInfo& info, double strain,
                            std::int64_t n_events, bool force) {
  if (quiet_ && !on_progress_) return;
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (info.stage != stage_) {
    stage_ = std::string(info.stage);
    ++stage_seq_;
    stage_first_step_ = w.step_count();
    peak_kinetic_energy_ = 0.0;
  }
  const bool sample_due = last_sample_ < 0.0 || now - last_sample_ >= kSampleEvery;
  if (!sample_due && !force) return;
  if (info.stage == "deposition")
    peak_kinetic_energy_ = std::max(peak_kinetic_energy_, w.stats().kinetic_energy);
  if (sample_due) {
    last_sample_ = now;
    window_.push_back({now, w.step_count(), stage_seq_, measure(w, info, strain).value});
    while (window_.size() > 2 && now - window_.front().t > kWindow) window_.erase(window_.begin());
  }
  if (on_progress_) report(w, info, strain, n_events);
  if (quiet_) return;
  if (!force && last_print_ >= 0.0 && now - last_print_ < (tty_ ? kSampleEvery : 5.0)) return;
  if (!force && last_print_ < 0.0 && !tty_ && now < 5.0) return;
  last_print_ = now;
  const std::string text = line(w, info, strain, n_events);
  std::fprintf(stderr, tty_ ? "\r%-120s" : "%s\n", text.c_str());
}

std::string ProgressMeter::line(const dem::World& w, const protocols::StepInfo& info, double strain,
                                std::int64_t n_events) const {
  const RunMeasurements m = measurements(w, info, strain);
  const std::vector<StageOutlook> stages = stage_outlook(case_, m);
  const double r = current_rate(window_, stage_seq_);
  const ProgressEstimate e = estimate_progress(m.step, stages, r, case_.test.max_steps);
  std::string out = fmt::format("{:<11} {:>5}  step {:>9}", info.stage,
                                e.known ? fmt::format("{:.0f} %", std::floor(e.percent)) : "", m.step);
  if (info.stage == "shear" || info.stage == "compression")
    out += fmt::format("  strain {:.2f} %", 100.0 * std::max(m.axial_strain, 0.0));
  out += fmt::format("  particles {:>5}  breaks {:>5}  {:.0f} steps/s  elapsed {}", w.particles().size_n(),
                     n_events, r, format_duration(elapsed_s()));
  if (e.known && e.eta_known)
    out += fmt::format("  ETA {}{}", e.eta_lower_bound ? "> " : "", format_duration(e.eta_s));
  return out;
}

// The progress line's figures to the hooks' callback.
void ProgressMeter::report(const dem::World& w, const protocols::StepInfo& info, double strain,
                           std::int64_t n_events) const {
  const bool loading = info.stage == "shear" || info.stage == "compression";
  const double loading_strain = info.axial_strain >= 0.0 ? info.axial_strain : strain;
  on_progress_({info.stage, w.step_count(), loading ? loading_strain : std::nan(""), w.particles().size_n(),
                n_events});
}

void ProgressMeter::finish() {
  if (!quiet_ && tty_) std::fputc('\n', stderr);
}

}  // namespace talus::app
