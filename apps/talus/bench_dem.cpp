#include <omp.h>

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "bench.hpp"
#include "coupling/crusher.hpp"
#include "protocols/box.hpp"
#include "protocols/run.hpp"

namespace talus::app {

namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// How the (untimed) preparation of a dense sample went.
struct Preparation {
  std::int64_t steps = 0;
  bool converged = false;     // every wall stress within 5 % of the target, in equilibrium
  double wall_stress_pa = 0;  // mean of the four walls at the end
  double seconds = 0;
};

// Homogeneous compaction of a box sample to `stress` (Pa): every step the particle centroids and the walls
// are moved towards the box centre by a strain chosen per axis from that axis' mean wall stress (the full
// rate below half the target, then proportional to the gap); the walls do not move otherwise. Moving only
// the walls pushes a band of particles ahead of each wall, and Cundall's local damping, which resists any
// motion, makes the band's resistance grow with its size: the walls read the target while the middle of
// the box is still loose, and the servo, sized for a jammed sample, then creeps (~0.5 um per step; at 5000
// particles the old preparation ended at 0.45 contacts per particle). Stops when both axes are within
// `tolerance` of the target and the assembly is in equilibrium (or max_steps); returns the steps.
std::int64_t affine_compaction(dem::World& world, double stress, double tolerance, std::int64_t max_steps) {
  auto& walls = world.walls();
  const double t = world.params().thickness;
  // Full rate: 1e-4 per step (10 /s). Near the target a strain e changes the stress by about kn e / t, so
  // a gain of 0.1 of that per step is stable.
  const double full = 1e-4;
  const double gain = 0.1 * stress * t / world.params().contact.kn;
  for (auto& w : walls) {
    w.control = dem::WallControl::kVelocity;
    w.velocity = 0.0;
  }
  std::int64_t steps = 0;
  for (; steps < max_steps; ++steps) {
    double strain[2];
    bool on_target = true;
    for (int a = 0; a < 2; ++a) {  // x: walls kLeft, kRight; y: kBottom, kTop
      const double s = 0.5 * (dem::wall_stress(walls[2 * a], t) + dem::wall_stress(walls[2 * a + 1], t));
      strain[a] = s < 0.5 * stress ? full : std::clamp(gain * (1.0 - s / stress), -full, full);
      on_target = on_target && std::abs(s / stress - 1.0) <= tolerance;
    }
    if (on_target && world.stats().unbalanced_force_ratio <= 0.05) break;
    const Vec2 c{0.5 * (walls[protocols::kLeft].point.x + walls[protocols::kRight].point.x),
                 0.5 * (walls[protocols::kBottom].point.y + walls[protocols::kTop].point.y)};
    auto map = [&](Vec2 x) {
      return Vec2{c.x + (1.0 - strain[0]) * (x.x - c.x), c.y + (1.0 - strain[1]) * (x.y - c.y)};
    };
    for (Vec2& x : world.particles().position) x = map(x);
    for (auto& w : walls) w.point = map(w.point);
    protocols::update_box_lengths(walls);
    world.step();
    protocols::update_box_lengths(walls);
  }
  return steps;
}

// A dense sample of n particles: frictionless homogeneous compaction to `stress` (Pa), then the box
// protocol's servo until every wall is within 5 % of the target (not timed). Mass scaling to a 10 us step
// makes the preparation short; the cost of a step does not depend on masses.
dem::World dense_sample(int n_particles, double stress, Preparation* prep, std::uint64_t seed = 42) {
  const auto t0 = std::chrono::steady_clock::now();
  protocols::Case c;
  c.sample.n_particles = n_particles;
  c.sample.seed = seed;
  c.test.kind = protocols::TestKind::kCompression;
  c.dem.local_damping = 0.7;
  c.dem.target_dt = 1e-5;
  dem::World world = protocols::build_world(c);
  world.set_friction(0.0);
  const std::int64_t max_steps = 60000;
  const std::int64_t affine = affine_compaction(world, stress, 0.05, max_steps);
  protocols::Compaction k;
  k.target_stress = stress;
  k.wall_speed = 0.1;
  k.servo_from = 0.0;  // servo from the first step
  k.servo_max_speed = 0.1;
  k.tolerance = 0.05;
  k.max_unbalanced = 0.05;
  k.max_steps = max_steps - affine;
  protocols::CompactionState st;
  protocols::compact_box(world, k, st, {});
  world.set_friction(c.dem.contact.friction);
  double mean_stress = 0.0;
  for (const auto& w : world.walls()) mean_stress += 0.25 * dem::wall_stress(w, world.params().thickness);
  *prep = {affine + st.steps, st.converged, mean_stress, seconds_since(t0)};
  return world;
}

void add_preparation(nlohmann::ordered_json& j, const Preparation& p) {
  j["preparation_steps"] = p.steps;
  j["preparation_converged"] = p.converged;
  j["preparation_wall_stress_pa"] = p.wall_stress_pa;
  j["preparation_s"] = p.seconds;
}

// CPU time of the whole process (all threads), s: on a shared machine it is not inflated by waiting for
// a core, so the per-CPU-second rates are the steadier figure.
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The fields every scenario reports (INTERFACE.md: scenario, particles, steps, threads, wall_s,
// particle_steps_per_s), plus the CPU-time figures.
nlohmann::ordered_json bench_record(const std::string& name, int n_particles, int steps, int threads,
                                    double wall_s, double cpu_s) {
  nlohmann::ordered_json j;
  j["scenario"] = name;
  j["particles"] = n_particles;
  j["steps"] = steps;
  j["threads"] = threads;
  j["wall_s"] = wall_s;
  j["particle_steps_per_s"] = static_cast<double>(n_particles) * steps / wall_s;
  j["cpu_s"] = cpu_s;
  j["particle_steps_per_cpu_s"] = static_cast<double>(n_particles) * steps / cpu_s;
  return j;
}

// Slow shear of a prepared dense sample: the top wall moves in at 1 % of the box height per second, the
// bottom wall stays, the lateral walls keep their servo.
void start_slow_shear(dem::World& world) {
  auto& walls = world.walls();
  walls[protocols::kTop].control = dem::WallControl::kVelocity;
  walls[protocols::kTop].velocity = 0.01 * protocols::box_height(walls);
  walls[protocols::kBottom].control = dem::WallControl::kVelocity;
  walls[protocols::kBottom].velocity = 0.0;
}

void shear_step(dem::World& world) {
  world.step();
  protocols::update_box_lengths(world.walls());
}

// `steps` steps of the slow shear; returns the wall-clock seconds.
double timed_steps(dem::World& world, int steps) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) shear_step(world);
  return seconds_since(t0);
}

