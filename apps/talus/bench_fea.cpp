// The fea-check scenario: a few cached particle models, each analysed every "step" under a fresh set of
// contact loads, as the DEM does. Timed: the analyses only (the load sets are made beforehand).
#include "bench_fea.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <numbers>
#include <vector>

#include "breakage/analyse.hpp"
#include "core/rng.hpp"
#include "geometry/polygon.hpp"

namespace talus::app {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A particle like the DEM generates: 6 vertices at jittered angles on an ellipse, about 1 cm across.
Polygon make_particle(Rng& rng) {
  const double aspect = rng.uniform(0.6, 1.0), rot = rng.uniform(0.0, std::numbers::pi);
  Polygon p;
  for (int i = 0; i < 6; ++i) {
    const double a = 2.0 * std::numbers::pi * (i + rng.uniform(-0.3, 0.3)) / 6.0;
    const Vec2 v{0.005 * std::cos(a), 0.005 * aspect * std::sin(a)};
    p.push_back(rotate(v, std::cos(rot), std::sin(rot)));
  }
  p = make_ccw(p);
  const Vec2 c = centroid(p);
  for (Vec2& v : p) v -= c;
  return p;
}

// 3 to 5 contacts pressing inward, zones 4 % of the perimeter wide, forces of 1-6 kN (a minority of
// checks find plastic elements, as in an assembly).
std::vector<breakage::ContactLoad> make_contacts(const fem::BodyModel& m, Rng& rng) {
  const int n = rng.uniform_int(3, 5);
  std::vector<breakage::ContactLoad> cs;
  const double per = m.boundary().perimeter();
  for (int k = 0; k < n; ++k) {
    const double s = per * (k + rng.uniform(0.1, 0.9)) / n;
    const Vec2 a = m.boundary().point(s - 0.02 * per), b = m.boundary().point(s + 0.02 * per);
    const Vec2 inward = perp(normalized(b - a));
    const Vec2 f = rng.uniform(1e3, 6e3) * normalized(inward + rng.uniform(-0.3, 0.3) * normalized(b - a));
    cs.push_back({0.5 * (a + b) + 1e-5 * inward, f, a, b});
  }
  return cs;
}

struct Measured {
  double wall_s = 0.0;
  double cpu_s = 0.0;  // process CPU time: robust to other load on a shared machine
  double checks = 0;
  long breaks = 0;
};

Measured measure(const std::vector<std::unique_ptr<fem::BodyModel>>& models,
                 const std::vector<std::vector<std::vector<breakage::ContactLoad>>>& loads, int steps,
                 int threads, breakage::Support support) {
  breakage::BreakageParams params;
  params.support = support;
  const int np = static_cast<int>(models.size());
  const int nsets = static_cast<int>(loads[0].size());
  long breaks = 0;
  const auto t0 = Clock::now();
  const std::clock_t c0 = std::clock();
#pragma omp parallel num_threads(threads) reduction(+ : breaks)
  {
    breakage::Scratch scratch;
    for (int step = 0; step < steps; ++step) {
#pragma omp for schedule(static) nowait
      for (int p = 0; p < np; ++p) {
        const auto& cs = loads[p][(step + p) % nsets];
        breaks += breakage::analyse(*models[p], cs, params, scratch).breaks ? 1 : 0;
      }
    }
  }
  const double wall = seconds_since(t0);
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return {wall, cpu, static_cast<double>(steps) * np, breaks};
}

}  // namespace

