// Golden regression cases (docs/validation.md, "Golden regression cases"): one small deterministic
// assembly per combination of normal law (depth, area) and damping (none, viscous normal, local), plus one
// with breakage, run in-process for a fixed number of steps; the state after the last step is compared
// with data stored once in tests/golden/data/<case>.csv. They detect unintended changes of results; they
// prove nothing about the physics (the closed-form tests do).
//
// Regenerate (never automatic; review the diff of the .csv files before committing it), from the release
// build:
//   TALUS_UPDATE_GOLDEN=1 build/bin/test_golden       (or `make update-golden`) every case
//   TALUS_UPDATE_GOLDEN=1 build/bin/test_golden --gtest_filter='golden/GoldenCase.MatchesStoredData/breakage'
// Each regenerated case also rewrites its provenance file <case>.txt (command, date, commit, machine). A
// missing data file fails the test.
//
// Tolerances. A run is bit-reproducible with one binary on one machine (regenerating gives byte-identical
// files), but CI runs on another machine: the FE kernels of the breakage check are compiled twice (AVX2 and
// SSE2, fem/simd.hpp) and picked at load time, glibc picks its libm variants (sin, cos) by CPU too, and a
// different compiler may round differently. So the comparison allows round-off-level differences:
//   x, y           kPositionTol x the mean particle size (min Feret width) of the stored state
//   angle          kAngleTol rad (moves a vertex by 1e-9 x its distance from the centroid: about the same)
//   vx, vy         kVelocityTol x the largest particle speed of the stored state
//   omega          kVelocityTol x that speed / (mean size / 2): the same bound on the speed omega gives a
//                  point half a size from the centroid
//   kinetic energy, force sums, mean size   kTotalTol relative
//   counts (particles, contacts, wall contacts, sliding contacts and contact-steps, break events)  exact
// Round-off grows with the number of steps, so the run lengths come from a measurement:
// GoldenDrift.DISABLED_OneUlpPerturbation runs every case next to a copy whose first particle starts 1 ulp
// further right, and next to one whose kn is 1 ulp larger, and prints the largest differences every 50
// steps in the units above. Over the cases, both perturbations and the sampled steps (every 50th and the
// last) of each run, on 2026-12-13:
//   positions 9.6e-14, angles 1.8e-13 rad, velocities 4.4e-10, omega 3.1e-10, totals 5.1e-11,
// all counts equal: every tolerance is at least 229 times the drift (the local-damping cases set the
// worst figures; the per-case table is in docs/validation.md). Run it with
//   build/bin/test_golden --gtest_also_run_disabled_tests --gtest_filter='GoldenDrift.*'
// The ASan build (no SIMD clones, -O1) reproduces the data bit for bit on the development VM, so the test
// also runs there (label unit).
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "core/rng.hpp"
#include "dem/health.hpp"
#include "dem/world.hpp"
#include "geometry/polygon.hpp"
#include "protocols/box.hpp"
#include "protocols/crusher.hpp"

using namespace talus;

