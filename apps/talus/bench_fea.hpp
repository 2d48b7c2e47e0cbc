#pragma once
// `talus bench --scenario fea-check`: analyses per second of cached 200-element particles under new loads.
#include <nlohmann/json.hpp>

namespace talus::app {

// Returns {scenario: "fea-check", particles, steps, threads, wall_s, particle_steps_per_s, checks_per_s,
// checks_per_s_per_thread, first_analysis_s, speedup_vs_first, support, elements_per_particle, ...}.
nlohmann::ordered_json run_fea_check_bench(int threads);

}  // namespace talus::app
