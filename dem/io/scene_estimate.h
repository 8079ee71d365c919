#pragma once
// What a scene implies before anything runs: particle and bond counts, the critical time step, steps,
// memory. Closed-form estimates from the scene alone (the engine knows the exact values once the specimen
// exists); `rockdem check` prints them and the parser uses critical_dt to reject a fixed dt above it.
#include <string>

#include "io/scene.h"

namespace rockdem {

struct SceneEstimate {
  double porosity = 0.0;            // -, the packing's (regular: exact lattice value; random: target)
  double mean_cubed_diameter = 0.0; // m^3, E[d^3] of the size distribution
  double particles = 0.0;           // (1 - n) L B H / (pi E[d^3] / 6)
  double coordination = 0.0;        // bonds per particle assumed (lattice: exact; random dense: 6)
  double bonds = 0.0;               // particles * coordination / 2 (surface deficit ignored: an upper bound)
  double contact_kn = 0.0;          // N/m, Kn = pi D E / 4 (seed 001)
  double bond_kn_area = 0.0;        // N/m, kn-bar * A of a bond between two smallest particles
  double critical_dt = 0.0;         // s, smallest particle with 12 bonded neighbours (VALIDATION_NOTES)
  double density_scaling = 1.0;     // -, numerics.density_scaling (inertial / physical mass)
  double equivalent_speed = 0.0;    // m/s, sqrt(s) x platen speed: the speed whose inertia the run has
  double dt = 0.0;                  // s, fixed_dt or safety_factor * critical_dt
  double simulated_time = 0.0;      // s, up to the strain limit (cyclic: plus unload/reload travel)
  double steps = 0.0;               // simulated_time / dt
  double genesis_steps = 0.0;       // a random dense genesis: genesis_expected_steps (its cost model); else 0
  double memory_bytes = 0.0;        // rough: per-particle and per-bond state plus neighbour lists
};

SceneEstimate estimate_scene(const Scene& s);

// Run time from the engine's throughput on one thread (docs/performance.md, "Run-time estimate": 6.4-6.5 M
// with `rockdem bench --threads 1` on the 2-core development machine, 5.9 M for the default scene's loop with
// its platens, measurement and output, 2026-12-15). A rough figure: the contact count and the machine's own
// speed (+-20 % from minute to minute there) change it.
constexpr double kParticleStepsPerSecondOneThread = 6.0e6;
double estimated_run_seconds(const SceneEstimate& e);

// Limits above which `rockdem run` refuses a scene unless --force is given.
constexpr double kMemoryLimitBytes = 20.0 * 1024.0 * 1024.0 * 1024.0;  // 20 GiB
constexpr double kRunTimeLimitSeconds = 48.0 * 3600.0;                 // 48 h
// Empty when the estimate is within the limits; otherwise one line naming what exceeds which limit.
std::string resource_problem(const SceneEstimate& e);
// The estimate as aligned "name: value" lines for `rockdem check`.
std::string format_estimate(const SceneEstimate& e);

}  // namespace rockdem