namespace {

constexpr double kPositionTol = 1e-9;  // x mean particle size
constexpr double kAngleTol = 1e-9;     // rad
constexpr double kVelocityTol = 1e-7;  // x largest speed (omega: x largest speed / half the mean size)
constexpr double kTotalTol = 1e-7;     // relative

// ---------------------------------------------------------------------------------------------------
// The cases

enum class Damping { kNone, kViscous, kLocal };

struct CaseSpec {
  const char* name;
  dem::NormalLaw law;
  Damping damping;
  bool breakage;
  int steps;
};

void PrintTo(const CaseSpec& c, std::ostream* os) {
  *os << c.name;
}

// Damping of the cases: viscous normal damping ratio 0.3; Cundall's local damping 0.3 (the deposition
// tests' value). With 0.7, the quasi-static default, the damping force switches with the sign of each
// velocity component at full strength and amplifies round-off about a hundredfold every 100 steps in this
// packing (velocity drift 1.8e-10 of the largest speed at step 100, 1.3e-9 at 150, 8.6e-7 at 300), so a
// case with it would have to end after about 100 steps.
constexpr double kViscousDamping = 0.3;
constexpr double kLocalDamping = 0.3;

// Steps per case: see the drift measurement at the top. The breakage case checks every kCheckEvery steps;
// its first break comes at the check of step 200 and it ends before the next check, so fragments are
// never analysed (their FE meshes, which CGAL's refinement builds from the fragment outline, can change
// discretely with a round-off change of the outline, and with them the decision). The test checks that
// this still holds.
constexpr int kCheckEvery = 100;
constexpr CaseSpec kCases[] = {
    {"depth_none", dem::NormalLaw::kDepth, Damping::kNone, false, 500},
    {"depth_viscous", dem::NormalLaw::kDepth, Damping::kViscous, false, 500},
    {"depth_local", dem::NormalLaw::kDepth, Damping::kLocal, false, 300},
    {"area_none", dem::NormalLaw::kArea, Damping::kNone, false, 500},
    {"area_viscous", dem::NormalLaw::kArea, Damping::kViscous, false, 500},
    {"area_local", dem::NormalLaw::kArea, Damping::kLocal, false, 300},
    {"breakage", dem::NormalLaw::kDepth, Damping::kViscous, true, 299},
};

// The assembly: a jittered triangular lattice of kColumns x kRows sites in a box, each particle the
// site's Voronoi cell (convex, 4 to 8 vertices; the cells tile the box), enlarged about its centroid by
// kGrow, so that every pair of neighbours overlaps by about 2.6 um (0.1 % of the size) along their common
// edge: a dense, prestressed packing (5.1 contacts per particle, walls included) from the first step. Two
// cells are left out (kVacancies): the particles around a vacancy carry their loads on part of their
// outline only, which gives the breakage case tensile stresses (the full tessellation is loaded so
// evenly that even a 10 MPa rock does not break). The box's four walls hold the packing and the
// top wall moves down at kTopSpeed (one-dimensional compression; side and bottom walls fixed, wall
// friction = mu). No trigonometry is used, so the shapes are the same bits with any libm (the breakage
// case meshes them).
constexpr int kColumns = 6;
constexpr int kRows = 7;
constexpr double kPitch = 3e-3;                                    // m
constexpr double kRowHeight = 0.5 * std::numbers::sqrt3 * kPitch;  // m
constexpr double kJitter = 0.15;                                   // x pitch, each coordinate
constexpr double kGrow = 1.001;
constexpr std::size_t kVacancies[] = {16, 25};
constexpr double kTopSpeed = 0.1;  // m/s: 0.2 um per 2 us step
constexpr std::uint64_t kSeed = 20261213;

// The part of a convex polygon with dot(x - a, n) <= 0.
Polygon clip(const Polygon& poly, Vec2 a, Vec2 n) {
  Polygon out;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const Vec2 p = poly[k];
    const Vec2 q = poly[(k + 1) % poly.size()];
    const double dp = dot(p - a, n);
    const double dq = dot(q - a, n);
    if (dp <= 0.0) out.push_back(p);
    if ((dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0)) out.push_back(p + (dp / (dp - dq)) * (q - p));
  }
  return out;
}

dem::Particles tessellated_assembly(double density, double thickness) {
  Rng rng(kSeed);
  std::vector<Vec2> sites;
  for (int r = 0; r < kRows; ++r) {
    for (int i = 0; i < kColumns; ++i) {
      const double x = (i + 0.25 + 0.5 * (r % 2)) * kPitch + rng.uniform(-kJitter, kJitter) * kPitch;
      const double y = (r + 0.5) * kRowHeight + rng.uniform(-kJitter, kJitter) * kPitch;
      sites.push_back({x, y});
    }
  }
  const Polygon box =
      rectangle(kColumns * kPitch, kRows * kRowHeight, {0.5 * kColumns * kPitch, 0.5 * kRows * kRowHeight});
  dem::Particles p;
  for (std::size_t k = 0; k < sites.size(); ++k) {
    if (std::find(std::begin(kVacancies), std::end(kVacancies), k) != std::end(kVacancies)) continue;
    Polygon cell = box;
    for (std::size_t m = 0; m < sites.size(); ++m) {
      if (m != k) cell = clip(cell, 0.5 * (sites[k] + sites[m]), sites[m] - sites[k]);
    }
    const Vec2 c = centroid(cell);
    for (Vec2& v : cell) v = c + kGrow * (v - c);
    dem::NewParticle np;
    np.shape_world = cell;
    np.id = static_cast<std::int64_t>(k);
    dem::append_particle(p, np, density, thickness);
  }
  return p;
}

