#pragma once
// Random dense packing by radius growth (seed 001: "generated through particle growing, stabilizing and
// adding parallel bond"; the procedure follows Potyondy & Cundall 2004, section 3.1):
//  1. radii drawn from the size distribution until the spheres fill (1 - target porosity) of the box;
//  2. centres placed at random without overlap at reduced radii (initial_radius_factor x final), inside
//     the six walls (platens z, side walls x and y);
//  3. radii grown to their final values in growth_stages stages of steps_per_stage steps, velocities zeroed
//     at each stage, stopping early once the packing has jammed (4 touching contacts per particle) and
//     growing on in 0.5 % stages if it is still loose at the target porosity;
//  4. stress installation and stabilisation: a servo scales all radii by a common factor (centres kept)
//     every 50 steps until the mean wall stress is within stress_tolerance of locked_in_stress and the
//     unbalanced-force ratio (mean |net force| / mean contact force, the engine's unbalanced_force_ratio)
//     is below unbalanced_tolerance at the same time;
//  5. floaters (fewer than floater_min_contacts touching contacts, walls included) counted and, if asked,
//     removed (one pass);
//  6. bonded: a parallel bond for every pair with gap <= bond_gap_tolerance x D (bonding.h).
// Everything random comes from the scene seed (sizes, positions, bond strengths: seeding.h) and the engine is
// deterministic for any thread count, so the same seed gives the same specimen bit for bit.
#include "engine/params.h"
#include "specimen/bond_strength.h"
#include "specimen/particle_sizes.h"
#include "specimen/specimen.h"
#include "specimen/specimen_metrics.h"

#include <cstdint>
#include <string>

namespace rockdem {

struct RandomDensePackingParams {
  Box box{Vec3::Zero(), Vec3(0.1, 0.1, 0.2)};  // m (seed 001: 100 x 100 x 200 mm)
  SizeDistribution sizes = SizeDistribution::seed001(7e-3);
  double target_porosity = 0.37;        // box porosity of the final radii, sets the number of particles
  double initial_radius_factor = 0.5;   // radii at placement / final radii
  int growth_stages = 20;
  int steps_per_stage = 200;
  double unbalanced_tolerance = 2e-2;   // stabilised when the unbalanced-force ratio is below this (1e-2: 2.8 x the steps)
  double locked_in_stress = 1e6;        // Pa, compressive mean wall stress after stress installation (0.5 % of the seed-001 UCS)
  double stress_tolerance = 0.2;        // relative
  unsigned floater_min_contacts = 3;    // a particle with fewer contacts is a floater
  bool remove_floaters = false;        // floaters are reported; removal is optional
  double bond_gap_tolerance = 1e-4;     // x mean diameter D: pairs with gap <= this are bonded (and count as contacts)
  bool bond = true;
  StrengthModel strengths;
  std::uint64_t seed = 1;
  std::int64_t max_steps = 2'000'000;   // total engine steps before giving up (error)

  // Engine parameters during genesis: seed-001 contact (Kn = pi D E / 4, Ks = 0.2 Kn, e = 0.015) with a low
  // friction mu = 0.1 (the experiment uses its own, seed 001: 0.5), rotation on, PFC-style local damping
  // 0.7 to settle quickly, time step adapted at every neighbour rebuild as the radii grow.
  // Why mu = 0.1 (docs/architecture.md): frictionless packings near jamming relax extremely slowly (485 000
  // steps against 12 000 for 383 spheres), mu = 0.5 gives loose packings (interior porosity 0.55 against 0.44).
  SimulationParams engine = default_engine();
  static SimulationParams default_engine();

  std::string to_toml() const;
};

struct RandomDensePackingReport {
  std::size_t particles_placed = 0;
  std::size_t floaters_found = 0;    // fewer than floater_min_contacts contacts (walls included) after stabilisation
  std::size_t floaters_removed = 0;  // floaters_found if remove_floaters, else 0
  double radius_scale = 1.0;      // final radii / drawn radii (growth stopped early, grown on, stress installation)
  Vec3 wall_stress = Vec3::Zero();  // Pa, compressive mean stress on the x, y and z walls
  double locked_in_stress = 0.0;  // Pa, mean of the three
  double unbalanced_ratio = 0.0;  // at the end of stabilisation
  int stress_iterations = 0;      // servo updates (chunks of 50 steps)
  std::int64_t steps = 0;         // engine steps in all
  int threads = 0;                // OpenMP threads the genesis engine ran on (the specimen does not depend on it)
  double wall_seconds = 0.0;      // genesis time (steady clock; for reports only)
  // Of the final (bonded) specimen, without walls, gap tolerance = bond gap tolerance; metrics.floaters
  // counts sphere-sphere contacts only, so it includes particles that a wall held in genesis.
  SpecimenMetrics metrics;
};

// Throws std::runtime_error (naming the stage) when max_steps is exhausted or the stress cannot be reached.
Specimen random_dense_packing(const RandomDensePackingParams& params, RandomDensePackingReport* report = nullptr);

}  // namespace rockdem
