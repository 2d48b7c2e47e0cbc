// The breakage analysis of every loaded particle of a DEM state under other breakage settings: the
// particles of a run's last checkpoint, each analysed as the run's breakage check would analyse it (its
// contacts as loads in its body frame, its FE model from the run's [fem] keys), once per variant.
//
//   build/bin/assembly_particles RUN_DIR weights    the line fit's weight floor 1e-3 against 0.1
//   build/bin/assembly_particles RUN_DIR supports   paper, paper-roller and equilibrium supports
//
// RUN_DIR is a `talus run` output folder with config.resolved.toml and checkpoint/ (a run with
// output.checkpoint_every > 0). Per particle one CSV row on stdout, then a summary (lines starting with
// '#'). docs/fem.md quotes its summaries.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

#include "breakage/analyse.hpp"
#include "coupling/body_loads.hpp"
#include "io/case_config.hpp"
#include "io/checkpoint.hpp"

using namespace talus;

namespace {

struct Particle {
  std::int64_t id = 0;
  std::vector<breakage::ContactLoad> loads;
  fem::BodyModel model;
};

// The free particles with at least min_contacts contacts, as the breakage check gathers them.
std::vector<Particle> gather(const std::string& dir, coupling::BreakageConfig& config) {
  config = io::load_case(dir + "/config.resolved.toml", {}).value.breakage;
  io::Checkpoint c = io::read_checkpoint(dir);
  const dem::World world = io::restore_world(c);
  std::printf("# %s: the state at step %lld\n", dir.c_str(), static_cast<long long>(world.step_count()));
  const dem::Particles& p = world.particles();
  std::vector<Particle> out;
  for (std::uint32_t i = 0; i < p.size_n(); ++i) {
    if (p.motion[i] != dem::Motion::kFree) continue;
    std::vector<breakage::ContactLoad> loads;
    coupling::append_body_loads(world, i, loads);
    if (static_cast<int>(loads.size()) < config.min_contacts) continue;
    try {
      out.push_back({p.id[i], std::move(loads), fem::BodyModel(p.local(i), config.model)});
    } catch (const std::exception&) {  // not meshable: the run leaves it whole too
    }
  }
  return out;
}

double deg(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

// Weight floors 1e-3 (weights 1 / SF with the SF floor) and 0.1: the lines' angle and their distances
// from the particle's centroid (the body frame's origin), the first plastic element at the SF floor.
void weights(std::vector<Particle>& ps, const breakage::BreakageParams& base) {
  std::printf("id,contacts,elements,rat,first_sf,first_at_floor,angle_change_deg,offset_change_mm\n");
  int lined = 0, at_floor = 0, turned5 = 0, moved = 0, breaking = 0, breaking_moved = 0;
  // Particles by the angle change: none, up to 1 deg, 1-5 deg, more; all of them and the breaking ones.
  int bins[2][4] = {};
  std::vector<double> angles, offsets, floor_angles;
  for (Particle& p : ps) {
    breakage::BreakageParams old_p = base, new_p = base;
    old_p.weight_floor = breakage::kSafetyFloor;
    new_p.weight_floor = 0.1;
    breakage::Scratch s;
    const breakage::BreakageDecision a = breakage::analyse(p.model, p.loads, old_p, s);
    const breakage::BreakageDecision b = breakage::analyse(p.model, p.loads, new_p, s);
    if (!a.line || !b.line) continue;
    ++lined;
    const bool floor = a.first.sf == breakage::kSafetyFloor;
    at_floor += floor;
    const double c = std::min(1.0, std::abs(dot(a.line->direction, b.line->direction)));
    const double angle = deg(std::acos(c));
    const double da = cross(a.line->direction, -a.line->point), db = cross(b.line->direction, -b.line->point);
    // Signed distances of the centroid from lines of nearly the same direction: compare them with the
    // directions aligned.
    const double offset = std::abs(std::abs(da) - std::abs(db)) * 1e3;
    angles.push_back(angle);
    offsets.push_back(offset);
    if (floor) floor_angles.push_back(angle);
    turned5 += angle > 5.0;
    const bool changed = angle > 0.0 || offset > 0.0;
    moved += changed;
    breaking += b.breaks;
    breaking_moved += b.breaks && changed;
    const int bin = !changed ? 0 : angle <= 1.0 ? 1 : angle <= 5.0 ? 2 : 3;
    ++bins[0][bin];
    if (b.breaks) ++bins[1][bin];
    std::printf("%lld,%zu,%d,%.4f,%.4g,%d,%.3f,%.4f\n", static_cast<long long>(p.id), p.loads.size(),
                a.n_elements, a.rat, a.first.sf, floor ? 1 : 0, angle, offset);
  }
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  auto largest = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  };
  std::printf("# particles analysed %zu, with a line %d, first plastic element at the SF floor %d\n",
              ps.size(), lined, at_floor);
  std::printf("# breaking (the run's criterion) %d, of which with a changed line %d\n", breaking,
              breaking_moved);
  std::printf("# lines changed %d; angle change median %.2f deg, largest %.2f deg, above 5 deg %d\n", moved,
              median(angles), largest(angles), turned5);
  for (int k = 0; k < 2; ++k)
    std::printf("# %s: unchanged %d, turned by at most 1 deg %d, 1-5 deg %d, more than 5 deg %d\n",
                k == 0 ? "all with a line" : "breaking", bins[k][0], bins[k][1], bins[k][2], bins[k][3]);
  std::printf("# offset change median %.3f mm, largest %.3f mm\n", median(offsets), largest(offsets));
  std::printf("# with the first element at the floor: angle change median %.2f deg, largest %.2f deg\n",
              median(floor_angles), largest(floor_angles));
}

// Rat under each support: per particle, then the mean, how many reach Rat_F (the run's, 0.4 by default)
// and how many fell back to equilibrium (singular supports).
void supports(std::vector<Particle>& ps, const breakage::BreakageParams& base) {
  const breakage::Support kinds[] = {breakage::Support::kPaper, breakage::Support::kPaperRoller,
                                     breakage::Support::kEquilibrium};
  const char* names[] = {"paper", "paper-roller", "equilibrium"};
  std::printf("id,contacts,elements,rat_paper,rat_paper_roller,rat_equilibrium\n");
  double sum[3] = {};
  int breaking[3] = {}, fallback[3] = {}, n = 0;
  for (Particle& p : ps) {
    double rat[3] = {};
    bool analysed = true;
    for (int k = 0; k < 3; ++k) {
      breakage::BreakageParams params = base;
      params.support = kinds[k];
      breakage::Scratch s;
      const breakage::BreakageDecision d = breakage::analyse(p.model, p.loads, params, s);
      analysed = analysed && d.analysed;
      rat[k] = d.rat;
      breaking[k] += d.rat >= base.rat_f;
      fallback[k] += d.support_fallback;
    }
    if (!analysed) continue;
    ++n;
    for (int k = 0; k < 3; ++k) sum[k] += rat[k];
    std::printf("%lld,%zu,%d,%.4f,%.4f,%.4f\n", static_cast<long long>(p.id), p.loads.size(),
                p.model.n_elements(), rat[0], rat[1], rat[2]);
  }
  std::printf("# particles analysed %d (Rat_F %.3g)\n", n, base.rat_f);
  for (int k = 0; k < 3; ++k)
    std::printf("# %s: mean Rat %.3f, Rat >= Rat_F %d, support fallbacks %d\n", names[k],
                n ? sum[k] / n : 0.0, breaking[k], fallback[k]);
}

}  // namespace

int main(int argc, char* argv[]) {
  const std::string mode = argc == 3 ? argv[2] : "";
  if (mode != "weights" && mode != "supports") {
    std::fprintf(stderr, "usage: assembly_particles RUN_DIR weights|supports\n");
    return 2;
  }
  try {
    coupling::BreakageConfig config;
    std::vector<Particle> ps = gather(argv[1], config);
    if (mode == "weights")
      weights(ps, config.params);
    else
      supports(ps, config.params);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "assembly_particles: %s\n", e.what());
    return 2;
  }
  return 0;
}
