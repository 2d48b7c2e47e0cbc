#include "run_observer.hpp"

#include <fmt/format.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <sstream>

#include "analysis/grading.hpp"
#include "analysis/measure.hpp"
#include "analysis/rothenburg.hpp"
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
// The quasi-static gaps are taken past this axial strain (the first per cent is the transient of the
// boundary taking up the shear rate).
constexpr double kQuasiStaticFromStrain = 0.01;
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

CaseObserver::CaseObserver(const protocols::Case& c, const std::filesystem::path& out, const RunHooks& hooks,
                           const ObserverState* resume)
    : case_(c),
      out_(out),
      history_(open_history(out, resume)),
      breaks_(open_breaks(out, resume)),
      vtk_(out / "vtk"),
      meter_(c, hooks, resume ? resume->wall_time_s : 0.0),
      stop_requested_(hooks.stop_requested) {
  if (resume) {
    const ObserverState& r = *resume;
    vtk_.restore(r.snapshots);
    stage_ = last_stage_ = r.stage;
    last_info_ = {last_stage_, r.axial_rate, r.inertial_number};
    if (r.has_reference) ref_ = r.reference;
    if (r.has_motion_reference) motion_ref_ = r.motion_reference;
    sieves_.sizes_m = r.sieves_m;
    initial_grading_ = r.initial_grading;
    peak_ = r.peak;
    quasi_static_ = r.quasi_static;
    strain_ = r.strain;
    last_row_ = r.last_row;
    n_events_ = r.n_events;
    fragment_lifetimes_ = r.fragment_lifetimes;
    last_vtk_ = r.last_vtk;
    solid_area_initial_ = r.solid_area_initial;
  } else {
    breaks_.stream()
        << "step,axial_strain,parent_id,child_a_id,child_b_id,rat,ind,first_mode,first_sf,line_px,line_py,"
           "line_dx,line_dy,area_parent_m2,area_a_m2,area_b_m2,generation\n";
  }
  // A caller that polls for itself (the Python module) keeps its own signal handlers.
  if (!stop_requested_) {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
  }
}

double CaseObserver::wall_time_s() const {
  return meter_.elapsed_s();
}

void CaseObserver::on_checkpoint(const dem::World& w, const protocols::ProtocolState& st) {
  ObserverState s;
  s.history_bytes = history_.offset();
  s.breaks_bytes = breaks_.offset();
  s.snapshots = vtk_.records();
  s.stage = stage_;
  s.axial_rate = last_info_.axial_rate;
  s.inertial_number = last_info_.inertial_number;
  s.has_reference = ref_.has_value();
  if (ref_) s.reference = *ref_;
  s.sieves_m = sieves_.sizes_m;
  s.initial_grading = initial_grading_;
  s.peak = peak_;
  s.quasi_static = quasi_static_;
  s.strain = strain_;
  s.last_row = last_row_;
  s.n_events = n_events_;
  s.fragment_lifetimes = fragment_lifetimes_;
  s.last_vtk = last_vtk_;
  s.solid_area_initial = solid_area_initial_;
  s.wall_time_s = wall_time_s();
  s.has_motion_reference = motion_ref_.has_value();
  if (motion_ref_) s.motion_reference = *motion_ref_;
  io::write_checkpoint(out_, io::make_checkpoint(w, st, encode_observer_state(s)));
}

bool CaseObserver::stop_requested() {
  return stop_requested_ ? stop_requested_() : g_stop != 0;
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
    const analysis::MainStress main = case_.test.servo_stress == protocols::ServoStress::kInternal
                                          ? analysis::MainStress::kInternal
                                          : analysis::MainStress::kBoundary;
    add_sample_columns(w, o, loading ? &*ref_ : nullptr, r, main);
    if (case_.test.kind == protocols::TestKind::kCompression) {
      analysis::add_box_columns(w, ref_ ? ref_->width : o.width, ref_ ? ref_->height : o.height, r);
    }
  }
  add_grading_columns(w, r);
  if (loading) record_loading_row(w, info, r);
  history_.write(r);
  last_row_ = w.step_count();
  peak_.breakage_percent = r[Col::kBreakagePercent].value_or(0.0);
  peak_.marsal_bg = r[Col::kMarsalBg].value_or(0.0);
}