// `steps` steps of `world`, each after one (untimed) step of every world in `others`; returns the time of
// world's own steps. Among copies of itself (same data volume, same branch outcomes) this measures what
// the caches cost; among other samples, what the processor's replay of a repeated outcome sequence is
// worth (see run_dem_scaling_bench).
double timed_steps_among(dem::World& world, std::vector<dem::World>& others, int steps) {
  double t = 0.0;
  for (int s = 0; s < steps; ++s) {
    for (dem::World& o : others) shear_step(o);
    const auto t0 = std::chrono::steady_clock::now();
    shear_step(world);
    t += seconds_since(t0);
  }
  return t;
}

}  // namespace

nlohmann::ordered_json run_dem_dense_bench(int n_particles, int threads, int steps) {
  omp_set_num_threads(threads);
  Preparation prep;
  dem::World world = dense_sample(n_particles, 1e6, &prep);
  auto& walls = world.walls();
  const double thickness = world.params().thickness;
  start_slow_shear(world);
  const std::int64_t builds0 = world.neighbour_list_builds();
  const double c0 = process_cpu_s();
  const double wall_s = timed_steps(world, steps);
  const double cpu_s = process_cpu_s() - c0;
  nlohmann::ordered_json j =
      bench_record("dem-dense-" + std::to_string(n_particles), n_particles, steps, threads, wall_s, cpu_s);
  j["contacts_per_particle"] = static_cast<double>(world.contacts().size()) / n_particles;
  j["wall_contacts_per_particle"] = static_cast<double>(world.wall_contacts().size()) / n_particles;
  // Narrow-phase tests per particle and step: the work of a step grows with it, so the per-particle rates
  // of two sample sizes compare like with like only at equal pair counts.
  j["neighbour_pairs_per_particle"] = static_cast<double>(world.neighbour_pairs()) / n_particles;
  j["coordination_number"] = world.stats().coordination;
  add_preparation(j, prep);
  double mean_stress = 0.0;
  for (const auto& w : walls) mean_stress += 0.25 * dem::wall_stress(w, thickness);
  j["wall_stress_mean_pa"] = mean_stress;
  j["unbalanced_force_ratio"] = world.stats().unbalanced_force_ratio;
  j["neighbour_list_builds"] = world.neighbour_list_builds();
  j["neighbour_list_builds_timed"] = world.neighbour_list_builds() - builds0;
  // The same at any thread count (the step is bit-reproducible): compare runs with --threads 1 and 2.
  j["state_hash"] = fmt::format("{:016x}", world.state_hash());
  return j;
}

