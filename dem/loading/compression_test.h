#pragma once
// The compression experiment: a scene in, a complete uniaxial (or cyclic) platen test out.
//
//   specimen  = specimen_from_scene(scene)            genesis or a stored specimen
//   sim       = Simulation(specimen, params)          engine, with the bottom platen fixed, top platen moving
//   every control interval (measurement.series_interval):
//     command = protocol.update(state)                monotonic or cyclic (loading/protocol.h)
//     sim.step(n)                                     n = interval / dt steps
//     state   = stress from platen forces / A_e, strain from platen gap, AE events, ν from measurement particles
//     record a series row, events, and snapshots when due; flush periodically
//   summarise: UCS, E, ν, breaks, orientations, failure plane, Kaiser cycles, energy closure, quasi-static checks
#include <cstdio>
#include <string>

#include "io/summary.h"

namespace rockdem {

struct Scene;

struct RunOptions {
  std::string out_dir;       // where run.h5, run.xdmf, summary.json go (empty: scene's output.directory)
  int threads = -1;          // < 0: the scene's numerics.threads
  std::FILE* log = stdout;   // progress and messages; nullptr: silent
};

struct RunResult {
  Summary summary;
  std::string out_dir;
  bool completed = false;    // false when the run stopped on an error (blow-up); what was recorded is kept
  std::string error;         // the error message when !completed
};

// Runs the experiment and writes its outputs (the ones the scene asks for). Throws SceneError-free
// std::exceptions only for setup failures (bad specimen file, time step above critical).
RunResult run_compression_test(const Scene& scene, const RunOptions& options);

}  // namespace rockdem
