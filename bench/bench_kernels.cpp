// Google Benchmark kernels of the engine: one time step of a bonded lattice (with the
// pay-for-what-you-use variants) and the cell-list neighbour search. The standard full-size figure is
// `rockdem bench`; these are for profiling single parts (e.g. under perf or callgrind).
#include <benchmark/benchmark.h>

#include "engine/lattice.h"
#include "engine/neighbor_search.h"
#include "engine/simulation.h"

namespace rockdem {
namespace {

Specimen lattice(int side, bool bonded) {
  LatticeOptions o;
  o.nx = o.ny = side;
  o.nz = 2 * side;
  o.origin = Vec3::Constant(3.5e-3);
  o.position_jitter = 0.002;
  o.radius_jitter = 0.02;
  o.bond_gap = bonded ? 0.05 : -1.0;
  return make_lattice(o);
}

// args: side, threads, variant (0 full, 1 no bonds, 2 no rotation, 3 frictionless)
void BM_Step(benchmark::State& state) {
  const int side = static_cast<int>(state.range(0));
  const int variant = static_cast<int>(state.range(2));
  const auto s = lattice(side, variant != 1);
  SimulationParams p;
  p.integration.threads = static_cast<int>(state.range(1));
  p.integration.rotation = variant != 2;
  if (variant == 3) p.contact.friction = 0.0;
  Simulation sim(s, p);
  sim.add_wall(s.box.lo, Vec3::UnitZ());
  const auto top = sim.add_wall(s.box.hi, -Vec3::UnitZ());
  sim.set_wall_velocity(top, Vec3(0, 0, -0.03));
  sim.step(20);
  for (auto _ : state) sim.step(10);
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 10.0 * static_cast<double>(s.size()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Step)
    ->ArgNames({"side", "threads", "variant"})
    ->Args({14, 1, 0})->Args({14, 2, 0})->Args({14, 1, 1})->Args({14, 1, 2})->Args({14, 1, 3})->Args({7, 1, 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_CellList(benchmark::State& state) {
  const auto s = lattice(static_cast<int>(state.range(0)), false);
  CellList cells;
  std::vector<std::uint32_t> pi, pj;
  for (auto _ : state) {
    cells.pairs(s.position, s.radius, 0.7e-3, static_cast<int>(state.range(1)), pi, pj);
    benchmark::DoNotOptimize(pi.data());
  }
  state.counters["pairs"] = static_cast<double>(pi.size());
}
BENCHMARK(BM_CellList)->ArgNames({"side", "threads"})->Args({14, 1})->Args({14, 2})->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rockdem

BENCHMARK_MAIN();