namespace {

// Median of a few values.
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

nlohmann::ordered_json spread(const std::vector<double>& v) {
  nlohmann::ordered_json j;
  j["min"] = *std::min_element(v.begin(), v.end());
  j["median"] = median(v);
  j["max"] = *std::max_element(v.begin(), v.end());
  return j;
}

}  // namespace

namespace {

// dem-scaling's samples, and the chunks of its rounds: kSizes one-thread chunks, then the largest sample
// on several threads, then the 500 among copies of itself and among other samples.
constexpr int kScalingSizes[] = {500, 2000, 5000};
constexpr int kSizes = 3, kLargest = kSizes - 1;
constexpr int kParallel = kSizes, kCopies = kSizes + 1, kOthers = kSizes + 2, kChunks = kSizes + 3;
constexpr double kChunk = 150000.0;  // particle-steps

// The 500-particle sample once more, twice: among three copies of itself and among three other samples
// of 500 (seeds 43-45). Each group's four worlds hold the same amount of data; a copy steps in lockstep
// with the original (the step is deterministic), so its branches take the same outcomes, while another
// sample's take their own. Each group is stepped only by its own chunks, so the copies stay copies.
struct Among500 {
  dem::World copies_self;
  std::vector<dem::World> copies;
  dem::World others_self;
  std::vector<dem::World> others;
  std::vector<Preparation> preps;
};

Among500 among_500(const dem::World& sample) {
  Among500 a{sample, {sample, sample, sample}, sample, {}, {}};
  for (std::uint64_t seed = 43; seed <= 45; ++seed) {
    a.preps.emplace_back();
    a.others.push_back(dense_sample(500, 1e6, &a.preps.back(), seed));
    start_slow_shear(a.others.back());
  }
  return a;
}

// The JSON of dem-scaling: rates of the chunks' totals, ratios of the totals and the spread of the
// per-round ratios, and the work per particle of each sample.
nlohmann::ordered_json scaling_record(const std::vector<dem::World>& worlds,
                                      const std::vector<Preparation>& preps, const Among500& among,
                                      const std::vector<double>& total,
                                      const std::vector<std::vector<double>>& per_round, int rounds,
                                      int parallel) {
  const auto& sizes = kScalingSizes;
  const double work = rounds * kChunk;
  const int large = sizes[kLargest];
  const int steps = static_cast<int>(kChunk / large);
  nlohmann::ordered_json j =
      bench_record("dem-scaling", large, rounds * steps, parallel, total[kParallel], total[kParallel]);
  j.erase("cpu_s");  // the process CPU time would mix the one-thread and parallel chunks
  j.erase("particle_steps_per_cpu_s");
  j["rounds"] = rounds;
  j["particle_steps_per_chunk"] = kChunk;
  for (int k = 0; k < kSizes; ++k) j[fmt::format("rate_{}_1_thread", sizes[k])] = work / total[k];
  j[fmt::format("rate_{}_{}_threads", large, parallel)] = work / total[kParallel];
  j["rate_500_among_copies_1_thread"] = work / total[kCopies];
  j["rate_500_among_others_1_thread"] = work / total[kOthers];
  j["rate_5000_vs_500"] = total[0] / total[kLargest];
  j["rate_5000_vs_500_per_round"] = spread(per_round[0]);
  j["rate_5000_vs_2000"] = total[1] / total[kLargest];
  j["rate_5000_vs_2000_per_round"] = spread(per_round[1]);
  j["rate_5000_vs_500_among_others"] = total[kOthers] / total[kLargest];
  j["rate_5000_vs_500_among_others_per_round"] = spread(per_round[3]);
  j["rate_500_among_others_vs_copies_per_round"] = spread(per_round[4]);
  j["speedup_5000"] = total[kLargest] / total[kParallel];
  j["speedup_5000_per_round"] = spread(per_round[2]);
  bool converged = true;
  double prep_s = 0.0;
  for (int k = 0; k < kSizes; ++k) {
    const dem::World& w = worlds[k];
    j[fmt::format("neighbour_pairs_per_particle_{}", sizes[k])] =
        static_cast<double>(w.neighbour_pairs()) / sizes[k];
    j[fmt::format("contacts_per_particle_{}", sizes[k])] =
        static_cast<double>(w.contacts().size()) / sizes[k];
    converged = converged && preps[k].converged;
    prep_s += preps[k].seconds;
  }
  // The copies must have taken the same steps as the sample they were copied from (same state), else
  // "among copies" would not be the control it is meant to be.
  bool lockstep = true;
  for (const dem::World& w : among.copies)
    lockstep = lockstep && w.state_hash() == among.copies_self.state_hash();
  j["copies_in_lockstep"] = lockstep;
  for (const Preparation& p : among.preps) {
    converged = converged && p.converged;
    prep_s += p.seconds;
  }
  j["preparation_converged"] = converged;
  j["preparation_s"] = prep_s;
  return j;
}

}  // namespace

