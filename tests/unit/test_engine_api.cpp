// The Simulation API that genesis and the experiment layer use: radius growth, servo walls, unbalanced
// force ratio and contact counts, rotation switched off, break events since the last call, export to a
// Specimen, and no heap allocation inside the time loop after warm-up.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "engine/lattice.h"
#include "engine/simulation.h"

// Counting allocator for the whole test binary; it only counts while g_counting is set.
namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

#if defined(__SANITIZE_ADDRESS__)  // gcc
#define ROCKDEM_TEST_ASAN 1
#elif defined(__has_feature)  // clang
#if __has_feature(address_sanitizer)
#define ROCKDEM_TEST_ASAN 1
#endif
#endif

#if defined(ROCKDEM_TEST_ASAN)
// Under AddressSanitizer operator new/delete stay ASan's own: replacing them would turn off its
// new/delete and new[]/delete mismatch checks for the whole unit-test binary, so the release and debug
// builds count instead. (ASan's allocator hook, __sanitizer_install_malloc_and_free_hooks, would count
// malloc too, and then sees libgomp allocate a team on every `omp parallel` whose `if` clause is false,
// e.g. every parallel_chunks call on 512 items or fewer: 3051 in this test's 1500 steps; reported for
// engine/parallel.h.)
constexpr bool kCountingAllocations = false;
#else
constexpr bool kCountingAllocations = true;
// Replacement global operator new/delete over malloc/free (operator new[], delete[] and the nothrow
// forms forward to these). noinline: gcc 12 otherwise inlines one half into a caller that also sees the
// other (new + free, malloc + operator delete) and reports -Wmismatched-new-delete, a false positive
// (at -O2, i.e. the sanitize preset's RelWithDebInfo, inlining delete; at -O3 inlining new).
[[gnu::noinline]] void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace rockdem {
namespace {

constexpr double kR = 3.5e-3;

Specimen bonded_column() {
  LatticeOptions o;
  o.nx = 2;
  o.ny = 2;
  o.nz = 5;
  o.position_jitter = 0.002;
  o.radius_jitter = 0.02;
  o.bond_gap = 0.05;
  return make_lattice(o);
}

TEST(EngineApi, NoAllocationInTheTimeLoopAfterWarmUp) {
  if (!kCountingAllocations) GTEST_SKIP() << "allocation counting is off under AddressSanitizer (see above)";
  const auto s = bonded_column();
  SimulationParams p;
  p.integration.threads = 2;
  p.integration.local_damping = 0.1;
  Simulation sim(s, p);
  sim.add_wall(s.box.lo, Vec3::UnitZ());
  const auto top = sim.add_wall(s.box.hi, -Vec3::UnitZ());
  sim.set_wall_velocity(top, Vec3(0, 0, -20.0));  // fast: neighbour rebuilds and breaks in the window
  sim.step(200);
  const auto rebuilds = sim.neighbor_rebuilds();
  const auto breaks = sim.break_events().size();
  g_allocations = 0;
  g_counting = true;
  sim.step(1500);
  g_counting = false;
  EXPECT_GT(sim.neighbor_rebuilds(), rebuilds);
  EXPECT_GT(sim.break_events().size(), breaks);
  EXPECT_EQ(g_allocations.load(), 0);
}

TEST(EngineApi, RadiusGrowthMakesContactsAndUpdatesMass) {
  Specimen s;
  s.id = {1, 2};
  s.position = {Vec3::Zero(), Vec3(2.2 * kR, 0, 0)};
  s.radius = {kR, kR};
  SimulationParams p;
  p.integration.adapt_dt = true;
  Simulation sim(s, p);
  EXPECT_EQ(sim.touching_contacts(), 0u);
  const auto rebuilds = sim.neighbor_rebuilds();
  for (int k = 1; k <= 100; ++k) {
    for (std::size_t q = 0; q < 2; ++q) sim.set_radius(q, kR * (1.0 + 0.0015 * k));
    sim.step(10);
  }
  const double r = kR * 1.15;
  EXPECT_NEAR(sim.mass(0), 2630 * 4.0 / 3.0 * M_PI * r * r * r, 1e-12 * sim.mass(0));
  EXPECT_NEAR(sim.inertia(0), 0.4 * sim.mass(0) * r * r, 1e-12 * sim.inertia(0));
  EXPECT_GT(sim.neighbor_rebuilds(), rebuilds);  // growth counts as drift for the Verlet skin
  EXPECT_GT(sim.touching_contacts() + (sim.velocity(1).x() > 0 ? 1u : 0u), 0u);
  EXPECT_GT(sim.velocity(1).x(), 0.0);  // pushed apart by the contact that formed
  EXPECT_LT(sim.velocity(0).x(), 0.0);
}

// One sphere pressed equally between two walls is in equilibrium (ratio 0, two contacts); pressed
// against one wall only, its net force is its contact force (ratio 1, one contact).
TEST(EngineApi, UnbalancedForceRatioAndContactCount) {
  Specimen s;
  s.id = {7};
  s.position = {Vec3::Zero()};
  s.radius = {kR};
  SimulationParams p;
  {
    Simulation sim(s, p);
    sim.add_wall(Vec3(0, 0, -kR + 1e-6), Vec3::UnitZ());
    sim.add_wall(Vec3(0, 0, kR - 1e-6), -Vec3::UnitZ());
    sim.step(1);
    EXPECT_EQ(sim.contact_count(0), 2u);
    EXPECT_NEAR(sim.unbalanced_force_ratio(), 0.0, 1e-12);
  }
  {
    Simulation sim(s, p);
    sim.add_wall(Vec3(0, 0, -kR + 1e-6), Vec3::UnitZ());
    sim.step(1);
    EXPECT_EQ(sim.contact_count(0), 1u);
    EXPECT_NEAR(sim.unbalanced_force_ratio(), 1.0, 1e-12);
  }
}

// The servo drives the compressive force on the top platen to its target.
TEST(EngineApi, ServoWallReachesTargetForce) {
  const auto s = bonded_column();
  SimulationParams p;
  p.integration.local_damping = 0.5;
  Simulation sim(s, p);
  sim.add_wall(s.box.lo, Vec3::UnitZ());
  const auto top = sim.add_wall(s.box.hi + Vec3(0, 0, 1e-5), -Vec3::UnitZ());
  const double target = 2000.0;  // N
  sim.set_wall_servo(top, target, 2e-5, 0.5);
  // 45 000 steps of 0.5 x critical (the critical step includes the dashpot factor 0.48 for e = 0.015).
  sim.step(45000);
  double mean = 0.0;
  for (int k = 0; k < 100; ++k) {
    sim.step(10);
    mean += sim.wall_normal_force(top) / 100;
  }
  EXPECT_NEAR(mean, target, 0.02 * target);
  EXPECT_LT(sim.wall_displacement(top).z(), 0.0);  // it moved down to load the column
}

TEST(EngineApi, RotationOffIntegratesNoSpin) {
  SimulationParams p;
  p.integration.rotation = false;
  const auto s = bonded_column();
  Simulation sim(s, p);
  for (std::size_t k = 0; k < sim.size(); ++k) sim.set_velocity(k, Vec3(0.01 * static_cast<double>(k % 3), 0, 0));
  sim.step(500);
  double fmax = 0.0;
  for (std::size_t k = 0; k < sim.size(); ++k) {
    EXPECT_EQ(sim.angular_velocity(k).norm(), 0.0);
    fmax = std::max(fmax, sim.force(k).norm());
  }
  EXPECT_GT(fmax, 0.0);
}

TEST(EngineApi, NewBreakEventsAndExport) {
  Specimen s;
  s.id = {10, 20, 30};
  s.position = {Vec3::Zero(), Vec3(2 * kR + 1e-6, 0, 0), Vec3(4 * kR + 2e-6, 0, 0)};
  s.radius = {kR, kR, kR};
  s.bonds = {{10, 20, 50e6, 125e6}, {20, 30, 50e6, 125e6}};
  SimulationParams p;
  p.integration.dt = 1e-7;
  Simulation sim(s, p);
  for (std::size_t k = 0; k < 3; ++k) sim.set_fixed(k, true);
  sim.set_velocity(sim.index_of(30), Vec3(0.05, 0, 0));  // only the bond 20-30 is pulled
  EXPECT_TRUE(sim.new_break_events().empty());
  sim.step(2000);
  const auto first = sim.new_break_events();
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0].bond, 1u);
  EXPECT_TRUE(sim.new_break_events().empty());
  EXPECT_EQ(sim.intact_bonds(), 1u);
  EXPECT_EQ(sim.bond_count(sim.index_of(20)), 1u);
  EXPECT_EQ(sim.broken_bond_count(sim.index_of(30)), 1u);
  const Specimen out = sim.to_specimen();
  ASSERT_EQ(out.bonds.size(), 1u);
  EXPECT_EQ(out.bonds[0].a, 10u);
  EXPECT_EQ(out.bonds[0].b, 20u);
  EXPECT_EQ(out.position[sim.index_of(30)], sim.position(sim.index_of(30)));
  EXPECT_THROW(sim.index_of(99), std::out_of_range);
}

TEST(EngineApi, BadInputIsRefusedWithAMessage) {
  Specimen s;
  s.id = {1, 1};
  s.position = {Vec3::Zero(), Vec3(1, 0, 0)};
  s.radius = {kR, kR};
  EXPECT_THROW(Simulation(s, SimulationParams{}), std::invalid_argument);  // duplicate ids
  s.id = {1, 2};
  s.bonds = {{1, 3, 1e6, 1e6}};
  EXPECT_THROW(Simulation(s, SimulationParams{}), std::invalid_argument);  // unknown particle in a bond
  s.bonds.clear();
  SimulationParams p;
  p.bond.law = "glue";
  s.bonds = {{1, 2, 1e6, 1e6}};
  try {
    Simulation sim(s, p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("parallel_bond"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rockdem
