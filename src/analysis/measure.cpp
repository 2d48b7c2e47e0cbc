#include "analysis/measure.hpp"

#include "analysis/breakage_factors.hpp"
#include "analysis/rothenburg.hpp"

#include <algorithm>
#include <cmath>

namespace talus::analysis {

Principal principal(const Stress2& s) {
  const double c = 0.5 * (s.xx + s.yy);
  const double r = std::hypot(0.5 * (s.xx - s.yy), s.xy);
  return {c + r, c - r, 0.5 * std::atan2(2.0 * s.xy, s.xx - s.yy)};
}

std::vector<Stress2> particle_stresses(const dem::World& w) {
  const dem::Particles& p = w.particles();
  std::vector<Stress2> out(p.size_n());
  auto add = [&](std::size_t i, Vec2 at, Vec2 f) {
    const Vec2 r = at - p.position[i];
    out[i].xx -= r.x * f.x;
    out[i].yy -= r.y * f.y;
    out[i].xy -= 0.5 * (r.x * f.y + r.y * f.x);
  };
  for (const dem::Contact& c : w.contacts()) {
    add(c.j, c.geom.point, c.force);
    add(c.i, c.geom.point, -c.force);
  }
  for (const dem::WallContact& c : w.wall_contacts()) add(c.i, c.geom.point, c.force);
  const double t = w.params().thickness;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    const double va = p.area[i] * t;
    out[i].xx /= va;
    out[i].yy /= va;
    out[i].xy /= va;
  }
  return out;
}

HistoryRow basic_row(const dem::World& w, std::string_view stage) {
  HistoryRow row;
  row.stage = std::string(stage);
  const dem::StepStats s = w.stats();
  row[Col::kStep] = static_cast<double>(w.step_count());
  row[Col::kTime] = w.time();
  row[Col::kNParticles] = static_cast<double>(w.particles().size_n());
  row[Col::kCoordination] = s.coordination;
  row[Col::kKineticEnergy] = s.kinetic_energy;
  row[Col::kMaxOverlapRatio] = s.max_overlap_ratio;
  row[Col::kDt] = w.dt();
  return row;
}

void add_stress_columns(const Stress2& s, HistoryRow& row) {
  const StressScalars sc = stress_scalars(s);
  row[Col::kSxx] = s.xx;
  row[Col::kSyy] = s.yy;
  row[Col::kSxy] = s.xy;
  row[Col::kSigma1] = sc.sigma1;
  row[Col::kSigma3] = sc.sigma3;
  row[Col::kP] = sc.p;
  row[Col::kQ] = sc.q;
  row[Col::kP2d] = sc.p2d;
  row[Col::kSinPhi] = sc.sin_phi;
}

void add_box_columns(const dem::World& w, double w0, double h0, HistoryRow& row) {
  const auto& walls = w.walls();
  if (walls.size() < 4) return;
  const double t = w.params().thickness;
  const double width = walls[1].point.x - walls[0].point.x;
  const double height = walls[3].point.y - walls[2].point.y;
  // Boundary stress: mean of the two opposite wall stresses.
  Stress2 s;
  s.xx = 0.5 * (dem::wall_stress(walls[0], t) + dem::wall_stress(walls[1], t));
  s.yy = 0.5 * (dem::wall_stress(walls[2], t) + dem::wall_stress(walls[3], t));
  add_stress_columns(s, row);
  row[Col::kAxialStrain] = (h0 - height) / h0;
  row[Col::kLateralStrain] = (w0 - width) / w0;
  row[Col::kVolumetricStrain] = (width * height - w0 * h0) / (w0 * h0);
  double solids = 0.0;
  for (double a : w.particles().area) solids += a;
  const double e = (width * height - solids) / solids;
  row[Col::kVoidRatio] = e;
  row[Col::kSpecificVolume] = 1.0 + e;
}

void add_breakage_columns(const dem::World& w, int n_initial, std::int64_t n_events, HistoryRow& row) {
  const dem::Particles& p = w.particles();
  row[Col::kNBrokenOriginal] = static_cast<double>(count_broken_originals(p.origin_id, p.generation));
  row[Col::kBreakagePercent] = breakage_percent(p.origin_id, p.generation, n_initial);
  row[Col::kNBreakEvents] = static_cast<double>(n_events);
}

}  // namespace talus::analysis