nlohmann::ordered_json run_dem_scaling_bench(int threads, int rounds) {
  // Dense samples of 500, 2000 and 5000 particles prepared as dem-dense-N (not timed), then rounds of
  // chunks of equal work (150,000 particle-steps each): every sample on one thread, then the largest on
  // `threads` threads (at least 2). A round takes about 1 s, so a shared machine whose speed changes from
  // run to run slows all chunks of a round alike, and their ratios are the measurement. Two more chunks
  // time the 500-particle sample among copies of itself and among other samples (Among500): the second is
  // slower, with the same data in the caches, because a processor replays the branch outcomes of a small
  // sample that repeats its step, and of four different samples it cannot. The 5000-particle sample has
  // no such advantage; "among others" is the fair 500 rate.
  const int parallel = std::max(threads, 2);
  rounds = std::max(rounds, 1);
  const auto& sizes = kScalingSizes;
  std::vector<dem::World> worlds;
  std::vector<Preparation> preps(kSizes);
  int steps[kSizes];
  omp_set_num_threads(parallel);  // the preparation is bit-identical at any thread count
  for (int k = 0; k < kSizes; ++k) {
    worlds.push_back(dense_sample(sizes[k], 1e6, &preps[k]));
    start_slow_shear(worlds.back());
    steps[k] = static_cast<int>(kChunk / sizes[k]);
  }
  Among500 among = among_500(worlds[0]);
  // Time of every chunk: [size] on one thread, [kSizes] for the largest in parallel, then the 500 among
  // copies and among others (one thread). The first round is not counted (buffers sized, caches and the
  // thread pool warm).
  std::vector<double> total(kChunks, 0.0);
  // 5000 vs 500, 5000 vs 2000, speed-up, 5000 vs 500 among others, 500 among others vs among copies
  std::vector<std::vector<double>> per_round(5);
  for (int r = 0; r <= rounds; ++r) {
    double t[kChunks];
    omp_set_num_threads(1);
    for (int k = 0; k < kSizes; ++k) t[k] = timed_steps(worlds[k], steps[k]);
    t[kCopies] = timed_steps_among(among.copies_self, among.copies, steps[0]);
    t[kOthers] = timed_steps_among(among.others_self, among.others, steps[0]);
    omp_set_num_threads(parallel);
    t[kParallel] = timed_steps(worlds[kLargest], steps[kLargest]);
    if (r == 0) continue;
    for (int k = 0; k < kChunks; ++k) total[k] += t[k];
    // Ratios within the round: per-particle rate of 5000 against 500 and 2000, the speed-up, and the
    // 500 among others against the 5000 and against the 500 among copies.
    per_round[0].push_back(t[0] / t[kLargest]);
    per_round[1].push_back(t[1] / t[kLargest]);
    per_round[2].push_back(t[kLargest] / t[kParallel]);
    per_round[3].push_back(t[kOthers] / t[kLargest]);
    per_round[4].push_back(t[kCopies] / t[kOthers]);
  }
  return scaling_record(worlds, preps, among, total, per_round, rounds, parallel);
}

namespace {

// One sample stepped in chunks, with or without a breakage check after every step, its time summed over
// the chunks.
struct Stepped {
  dem::World world;
  coupling::Crusher* crusher = nullptr;  // none: DEM only
  double wall_s = 0.0;
  double cpu_s = 0.0;
  std::int64_t events = 0;
  std::int64_t analysed = 0;  // in the timed steps
  std::int64_t screened = 0;
  // by each level of the screen (statics: budget, per element; solved forces: budget, per element)
  std::int64_t screened_level[screen::kLevels] = {};
};

// One untimed step of `s` (the other samples' chunks have evicted its data from the caches, which a run
// that does not alternate would not see), then `steps` timed ones; returns their wall time.
double chunk(Stepped& s, int steps) {
  s.world.step();
  if (s.crusher) s.events += static_cast<std::int64_t>(s.crusher->check(s.world, 0.0).size());
  const std::int64_t analysed0 = s.crusher ? s.crusher->n_analysed() : 0;
  const std::int64_t screened0 = s.crusher ? s.crusher->n_screened() : 0;
  std::int64_t level0[screen::kLevels] = {};
  for (int l = 0; l < screen::kLevels && s.crusher; ++l) level0[l] = s.crusher->n_screened_at_level(l + 1);
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = process_cpu_s();
  for (int k = 0; k < steps; ++k) {
    s.world.step();
    if (s.crusher) s.events += static_cast<std::int64_t>(s.crusher->check(s.world, 0.0).size());
  }
  const double wall = seconds_since(t0);
  s.wall_s += wall;
  s.cpu_s += process_cpu_s() - c0;
  if (s.crusher) {
    s.analysed += s.crusher->n_analysed() - analysed0;
    s.screened += s.crusher->n_screened() - screened0;
    for (int l = 0; l < screen::kLevels; ++l)
      s.screened_level[l] += s.crusher->n_screened_at_level(l + 1) - level0[l];
  }
  return wall;
}

}  // namespace