protocols::BreakageConfig breakage_config(double thickness) {
  // The reference Hoek-Brown constants, the rat criterion (rat_f = 0.4) and paper supports, but a weak
  // rock (a tenth of the reference strength) so that the short squeeze breaks a particle, and 100
  // elements per particle.
  protocols::BreakageConfig b;
  b.enabled = true;
  b.model.elastic.thickness = thickness;
  b.model.mesh.target_elements = 100;
  b.params.rock.sigma_c = 30e6;
  return b;
}

// A small change of one input, for the drift measurement.
enum class Perturbation { kNone, kFirstX, kStiffness };

dem::World make_world(const CaseSpec& gc, Perturbation pert) {
  dem::DemParams params;               // reference kn = ks = 2e7 N/m, mu = 0.5, density 2500 kg/m^3, t = 1 cm
  params.contact.normal_law = gc.law;  // area: l_ref = 0, i.e. the mean particle size
  params.contact.viscous_damping = gc.damping == Damping::kViscous ? kViscousDamping : 0.0;
  params.local_damping = gc.damping == Damping::kLocal ? kLocalDamping : 0.0;
  params.target_dt = 2e-6;  // mass scaling, as the quasi-static tests use
  if (pert == Perturbation::kStiffness) params.contact.kn = std::nextafter(params.contact.kn, INFINITY);
  dem::Particles p = tessellated_assembly(params.density, params.thickness);
  if (pert == Perturbation::kFirstX) p.position[0].x = std::nextafter(p.position[0].x, INFINITY);
  std::vector<dem::Wall> walls = protocols::make_box_walls(0.0, kColumns * kPitch, 0.0, kRows * kRowHeight);
  walls[protocols::kTop].velocity = kTopSpeed;
  return dem::World(params, std::move(p), std::move(walls));
}

// One case, step by step.
class CaseRun {
 public:
  explicit CaseRun(const CaseSpec& gc, Perturbation pert = Perturbation::kNone)
      : case_(gc), world_(make_world(gc, pert)) {
    if (gc.breakage)
      crusher_ = std::make_unique<protocols::Crusher>(breakage_config(world_.params().thickness));
  }
  void step() {
    world_.step();
    protocols::update_box_lengths(world_.walls());
    for (const dem::Contact& c : world_.contacts()) sliding_contact_steps_ += c.slipped ? 1 : 0;
    if (crusher_ && world_.step_count() % kCheckEvery == 0) {
      const std::vector<protocols::BreakEvent> events = crusher_->check(world_, 0.0);
      break_events_ += static_cast<std::int64_t>(events.size());
      if (!events.empty() && first_break_step_ < 0) first_break_step_ = world_.step_count();
    }
  }
  void run() {
    while (world_.step_count() < case_.steps) step();
  }
  const dem::World& world() const { return world_; }
  std::int64_t break_events() const { return break_events_; }
  std::int64_t first_break_step() const { return first_break_step_; }
  // Particle-particle contacts at the Coulomb cap, summed over the steps.
  std::int64_t sliding_contact_steps() const { return sliding_contact_steps_; }

 private:
  CaseSpec case_;
  dem::World world_;
  std::unique_ptr<protocols::Crusher> crusher_;
  std::int64_t break_events_ = 0;
  std::int64_t first_break_step_ = -1;
  std::int64_t sliding_contact_steps_ = 0;
};

// ---------------------------------------------------------------------------------------------------
// What is stored: the particles after the last step, and a few totals.

struct ParticleRow {
  std::int64_t id = 0;
  std::array<double, 6> v{};  // x, y, angle, vx, vy, omega
};
constexpr const char* kParticleHeader = "id,x_m,y_m,angle_rad,vx_m_s,vy_m_s,omega_rad_s";
constexpr const char* kFieldNames[6] = {"x", "y", "angle", "vx", "vy", "omega"};

struct Total {
  std::string name;
  double value = 0;
  bool exact = false;  // a count
};