nlohmann::ordered_json run_fea_check_bench(int threads) {
  // 256 particles: their cached data (~0.25 MB each) far exceeds the caches, as in an assembly, where the
  // DEM touches plenty of other memory between two checks of a particle.
  const int n_particles = 256, steps = 400, n_sets = 32;
  fem::BodyModelOptions options;
  options.mesh.target_elements = 200;
  Rng rng(2011);
  std::vector<std::unique_ptr<fem::BodyModel>> models;
  std::vector<std::vector<std::vector<breakage::ContactLoad>>> loads(n_particles);
  double first_total = 0.0;
  int elements = 0;
  for (int p = 0; p < n_particles; ++p) {
    const Polygon poly = make_particle(rng);
    // First analysis of a new particle: meshing, factorisation, influence data, then one analysis.
    const auto t0 = Clock::now();
    models.push_back(std::make_unique<fem::BodyModel>(poly, options));
    loads[p].push_back(make_contacts(*models.back(), rng));
    breakage::Scratch scratch;
    (void)breakage::analyse(*models.back(), loads[p][0], {}, scratch);
    first_total += seconds_since(t0);
    elements += models.back()->n_elements();
    for (int k = 1; k < n_sets; ++k) loads[p].push_back(make_contacts(*models.back(), rng));
  }
  (void)measure(models, loads, 50, threads, breakage::Support::kPaper);  // warm caches
  const Measured paper = measure(models, loads, steps, threads, breakage::Support::kPaper);
  const Measured equil = measure(models, loads, steps, threads, breakage::Support::kEquilibrium);
  // The same analyses on the first 16 particles only (all their data stays in cache): the compute-bound
  // rate, to tell memory traffic from arithmetic.
  const std::size_t model_bytes = models[0]->memory_bytes();
  std::vector<std::unique_ptr<fem::BodyModel>> few;
  for (int p = 0; p < 16; ++p) few.push_back(std::move(models[p]));  // `models` is not used again
  const std::vector<std::vector<std::vector<breakage::ContactLoad>>> few_loads(loads.begin(),
                                                                               loads.begin() + 16);
  (void)measure(few, few_loads, 50, threads, breakage::Support::kPaper);
  const Measured cached = measure(few, few_loads, 4000, threads, breakage::Support::kPaper);
  // The wording read literally, "a cached particle under new loads": each of those 16 analysed on
  // its own, 4000 times in a row under its 32 load sets, so that its ~0.25 MB stay in the core's own L2
  // (1 MB here) rather than in the shared L3 (16 models are ~4 MB). The rate over all 16 runs.
  Measured single;
  for (int p = 0; p < 16; ++p) {
    std::vector<std::unique_ptr<fem::BodyModel>> one;
    one.push_back(std::move(few[p]));  // `few` is not used again
    const std::vector<std::vector<std::vector<breakage::ContactLoad>>> one_loads(1, few_loads[p]);
    (void)measure(one, one_loads, 50, 1, breakage::Support::kPaper);
    const Measured m = measure(one, one_loads, 4000, 1, breakage::Support::kPaper);
    single.wall_s += m.wall_s;
    single.checks += m.checks;
  }
  const double rate = paper.checks / paper.wall_s;
  const double first = first_total / n_particles;
  nlohmann::ordered_json j;
  j["scenario"] = "fea-check";
  j["particles"] = n_particles;
  j["steps"] = steps;
  j["threads"] = threads;
  j["wall_s"] = paper.wall_s;
  j["particle_steps_per_s"] = rate;
  j["checks_per_s"] = rate;
  j["checks_per_s_per_thread"] = rate / threads;
  j["checks_per_cpu_s"] = paper.checks / paper.cpu_s;
  j["support"] = "paper";
  j["checks_per_s_equilibrium"] = equil.checks / equil.wall_s;
  j["checks_per_s_cache_resident"] = cached.checks / cached.wall_s;
  j["checks_per_s_single_particle"] = single.checks / single.wall_s;  // one thread
  j["elements_per_particle"] = static_cast<double>(elements) / n_particles;
  j["first_analysis_s"] = first;
  // How many cached checks one thread does in the time of one first analysis.
  j["speedup_vs_first"] = first * rate / threads;
  j["break_fraction"] = static_cast<double>(paper.breaks) / paper.checks;
  j["model_bytes"] = model_bytes;
  return j;
}

}  // namespace talus::app
