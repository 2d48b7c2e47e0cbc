#include "run_observer.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>

#include "analysis/measure.hpp"
#include "protocols/box.hpp"

namespace talus::app {
namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}
}  // namespace

CaseObserver::CaseObserver(const protocols::Case& c, const std::filesystem::path& out, bool quiet)
    : case_(c),
      history_(out / "history.csv"),
      breaks_(out / "breaks.csv"),
      vtk_(out / "vtk"),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0) {
  start_ = last_progress_ = std::chrono::steady_clock::now();
  breaks_.stream()
      << "step,axial_strain,parent_id,child_a_id,child_b_id,rat,ind,first_mode,first_sf,line_px,line_py,"
         "line_dx,line_dy,area_parent_m2,area_a_m2,area_b_m2,generation\n";
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool CaseObserver::stop_requested() {
  return g_stop != 0;
}

void CaseObserver::row(const dem::World& w, std::string_view stage) {
  // Strains are measured from the state at the start of the loading stage (after any compaction).
  if (last_row_ < 0 || (stage != stage_ && stage == "compression")) {
    w0_ = protocols::box_width(w.walls());
    h0_ = protocols::box_height(w.walls());
  }
  stage_ = std::string(stage);
  analysis::HistoryRow r = analysis::basic_row(w, stage);
  if (case_.breakage.enabled) analysis::add_breakage_columns(w, case_.sample.n_particles, n_events_, r);
  if (case_.test.kind == protocols::TestKind::kCompression) analysis::add_box_columns(w, w0_, h0_, r);
  history_.write(r);
  last_row_ = w.step_count();
}

void CaseObserver::on_step(const dem::World& w, std::string_view stage) {
  const std::int64_t s = w.step_count();
  if (last_row_ < 0 || s % case_.output.every == 0) row(w, stage);
  if (last_vtk_ < 0 || (case_.output.vtk_every > 0 && s % case_.output.vtk_every == 0)) {
    vtk_.write(w);
    last_vtk_ = s;
  }
  progress(w, stage, false);
}

void CaseObserver::on_breaks(const dem::World&, const std::vector<protocols::BreakEvent>& events) {
  auto& out = breaks_.stream();
  using io::format_double;
  for (const protocols::BreakEvent& e : events) {
    out << e.step << ',' << format_double(e.axial_strain) << ',' << e.parent_id << ',' << e.child_a_id << ','
        << e.child_b_id << ',' << format_double(e.rat) << ',' << format_double(e.ind) << ','
        << breakage::to_string(e.first_mode) << ',' << format_double(e.first_sf) << ','
        << format_double(e.line_point.x) << ',' << format_double(e.line_point.y) << ','
        << format_double(e.line_direction.x) << ',' << format_double(e.line_direction.y) << ','
        << format_double(e.area_parent) << ',' << format_double(e.area_a) << ',' << format_double(e.area_b)
        << ',' << e.generation << '\n';
  }
  n_events_ += static_cast<std::int64_t>(events.size());
}

void CaseObserver::finish(const dem::World& w, std::string_view stage) {
  if (last_row_ != w.step_count()) row(w, stage);
  breaks_.commit();
  if (last_vtk_ != w.step_count()) vtk_.write(w);
  history_.commit();
  progress(w, stage, true);
  if (!quiet_ && tty_) std::fputc('\n', stderr);
}

void CaseObserver::progress(const dem::World& w, std::string_view stage, bool force) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_progress_).count();
  if (!force && since < (tty_ ? 0.25 : 5.0)) return;
  last_progress_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(w.step_count()) / elapsed : 0.0;
  const auto stats = w.stats();
  const std::string line =
      fmt::format("{:<12} step {:>9}  t {:.4e} s  particles {:>5}  Ek {:.3e} J  {:.0f} steps/s", stage,
                  w.step_count(), w.time(), w.particles().size_n(), stats.kinetic_energy, rate);
  std::fprintf(stderr, tty_ ? "\r%s" : "%s\n", line.c_str());
}

}  // namespace talus::app