struct GoldenState {
  std::vector<ParticleRow> particles;
  std::vector<Total> totals;
  double mean_size = 0;  // m (min Feret width), the position scale; stored as the total mean_size_m
};

GoldenState capture(const CaseRun& r) {
  const dem::World& w = r.world();
  const dem::Particles& p = w.particles();
  GoldenState g;
  for (std::size_t i = 0; i < p.size_n(); ++i) {
    g.particles.push_back(
        {p.id[i],
         {p.position[i].x, p.position[i].y, p.angle[i], p.velocity[i].x, p.velocity[i].y, p.omega[i]}});
    g.mean_size += p.size[i] / static_cast<double>(p.size_n());
  }
  double contact_sum = 0.0;
  std::int64_t sliding = 0;
  for (const dem::Contact& c : w.contacts()) {
    contact_sum += length(c.force);
    sliding += c.slipped ? 1 : 0;
  }
  double wall_sum = 0.0;
  for (const dem::WallContact& c : w.wall_contacts()) wall_sum += length(c.force);
  auto count = [](std::size_t n) { return static_cast<double>(n); };
  g.totals = {
      {"mean_size_m", g.mean_size, false},
      {"kinetic_energy_j", w.stats().kinetic_energy, false},
      {"contact_force_sum_n", contact_sum, false},
      {"wall_contact_force_sum_n", wall_sum, false},
      {"top_wall_force_n", w.walls()[protocols::kTop].normal_force, false},
      {"particles", count(p.size_n()), true},
      {"contacts", count(w.contacts().size()), true},
      {"wall_contacts", count(w.wall_contacts().size()), true},
      {"sliding_contacts", static_cast<double>(sliding), true},
      {"sliding_contact_steps", static_cast<double>(r.sliding_contact_steps()), true},
      {"break_events", static_cast<double>(r.break_events()), true},
  };
  return g;
}

double total(const GoldenState& g, const std::string& name) {
  for (const Total& t : g.totals) {
    if (t.name == name) return t.value;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::string format17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string to_csv(const std::string& name, const GoldenState& g) {
  std::ostringstream out;
  out << "# Talus golden regression data, case " << name
      << ": the state after the last step (tests/golden/test_golden.cpp).\n"
      << "# Provenance (command, date, commit) in " << name
      << ".txt; regenerate as docs/validation.md says. SI units.\n"
      << kParticleHeader << "\n";
  for (const ParticleRow& r : g.particles) {
    out << r.id;
    for (double x : r.v) out << ',' << format17(x);
    out << '\n';
  }
  out << "# totals\nquantity,value\n";
  for (const Total& t : g.totals) {
    out << t.name << ',' << (t.exact ? std::to_string(static_cast<std::int64_t>(t.value)) : format17(t.value))
        << '\n';
  }
  return out.str();
}

// Parses what to_csv wrote; false (with a reason) on anything else.
bool parse_csv(const std::string& text, GoldenState& g, std::string& error) {
  std::istringstream in(text);
  std::string line;
  bool totals = false;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line == "# totals") totals = true;
      continue;
    }
    if (line == kParticleHeader || line == "quantity,value") continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    auto number = [&](const std::string& s, double& x) {
      char* end = nullptr;
      errno = 0;
      x = std::strtod(s.c_str(), &end);
      return errno == 0 && end != s.c_str() && *end == '\0';
    };
    if (!totals) {
      ParticleRow r;
      double id = 0;
      bool ok = cells.size() == 7 && number(cells[0], id);
      for (std::size_t k = 0; ok && k < 6; ++k) ok = number(cells[k + 1], r.v[k]);
      if (!ok) {
        error = "line " + std::to_string(line_no) + " is not a particle row: " + line;
        return false;
      }
      r.id = static_cast<std::int64_t>(id);
      g.particles.push_back(r);
    } else {
      Total t;
      if (cells.size() != 2 || !number(cells[1], t.value)) {
        error = "line " + std::to_string(line_no) + " is not a total: " + line;
        return false;
      }
      t.name = cells[0];
      g.totals.push_back(t);
    }
  }
  if (g.particles.empty() || g.totals.empty()) {
    error = "no particle rows or no totals";
    return false;
  }
  return true;
}

