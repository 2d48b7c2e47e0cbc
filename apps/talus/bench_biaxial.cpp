// `talus bench --scenario biaxial-nb-500`: one whole biaxial test of the reference set-up without breakage,
// timed stage by stage, at the current defaults and at the previous rate and damping, one after the other.
#include <omp.h>

#include <chrono>
#include <string>
#include <vector>

#include "bench.hpp"
#include "io/case_config.hpp"
#include "protocols/run.hpp"

namespace talus::app {

namespace {

// The reference set-up of the study (examples/biaxial_paper.toml's sample and material, between walls)
// without breakage; the other test keys are left at their defaults.
constexpr const char* kCase = R"(name = "biaxial-nb-500"
[sample]
n_particles = 500
seed = 1
d_min = "2 mm"
d_max = "4 mm"
thickness = "1 cm"
[material]
density = "2500 kg/m3"
kn = "2e7 N/m"
ks = "2e7 N/m"
friction = 0.5
local_damping = 0.7
[dem]
target_dt = "2e-6 s"
[breakage]
enabled = false
[test]
kind = "biaxial"
boundary = "walls"
confining_pressure = "2 MPa"
axial_strain_max = 0.2
[output]
vtk_every = 0
)";

// Steps and wall time of each stage, in the order the stages come.
class StageClock : public protocols::Observer {
 public:
  struct Stage {
    std::string name;
    std::int64_t steps = 0;
    double wall_s = 0;
    std::int64_t particle_steps = 0;
  };
  std::vector<Stage> stages;

  void on_step(const dem::World& world, const protocols::StepInfo& info) override {
    const auto now = std::chrono::steady_clock::now();
    if (stages.empty() || stages.back().name != info.stage) {
      stages.push_back({std::string(info.stage)});
      last_ = now;
    }
    Stage& s = stages.back();
    s.wall_s += std::chrono::duration<double>(now - last_).count();
    ++s.steps;
    s.particle_steps += static_cast<std::int64_t>(world.particles().size_n());
    last_ = now;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

nlohmann::ordered_json run_one(const std::vector<std::string>& overrides, int threads) {
  io::LoadedCase loaded = io::load_case_text(kCase, "biaxial-nb-500", overrides);
  loaded.value.threads = threads;
  dem::World world = protocols::build_world(loaded.value);
  StageClock clock;
  const auto t0 = std::chrono::steady_clock::now();
  const protocols::RunOutcome out = protocols::run_case(loaded.value, world, clock);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::ordered_json j;
  j["overrides"] = overrides;
  j["completed"] = out.completed;
  j["stop_reason"] = out.stop_reason;
  j["steps"] = out.steps;
  j["wall_s"] = wall;
  std::int64_t particle_steps = 0;
  for (const auto& s : clock.stages) {
    // on_step is also called once before the shear's first step (its initial state): that call is no step.
    j["stages"][s.name] = {
        {"steps", s.steps},
        {"wall_s", s.wall_s},
        {"particle_steps_per_s", s.wall_s > 0 ? static_cast<double>(s.particle_steps) / s.wall_s : 0.0}};
    particle_steps += s.particle_steps;
  }
  j["particle_steps_per_s"] = wall > 0 ? static_cast<double>(particle_steps) / wall : 0.0;
  return j;
}

}  // namespace

nlohmann::ordered_json run_biaxial_nb_bench(int threads) {
  omp_set_num_threads(threads);
  nlohmann::ordered_json j;
  j["scenario"] = "biaxial-nb-500";
  j["particles"] = 500;
  j["threads"] = threads;
  const nlohmann::ordered_json current = run_one({}, threads);
  // The previous defaults' rate and damping: the effective inertial number they gave at the start of
  // shear (2.9e-3), damping against rest, the servo on the boundary's stress.
  const nlohmann::ordered_json previous = run_one(
      {"test.inertial_number=2.9e-3", "material.local_damping_frame=rest", "test.servo_stress=boundary"},
      threads);
  j["steps"] = current["steps"];
  j["wall_s"] = current["wall_s"];
  j["particle_steps_per_s"] = current["particle_steps_per_s"];
  j["current_defaults"] = current;
  j["previous_rate_and_damping"] = previous;
  const double shear_now =
      current["stages"].value("shear", nlohmann::ordered_json::object()).value("steps", 0.0);
  const double shear_before =
      previous["stages"].value("shear", nlohmann::ordered_json::object()).value("steps", 0.0);
  j["shear_steps_ratio"] = shear_before > 0 ? shear_now / shear_before : 0.0;
  j["wall_ratio"] = current["wall_s"].get<double>() / previous["wall_s"].get<double>();
  return j;
}

}  // namespace talus::app
