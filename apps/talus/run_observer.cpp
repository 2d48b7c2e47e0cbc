#include "run_observer.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <sstream>

#include "analysis/grading.hpp"
#include "analysis/measure.hpp"
#include "io/binary.hpp"
#include "io/checkpoint.hpp"
#include "io/files.hpp"

namespace talus::app {
namespace {
volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_signal(int) {
  g_stop = 1;
}

// The stage strains are measured from: the loading stage of each protocol (INTERFACE.md: the shear stage
// of a biaxial test).
bool is_loading_stage(std::string_view s) {
  return s == "shear" || s == "compression";
}
}  // namespace

std::string grading_csv(const analysis::GradingCurve& g) {
  std::ostringstream os;
  os << "sieve_size_m,percent_passing\n";
  for (std::size_t k = 0; k < g.sieve_size_m.size(); ++k)
    os << io::format_double(g.sieve_size_m[k]) << ',' << io::format_double(g.percent_passing[k]) << '\n';
  return os.str();
}

std::string encode_observer_state(const ObserverState& s) {
  io::BinaryWriter w;
  w.put_fields(s);
  return w.bytes();
}

ObserverState decode_observer_state(const std::string& bytes) {
  io::BinaryReader r(bytes.data(), bytes.size(), "checkpoint (observer)");
  ObserverState s;
  r.get_fields(s);
  return s;
}

namespace {
io::HistoryWriter open_history(const std::filesystem::path& out, const ObserverState* resume) {
  return resume ? io::HistoryWriter(out / "history.csv", resume->history_bytes)
                : io::HistoryWriter(out / "history.csv");
}
io::AtomicStream open_breaks(const std::filesystem::path& out, const ObserverState* resume) {
  return resume ? io::AtomicStream(out / "breaks.csv", resume->breaks_bytes)
                : io::AtomicStream(out / "breaks.csv");
}
}  // namespace

CaseObserver::CaseObserver(const protocols::Case& c, const std::filesystem::path& out, bool quiet,
                           const ObserverState* resume)
    : case_(c),
      out_(out),
      history_(open_history(out, resume)),
      breaks_(open_breaks(out, resume)),
      vtk_(out / "vtk"),
      quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0) {
  start_ = stage_start_ = last_progress_ = std::chrono::steady_clock::now();
  if (resume) {
    const ObserverState& r = *resume;
    vtk_.restore(r.vtk_times);
    stage_ = last_stage_ = r.stage;
    last_info_ = {last_stage_, r.axial_rate, r.inertial_number};
    if (r.has_reference) ref_ = r.reference;
    sieves_.sizes_m = r.sieves_m;
    initial_grading_ = r.initial_grading;
    peak_ = r.peak;
    strain_ = r.strain;
    last_row_ = r.last_row;
    n_events_ = r.n_events;
    last_vtk_ = r.last_vtk;
    solid_area_initial_ = r.solid_area_initial;
    wall_before_ = r.wall_time_s;
  } else {
    breaks_.stream()
        << "step,axial_strain,parent_id,child_a_id,child_b_id,rat,ind,first_mode,first_sf,line_px,line_py,"
           "line_dx,line_dy,area_parent_m2,area_a_m2,area_b_m2,generation\n";
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

double CaseObserver::wall_time_s() const {
  return wall_before_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void CaseObserver::on_checkpoint(const dem::World& w, const protocols::ProtocolState& st) {
  ObserverState s;
  s.history_bytes = history_.offset();
  s.breaks_bytes = breaks_.offset();
  s.vtk_times = vtk_.times();
  s.stage = stage_;
  s.axial_rate = last_info_.axial_rate;
  s.inertial_number = last_info_.inertial_number;
  s.has_reference = ref_.has_value();
  if (ref_) s.reference = *ref_;
  s.sieves_m = sieves_.sizes_m;
  s.initial_grading = initial_grading_;
  s.peak = peak_;
  s.strain = strain_;
  s.last_row = last_row_;
  s.n_events = n_events_;
  s.last_vtk = last_vtk_;
  s.solid_area_initial = solid_area_initial_;
  s.wall_time_s = wall_time_s();
  io::write_checkpoint(out_, io::make_checkpoint(w, st, encode_observer_state(s)));
}

bool CaseObserver::stop_requested() {
  return g_stop != 0;
}

void CaseObserver::add_grading_columns(const dem::World& w, analysis::HistoryRow& r) {
  const double t = w.params().thickness;
  const double rho = case_.dem.density;
  const analysis::GradingCurve now =
      analysis::grading_curve(analysis::sieve_particles(sieves_, w.particles(), t, rho));
  r[analysis::Col::kMarsalBg] = analysis::marsal_bg(initial_grading_, now);
  r[analysis::Col::kHardinBr] = analysis::hardin_br(initial_grading_, now).br;
  r[analysis::Col::kEinavBr] = analysis::einav_br(initial_grading_, now).br;
}

void CaseObserver::row(const dem::World& w, const protocols::StepInfo& info) {
  using analysis::Col;
  const bool loading = is_loading_stage(info.stage);
  const bool new_stage = info.stage != stage_;
  stage_ = std::string(info.stage);
  analysis::HistoryRow r = analysis::basic_row(w, info.stage);
  if (case_.breakage.enabled) analysis::add_breakage_columns(w, case_.sample.n_particles, n_events_, r);
  if (case_.test.kind != protocols::TestKind::kDeposition) {
    const analysis::SampleOutline o = analysis::sample_outline(w);
    // Strains are measured from the state at the start of the loading stage.
    if (loading && (new_stage || !ref_)) ref_ = analysis::SampleReference{o.width, o.height, o.area};
    add_sample_columns(w, o, loading ? &*ref_ : nullptr, r);
    if (case_.test.kind == protocols::TestKind::kCompression) {
      analysis::add_box_columns(w, ref_ ? ref_->width : o.width, ref_ ? ref_->height : o.height, r);
    }
  }
  if (info.inertial_number >= 0.0) r[Col::kInertialNumber] = info.inertial_number;
  add_grading_columns(w, r);
  history_.write(r);
  last_row_ = w.step_count();
  if (loading) {
    peak_.inertial_number = info.inertial_number;
    peak_.axial_rate = info.axial_rate;
    strain_ = r[Col::kAxialStrain].value_or(0.0);
    const double sp = r[Col::kSinPhi].value_or(0.0);
    if (sp > peak_.sin_phi_max) {
      peak_.sin_phi_max = sp;
      peak_.axial_strain_at_phi_max = strain_;
    }
    peak_.q_max = std::max(peak_.q_max, r[Col::kQ].value_or(0.0));
  }
  peak_.breakage_percent = r[Col::kBreakagePercent].value_or(0.0);
  peak_.marsal_bg = r[Col::kMarsalBg].value_or(0.0);
}

void CaseObserver::on_step(const dem::World& w, const protocols::StepInfo& info) {
  const std::int64_t s = w.step_count();
  if (last_row_ < 0) {
    for (double a : w.particles().area) solid_area_initial_ += a;
    // The sieve series covers the original sample down to the comminution limit (METHOD.md 4).
    sieves_ = analysis::default_sieves(w.particles().size, case_.breakage.min_fragment_size);
    initial_grading_ = analysis::grading_curve(
        analysis::sieve_particles(sieves_, w.particles(), w.params().thickness, case_.dem.density));
    io::write_file_atomic(out_ / "psd_initial.csv", grading_csv(initial_grading_));
  }
  // A row at every output interval and at the first step of every stage; a snapshot at the start of
  // every stage too (the pictures of the start of shear need one).
  const bool new_stage = info.stage != stage_;
  if (new_stage) stage_start_ = std::chrono::steady_clock::now();
  if (last_row_ < 0 || new_stage || s % case_.output.every == 0) row(w, info);
  if (last_vtk_ < 0 || new_stage || (case_.output.vtk_every > 0 && s % case_.output.vtk_every == 0)) {
    vtk_.write(w);
    last_vtk_ = s;
  }
  last_info_ = info;
  progress(w, false);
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

void CaseObserver::finish(const dem::World& w) {
  if (last_row_ != w.step_count()) row(w, last_info_);
  breaks_.commit();
  if (last_vtk_ != w.step_count()) vtk_.write(w);
  history_.commit();
  const analysis::GradingCurve final_grading = analysis::grading_curve(
      analysis::sieve_particles(sieves_, w.particles(), w.params().thickness, case_.dem.density));
  io::write_file_atomic(out_ / "psd_final.csv", grading_csv(final_grading));
  progress(w, true);
  if (!quiet_ && tty_) std::fputc('\n', stderr);
}

void CaseObserver::progress(const dem::World& w, bool force) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_progress_).count();
  if (!force && since < (tty_ ? 0.25 : 5.0)) return;
  last_progress_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(w.step_count()) / elapsed : 0.0;
  std::string line = fmt::format("{:<11} step {:>9}  particles {:>5}  breaks {:>5}  {:.0f} steps/s",
                                 last_info_.stage, w.step_count(), w.particles().size_n(), n_events_, rate);
  if (is_loading_stage(last_info_.stage)) {
    // ETA from the strain reached so far in this stage (the loading stage runs at a constant rate).
    const double in_stage = std::chrono::duration<double>(now - stage_start_).count();
    const double frac = strain_ / case_.test.axial_strain_max;
    line += fmt::format("  strain {:.2f} %", 100.0 * strain_);
    if (frac > 0.01) line += fmt::format("  ETA {:.0f} s", std::max(0.0, in_stage * (1.0 - frac) / frac));
  }
  std::fprintf(stderr, tty_ ? "\r%-110s" : "%s\n", line.c_str());
}

}  // namespace talus::app