// The scales of the tolerances, from a state: the mean particle size and the largest particle speed.
struct Scales {
  double size = 0;   // m
  double speed = 0;  // m/s
};
Scales scales_of(const GoldenState& g) {
  Scales sc{total(g, "mean_size_m"), 0.0};
  for (const ParticleRow& r : g.particles) sc.speed = std::max(sc.speed, std::hypot(r.v[3], r.v[4]));
  return sc;
}
// Tolerances of x, y, angle, vx, vy, omega. omega is compared as the speed it gives a point half a mean
// size from the centroid.
std::array<double, 6> tolerances(const Scales& sc) {
  const double pos = kPositionTol * sc.size;
  const double vel = kVelocityTol * sc.speed;
  return {pos, pos, kAngleTol, vel, vel, vel / (0.5 * sc.size)};
}

// Every difference beyond the tolerances, one line each (at most three per field).
std::vector<std::string> compare(const GoldenState& stored, const GoldenState& now) {
  std::vector<std::string> out;
  const std::array<double, 6> tol = tolerances(scales_of(stored));
  if (stored.particles.size() != now.particles.size()) {
    out.push_back("particle count: stored " + std::to_string(stored.particles.size()) + ", now " +
                  std::to_string(now.particles.size()));
  }
  int reported[6] = {};
  const std::size_t n = std::min(stored.particles.size(), now.particles.size());
  for (std::size_t i = 0; i < n; ++i) {
    const ParticleRow& a = stored.particles[i];
    const ParticleRow& b = now.particles[i];
    if (a.id != b.id) {
      out.push_back("row " + std::to_string(i) + ": stored id " + std::to_string(a.id) + ", now id " +
                    std::to_string(b.id));
      break;
    }
    for (std::size_t k = 0; k < 6; ++k) {
      const double d = std::abs(a.v[k] - b.v[k]);
      if (!(d <= tol[k]) && reported[k]++ < 3) {
        out.push_back("particle " + std::to_string(a.id) + " " + kFieldNames[k] + ": stored " +
                      format17(a.v[k]) + ", now " + format17(b.v[k]) + " (difference " + format17(d) +
                      ", tolerance " + format17(tol[k]) + ")");
      }
    }
  }
  for (const Total& t : now.totals) {
    const double s = total(stored, t.name);
    if (std::isnan(s)) {
      out.push_back("total " + t.name + " is not in the stored data");
      continue;
    }
    const bool ok = t.exact ? s == t.value : std::abs(s - t.value) <= kTotalTol * std::abs(s);
    if (!ok) {
      out.push_back(
          "total " + t.name + ": stored " + format17(s) + ", now " + format17(t.value) +
          (t.exact ? " (counts must be equal)" : " (relative tolerance " + format17(kTotalTol) + ")"));
    }
  }
  return out;
}

// The largest differences between two states in units of the tolerances' scales (x, y: of the mean size;
// angle: rad; vx, vy, omega r: of the largest speed; totals: relative), and whether every count agrees.
struct Drift {
  double position = 0;
  double angle = 0;
  double velocity = 0;
  double omega = 0;
  double totals = 0;
  bool counts_equal = true;
};
Drift drift_between(const GoldenState& ref, const GoldenState& other) {
  Drift d;
  const Scales sc = scales_of(ref);
  d.counts_equal = ref.particles.size() == other.particles.size();
  for (std::size_t i = 0; d.counts_equal && i < ref.particles.size(); ++i) {
    const auto& x = ref.particles[i].v;
    const auto& y = other.particles[i].v;
    d.position = std::max({d.position, std::abs(x[0] - y[0]) / sc.size, std::abs(x[1] - y[1]) / sc.size});
    d.angle = std::max(d.angle, std::abs(x[2] - y[2]));
    d.velocity = std::max({d.velocity, std::abs(x[3] - y[3]) / sc.speed, std::abs(x[4] - y[4]) / sc.speed});
    d.omega = std::max(d.omega, std::abs(x[5] - y[5]) * 0.5 * sc.size / sc.speed);
  }
  for (std::size_t k = 0; k < ref.totals.size(); ++k) {
    const double a = ref.totals[k].value;
    const double b = other.totals[k].value;
    if (ref.totals[k].exact) {
      d.counts_equal = d.counts_equal && a == b;
    } else if (a != 0.0) {
      d.totals = std::max(d.totals, std::abs(a - b) / std::abs(a));
    }
  }
  return d;
}

