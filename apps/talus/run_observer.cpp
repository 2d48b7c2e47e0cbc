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
      vtk_(out / "vtk"),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0) {
  start_ = last_progress_ = std::chrono::steady_clock::now();
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

bool CaseObserver::stop_requested() {
  return g_stop != 0;
}

void CaseObserver::row(const dem::World& w, std::string_view stage) {
  if (last_row_ < 0) {
    w0_ = protocols::box_width(w.walls());
    h0_ = protocols::box_height(w.walls());
  }
  analysis::HistoryRow r = analysis::basic_row(w, stage);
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

void CaseObserver::finish(const dem::World& w, std::string_view stage) {
  if (last_row_ != w.step_count()) row(w, stage);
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