nlohmann::ordered_json run_breakage_bench(int n_particles, int threads, int steps) {
  omp_set_num_threads(threads);
  Preparation prep;
  dem::World world = dense_sample(n_particles, 2e6, &prep);
  coupling::BreakageConfig b;
  b.enabled = true;
  b.model.elastic.thickness = world.params().thickness;
  // Two crushers with their own FE models, built here (not timed): one screening as a run does, one
  // analysing every check in full (the screen off).
  coupling::Crusher screened(b), full(b);
  screened.check(world, 0.0);
  full.set_screening(false);
  dem::World primed = world;
  full.check(primed, 0.0);
  const std::size_t models = screened.n_models();
  // The same steps from the same state without checks and with screened checks, in alternating chunks
  // of steps / rounds (each after one untimed step): a change of the machine's speed then hits both alike,
  // and the per-round ratios show how much it moved them.
  // Together they fit the L3 cache, as in a run (the screen reads a few kB of each model). The full
  // analyses, which stream whole models (~0.25 MB each) and would evict the screen's data, run after,
  // in one go.
  Stepped dem_only{world}, with_screen{world, &screened}, exact{world, &full};
  const int rounds = std::max(1, std::min(10, steps));
  std::vector<double> ratio;
  for (int r = 0; r < rounds; ++r) {
    const int n = steps * (r + 1) / rounds - steps * r / rounds;
    const double t_dem = chunk(dem_only, n);
    ratio.push_back(chunk(with_screen, n) / t_dem);
  }
  for (int r = 0; r < rounds; ++r) chunk(exact, steps * (r + 1) / rounds - steps * r / rounds);
  const std::int64_t analysed = with_screen.analysed;
  nlohmann::ordered_json j = bench_record("biaxial-wb-" + std::to_string(n_particles), n_particles, steps,
                                          threads, with_screen.wall_s, with_screen.cpu_s);
  j["rounds"] = rounds;
  j["checks_per_s"] = static_cast<double>(analysed) / with_screen.wall_s;
  j["dem_only_wall_s"] = dem_only.wall_s;
  j["step_cost_ratio"] = with_screen.wall_s / dem_only.wall_s;
  j["step_cost_ratio_per_round"] = spread(ratio);
  j["dem_only_cpu_s"] = dem_only.cpu_s;
  j["step_cost_ratio_cpu"] = with_screen.cpu_s / dem_only.cpu_s;
  j["analysed_per_step"] = static_cast<double>(analysed) / steps;
  j["screened_fraction"] =
      static_cast<double>(with_screen.screened) / static_cast<double>(std::max<std::int64_t>(1, analysed));
  // Of the screened checks, the shares that each level settled: statics (two pins, no support solve),
  // the budget slack on the solved forces, the per-element bounds.
  auto& levels = j["screened_level_fractions"] = nlohmann::ordered_json::array();
  for (std::int64_t c : with_screen.screened_level)
    levels.push_back(static_cast<double>(c) /
                     static_cast<double>(std::max<std::int64_t>(1, with_screen.screened)));
  j["exact_wall_s"] = exact.wall_s;
  j["step_cost_ratio_exact"] = exact.wall_s / dem_only.wall_s;
  j["step_cost_ratio_exact_cpu"] = exact.cpu_s / dem_only.cpu_s;
  j["screen_speedup_cpu"] = exact.cpu_s / with_screen.cpu_s;
  j["same_result_with_and_without_screen"] =
      with_screen.world.state_hash() == exact.world.state_hash() && with_screen.events == exact.events;
  j["fe_models"] = models;
  j["break_events"] = with_screen.events;
  add_preparation(j, prep);
  return j;
}

}  // namespace talus::app