// ---------------------------------------------------------------------------------------------------
// Files

std::filesystem::path data_path(const std::string& name, const char* ext) {
  return std::filesystem::path(TALUS_GOLDEN_DIR) / (name + ext);
}

std::string regenerate_command(const std::string& name) {
  return "TALUS_UPDATE_GOLDEN=1 build/bin/test_golden --gtest_filter='golden/GoldenCase.MatchesStoredData/" +
         name + "'";
}

bool update_requested() {
  const char* env = std::getenv("TALUS_UPDATE_GOLDEN");
  return env && std::strcmp(env, "") != 0 && std::strcmp(env, "0") != 0;
}

std::string shell_line(const std::string& cmd) {
  std::string out;
  if (FILE* f = popen(cmd.c_str(), "r")) {
    char buf[256];
    while (std::fgets(buf, sizeof buf, f)) out += buf;
    pclose(f);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

std::string provenance(const std::string& name, double seconds) {
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  const std::string src = TALUS_SOURCE_DIR;
  std::string commit = shell_line("git -C '" + src + "' rev-parse HEAD 2>/dev/null");
  if (commit.empty()) commit = "unknown (no git)";
  const std::string dirty =
      shell_line("git -C '" + src + "' status --porcelain --untracked-files=no 2>/dev/null");
  if (!dirty.empty()) commit += " plus uncommitted changes";
  std::ostringstream out;
  out << "case: " << name << "\n"
      << "command: " << regenerate_command(name) << "\n"
      << "date: " << date << "\n"
      << "commit: " << commit << "\n"
#if defined(__GNUC__) && !defined(__clang__)
      << "compiler: GCC " << __VERSION__ << "\n"
#endif
#ifdef NDEBUG
      << "build: optimised (NDEBUG)\n"
#else
      << "build: debug (assertions on)\n"
#endif
#if defined(__GNUC__) && defined(__x86_64__)
      << "cpu: AVX2 " << (__builtin_cpu_supports("avx2") ? "yes" : "no") << ", FMA "
      << (__builtin_cpu_supports("fma") ? "yes" : "no") << "\n"
#endif
      << "run time: " << format17(std::round(seconds * 1000.0) / 1000.0) << " s\n";
  return out.str();
}

bool read_file(const std::filesystem::path& path, std::string& text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  text = ss.str();
  return true;
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  ASSERT_TRUE(out.good()) << "could not write " << path;
}

// ---------------------------------------------------------------------------------------------------
// The tests

class GoldenCase : public ::testing::TestWithParam<CaseSpec> {};

TEST_P(GoldenCase, MatchesStoredData) {
  omp_set_num_threads(1);
  const CaseSpec& gc = GetParam();
  const auto t0 = std::chrono::steady_clock::now();
  CaseRun run(gc);
  run.run();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const GoldenState now = capture(run);

  // What makes the case worth keeping: contacts at the Coulomb cap, a dense assembly, a sane state
  // (and, with breakage, at least one break).
  ASSERT_FALSE(dem::check_health(run.world())) << dem::check_health(run.world())->what;
  EXPECT_GT(total(now, "sliding_contact_steps"), 0.0) << "no contact reached the Coulomb cap";
  EXPECT_GT(total(now, "contacts"), 1.5 * total(now, "particles")) << "not a dense assembly";
  if (gc.breakage) {
    EXPECT_GT(total(now, "break_events"), 0.0) << "nothing broke";
    EXPECT_GT(run.first_break_step() + kCheckEvery, gc.steps)
        << "the first break came at step " << run.first_break_step()
        << ", so fragments were analysed in a later check: their meshes make the data fragile (see kCases)";
  } else {
    EXPECT_EQ(total(now, "break_events"), 0.0);
  }

  const std::filesystem::path csv = data_path(gc.name, ".csv");
  if (update_requested()) {
    ASSERT_FALSE(HasFailure()) << "not writing " << csv << ": the case itself failed";
    write_file(csv, to_csv(gc.name, now));
    write_file(data_path(gc.name, ".txt"), provenance(gc.name, seconds));
    std::printf("[golden] wrote %s (%.3f s)\n", csv.c_str(), seconds);
    return;
  }
  std::string text;
  ASSERT_TRUE(read_file(csv, text)) << "no golden data " << csv << " for case " << gc.name
                                    << ". Generate it (release build) with\n  " << regenerate_command(gc.name)
                                    << "\nand commit the .csv and .txt it writes.";
  GoldenState stored;
  std::string error;
  ASSERT_TRUE(parse_csv(text, stored, error)) << csv << ": " << error;
  const std::vector<std::string> diffs = compare(stored, now);
  std::string report;
  for (const std::string& d : diffs) report += "  " + d + "\n";
  EXPECT_TRUE(diffs.empty()) << "case " << gc.name << " differs from " << csv << ":\n"
                             << report << "If the change is intended, regenerate with\n  "
                             << regenerate_command(gc.name) << "\nand commit the new data with the change.";
}

INSTANTIATE_TEST_SUITE_P(golden, GoldenCase, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<CaseSpec>& p) { return p.param.name; });

// The measurement behind the run lengths and tolerances (see the top of this file): each case next to
// a copy with one input changed by 1 ulp, the largest differences every 50 steps in the units of the
// tolerances, and per case the largest over the run and both perturbations with the margin it leaves
// (tolerance / drift; at least 100 is the rule). TALUS_GOLDEN_DRIFT_STEPS=n continues every case to n
// steps, to see how the drift grows beyond the run.
TEST(GoldenDrift, DISABLED_OneUlpPerturbation) {
  omp_set_num_threads(1);
  const char* env = std::getenv("TALUS_GOLDEN_DRIFT_STEPS");
  const int extra = env ? std::atoi(env) : 0;
  std::printf("%-14s %-8s %5s %9s %9s %9s %9s %9s %s\n", "case", "changed", "step", "x/size", "angle",
              "v/vmax", "wr/vmax", "totals", "counts");
  for (const CaseSpec& gc : kCases) {
    Drift worst;
    std::int64_t breaks = 0;
    std::int64_t first_break = -1;
    for (Perturbation pert : {Perturbation::kFirstX, Perturbation::kStiffness}) {
      CaseRun a(gc);
      CaseRun b(gc, pert);
      for (int s = 1; s <= std::max(gc.steps, extra); ++s) {
        a.step();
        b.step();
        if (s % 50 != 0 && s != gc.steps) continue;
        const Drift d = drift_between(capture(a), capture(b));
        std::printf("%-14s %-8s %5d %9.2e %9.2e %9.2e %9.2e %9.2e %s%s\n", gc.name,
                    pert == Perturbation::kFirstX ? "x0+1ulp" : "kn+1ulp", s, d.position, d.angle, d.velocity,
                    d.omega, d.totals, d.counts_equal ? "equal" : "DIFFER",
                    s == gc.steps ? "  <- end of the case" : "");
        if (s <= gc.steps) {
          worst.position = std::max(worst.position, d.position);
          worst.angle = std::max(worst.angle, d.angle);
          worst.velocity = std::max(worst.velocity, d.velocity);
          worst.omega = std::max(worst.omega, d.omega);
          worst.totals = std::max(worst.totals, d.totals);
          worst.counts_equal = worst.counts_equal && d.counts_equal;
          breaks = a.break_events();
          first_break = a.first_break_step();
        }
      }
    }
    std::printf(
        "%-14s largest up to step %d: x %.2e angle %.2e v %.2e wr %.2e totals %.2e counts %s; "
        "margins x %.0f angle %.0f v %.0f wr %.0f totals %.0f; %ld break events from step %ld\n",
        gc.name, gc.steps, worst.position, worst.angle, worst.velocity, worst.omega, worst.totals,
        worst.counts_equal ? "equal" : "DIFFER", kPositionTol / worst.position, kAngleTol / worst.angle,
        kVelocityTol / worst.velocity, kVelocityTol / worst.omega, kTotalTol / worst.totals,
        static_cast<long>(breaks), static_cast<long>(first_break));
    EXPECT_TRUE(worst.counts_equal) << gc.name;
  }
}

}  // namespace
