#pragma once
// Built-in performance scenarios of `talus bench`. Each returns one JSON object with at least
// scenario, particles, steps, threads, wall_s, particle_steps_per_s.
#include <nlohmann/json.hpp>

namespace talus::app {

// A dense assembly confined by servo walls and sheared slowly (top wall moving down), no breakage.
// The preparation (compaction) is not timed.
nlohmann::ordered_json run_dem_dense_bench(int n_particles, int threads, int steps);

// The cost of a step against the sample size and the thread count, measured so that a machine whose
// speed drifts cannot fake either: the samples of run_dem_dense_bench at 500, 2000 and 5000 particles
// stepped in alternating chunks of equal work (each on one thread, then 5000 on max(threads, 2)),
// `rounds` times. Reports the per-particle rate of 5000 over 500 and over 2000 (1 = linear cost) and
// the speed-up.
nlohmann::ordered_json run_dem_scaling_bench(int threads, int rounds);

// 500 particles compacted to 2 MPa by servo walls, then `steps` DEM-only steps and `steps` steps with a
// breakage check of every loaded particle after each step, from the same state; reports both costs and
// their ratio (the FE models are built before timing).
nlohmann::ordered_json run_breakage_bench(int n_particles, int threads, int steps);

// One whole biaxial test of the reference set-up without breakage (500 particles, walls, 2 MPa, to
// 20 % axial strain), timed per stage, at the current defaults and then at the previous rate and damping:
// steps, wall time and particle-steps per second of each stage, and the ratios of shear steps and time.
nlohmann::ordered_json run_biaxial_nb_bench(int threads);

}  // namespace talus::app