// The snapshot at the peak of sin phi so far (vtk/particles_peak.vtp, contacts_peak.vtp and peak.json with
// its step and strain), rewritten at every row that raises the peak: at the end of the run it is the state
// at the true peak of the history, not the nearest periodic snapshot.
void CaseObserver::write_peak_snapshot(const dem::World& w, double sin_phi) {
  std::filesystem::create_directories(out_ / "vtk");
  const io::SnapshotInfo info = snapshot_info(w);
  const analysis::ParticleMotion motion = motion_now(w);
  io::write_file_atomic(out_ / "vtk" / "particles_peak.vtp", io::particles_vtp(w, info, &motion));
  io::write_file_atomic(out_ / "vtk" / "contacts_peak.vtp", io::contacts_vtp(w, info));
  io::write_file_atomic(out_ / "vtk" / "peak.json",
                        fmt::format("{{\n  \"step\": {},\n  \"axial_strain\": {},\n  \"sin_phi\": {}\n}}\n",
                                    w.step_count(), io::format_double(strain_), io::format_double(sin_phi)));
}

// The stage of the snapshot of the current state and, in the loading stage, its axial strain (the
// history's definition: from the sample's height at the start of the stage).
io::SnapshotInfo CaseObserver::snapshot_info(const dem::World& w) const {
  io::SnapshotInfo info{stage_, is_loading_stage(stage_) && ref_.has_value(), 0.0};
  if (info.loading && ref_->height > 0.0)
    info.axial_strain = (ref_->height - analysis::sample_outline(w).height) / ref_->height;
  return info;
}

analysis::ParticleMotion CaseObserver::motion_now(const dem::World& w) const {
  return analysis::motion_since(motion_ref_ ? *motion_ref_ : analysis::MotionReference{}, w.particles());
}

void CaseObserver::write_snapshot(const dem::World& w) {
  const analysis::ParticleMotion motion = motion_now(w);
  vtk_.write(w, snapshot_info(w), &motion);
  last_vtk_ = w.step_count();
}

// The peak figures and the quasi-static record of a row of the loading stage, and its effective inertial
// number: the boundary's true axial rate times the inertial time of the masses integrated now.
void CaseObserver::record_loading_row(const dem::World& w, const protocols::StepInfo& info,
                                      analysis::HistoryRow& r) {
  using analysis::Col;
  peak_.inertial_number = info.inertial_number;
  peak_.axial_rate = info.axial_rate;
  strain_ = r[Col::kAxialStrain].value_or(0.0);
  if (peak_.void_ratio_start < 0.0 && r[Col::kVoidRatio]) {
    peak_.void_ratio_start = *r[Col::kVoidRatio];
    peak_.specific_volume_start = r[Col::kSpecificVolume].value_or(0.0);
    peak_.breakage_percent_start = r[Col::kBreakagePercent].value_or(0.0);
    peak_.marsal_bg_start = r[Col::kMarsalBg].value_or(0.0);
  }
  const double sp = r[Col::kSinPhi].value_or(0.0);
  if (sp > peak_.sin_phi_max) {
    peak_.sin_phi_max = sp;
    peak_.axial_strain_at_phi_max = strain_;
    write_peak_snapshot(w, sp);
  }
  peak_.sin_phi_max_internal = std::max(peak_.sin_phi_max_internal, r[Col::kSinPhiInternal].value_or(-1.0));
  peak_.sin_phi_max_boundary = std::max(peak_.sin_phi_max_boundary, r[Col::kSinPhiBoundary].value_or(-1.0));
  peak_.q_max = std::max(peak_.q_max, r[Col::kQ].value_or(0.0));
  const double sc = case_.test.confining_pressure;
  if (case_.test.kind != protocols::TestKind::kBiaxial || !(sc > 0.0)) return;
  const double rate = info.axial_rate / std::max(1.0 - strain_, 1e-9);
  const double inertial = rate * analysis::inertial_time(w.particles(), w.params().thickness, sc);
  r[Col::kInertialNumber] = inertial;
  QuasiStaticRecord& q = quasi_static_;
  q.inertial_number_max = std::max(q.inertial_number_max, inertial);
  q.inertial_number_sum += inertial;
  ++q.rows;
  if (strain_ > kQuasiStaticFromStrain && r[Col::kSxxInternal] && r[Col::kSxxBoundary]) {
    q.target_gaps.push_back((*r[Col::kSxxInternal] - sc) / sc);
    q.boundary_gaps.push_back((*r[Col::kSxxInternal] - *r[Col::kSxxBoundary]) / sc);
  }
}

void CaseObserver::on_step(const dem::World& w, const protocols::StepInfo& info) {
  const std::int64_t s = w.step_count();
  if (last_row_ < 0) {
    for (double a : w.particles().area) solid_area_initial_ += a;
    // The sieve series covers the original sample down to the comminution limit (docs/method.md).
    sieves_ = analysis::default_sieves(w.particles().size, case_.breakage.min_fragment_size);
    initial_grading_ = analysis::grading_curve(
        analysis::sieve_particles(sieves_, w.particles(), w.params().thickness, case_.dem.density));
    io::write_file_atomic(out_ / "psd_initial.csv", grading_csv(initial_grading_));
  }
  // A row at every output interval and at the first step of every stage; a snapshot at the start of
  // every stage too (the pictures of the start of shear need one).
  const bool new_stage = info.stage != stage_;
  // The particles' displacements and rotations are measured from the start of the loading stage.
  if (is_loading_stage(info.stage) && (new_stage || !motion_ref_))
    motion_ref_ = analysis::motion_reference(w.particles());
  // In the loading stage also a row at every output.every_strain of axial strain (strain_ is the last
  // row's), so that every confining pressure gets curves of the same resolution.
  const double every_strain = case_.output.every_strain;
  const bool strain_due = is_loading_stage(info.stage) && info.axial_strain >= 0.0 &&
                          std::floor(info.axial_strain / every_strain) > std::floor(strain_ / every_strain);
  if (last_row_ < 0 || new_stage || s % case_.output.every == 0 || strain_due) row(w, info);
  if (last_vtk_ < 0 || new_stage || (case_.output.vtk_every > 0 && s % case_.output.vtk_every == 0))
    write_snapshot(w);
  last_info_ = info;
  meter_.on_step(w, info, strain_, n_events_);
}

void CaseObserver::on_breaks(const dem::World& w, const std::vector<protocols::BreakEvent>& events) {
  if (motion_ref_) {
    for (const protocols::BreakEvent& e : events)
      analysis::inherit_reference(*motion_ref_, w.particles(), e.parent_id, e.parent_angle, e.child_a_id,
                                  e.child_b_id);
  }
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
    if (e.generation > 0) fragment_lifetimes_.push_back(e.step - e.parent_birth_step);
  }
  n_events_ += static_cast<std::int64_t>(events.size());
}

void CaseObserver::finish(const dem::World& w) {
  if (last_row_ != w.step_count()) row(w, last_info_);
  breaks_.commit();
  if (last_vtk_ != w.step_count()) write_snapshot(w);
  history_.commit();
  const analysis::GradingCurve final_grading = analysis::grading_curve(
      analysis::sieve_particles(sieves_, w.particles(), w.params().thickness, case_.dem.density));
  io::write_file_atomic(out_ / "psd_final.csv", grading_csv(final_grading));
  meter_.on_step(w, last_info_, strain_, n_events_, true);
  meter_.finish();
}

}  // namespace talus::app
