// Random dense packing by radius growth on the engine: the stated targets (stress, balance, particle count
// from the porosity, size distribution) are reached, the packing is geometrically sound, and it is
// reproducible from its seed.
#include "io/scene.h"
#include "specimen/contact_pairs.h"
#include "specimen/from_scene.h"
#include "specimen/random_dense_packing.h"
#include "specimen/sample_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <numbers>

namespace rockdem {
namespace {

// A small prism (30 x 30 x 60 mm, about 150 spheres of D = 7 mm) so that a genesis takes well under a
// second. Genesis time varies a lot with the seed (docs/performance.md), and with the defaults (1 MPa,
// ratio 1e-2) a box this small takes 50 000 to 170 000 steps; a higher locked-in stress and a looser
// ratio make it 7 000 to 40 000. The checks are relative to these parameters and hold for any seed.
RandomDensePackingParams small_params(std::uint64_t seed) {
  RandomDensePackingParams p;
  p.box = {Vec3::Zero(), Vec3(0.03, 0.03, 0.06)};
  p.target_porosity = 0.45;  // looser than the seed-001 default: walls dominate a box this small
  p.locked_in_stress = 5e6;
  p.unbalanced_tolerance = 3e-2;
  p.seed = seed;
  p.engine.integration.threads = 1;
  return p;
}

struct Genesis {
  Specimen specimen;
  RandomDensePackingReport report;
};

const Genesis& genesis(std::uint64_t seed, bool remove_floaters = false) {
  static std::map<std::pair<std::uint64_t, bool>, Genesis> cache;
  auto it = cache.find({seed, remove_floaters});
  if (it == cache.end()) {
    RandomDensePackingParams p = small_params(seed);
    p.remove_floaters = remove_floaters;
    Genesis g;
    g.specimen = random_dense_packing(p, &g.report);
    it = cache.emplace(std::make_pair(seed, remove_floaters), std::move(g)).first;
  }
  return it->second;
}

TEST(SpecimenRandomDense, ReachesStressAndBalance) {
  const RandomDensePackingParams p = small_params(4);
  const auto& g = genesis(4);
  EXPECT_LT(g.report.unbalanced_ratio, p.unbalanced_tolerance);
  EXPECT_NEAR(g.report.locked_in_stress, p.locked_in_stress, p.stress_tolerance * p.locked_in_stress);
  // Isotropic: each axis within a factor 2 of the mean in a box of only 4 x 4 x 6 diameters.
  for (int k = 0; k < 3; ++k) {
    EXPECT_GT(g.report.wall_stress[k], 0.5 * g.report.locked_in_stress) << "axis " << k;
    EXPECT_LT(g.report.wall_stress[k], 2.0 * g.report.locked_in_stress) << "axis " << k;
  }
  EXPECT_GT(g.report.steps, 0);
}

TEST(SpecimenRandomDense, ParticleCountFollowsTheTargetPorosity) {
  // Without floater removal every placed particle is kept; undoing the common stress-installation factor
  // gives the drawn radii: their volume just reaches (1 - n) V_box, one particle fewer does not.
  const RandomDensePackingParams p = small_params(4);
  const auto& g = genesis(4);
  ASSERT_EQ(g.specimen.size(), g.report.particles_placed);
  double v = 0.0, last = 0.0;
  for (double r : g.specimen.radius) {
    last = 4.0 / 3.0 * std::numbers::pi * std::pow(r / g.report.radius_scale, 3);
    v += last;
  }
  const double target = (1.0 - p.target_porosity) * p.box.size().prod();
  EXPECT_GE(v, target * (1.0 - 1e-12));
  // Radii are in id order and the last id is the last drawn.
  EXPECT_LT(v - last, target);
  // Sizes: KS against the truncated normal of the diameters (alpha = 1e-3, fixed seed).
  const Distribution d = p.sizes.diameters();
  std::vector<double> diameters;
  for (double r : g.specimen.radius) diameters.push_back(2.0 * r / g.report.radius_scale);
  EXPECT_GT(ks_test(diameters, [&](double x) { return d.cdf(x); }).p, 1e-3);
}

TEST(SpecimenRandomDense, GeometryIsSound) {
  const RandomDensePackingParams p = small_params(4);
  const auto& g = genesis(4);
  const Specimen& s = g.specimen;
  ASSERT_GT(s.size(), 50u);
  // Mean contact force at 5 MPa is about sigma D^2 = 250 N, so with Kn = pi D E / 4 = 8.2e8 N/m the mean
  // overlap is about 3e-7 m (4e-5 D); force chains carry several times the mean. Allow 1e-3 D for the most
  // loaded contact, and as much for spheres pressed into the walls.
  const double d = p.sizes.mean_diameter;
  for (const NearPair& c : near_pairs(s.position, s.radius, 0.0)) EXPECT_GT(c.gap, -1e-3 * d);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_TRUE(((s.position[i].array() - s.radius[i]) >= p.box.lo.array() - 1e-3 * d).all()) << "particle " << i;
    EXPECT_TRUE(((s.position[i].array() + s.radius[i]) <= p.box.hi.array() + 1e-3 * d).all()) << "particle " << i;
  }
  // Every pair within the bond gap tolerance is bonded, and nothing else.
  EXPECT_EQ(s.bonds.size(), near_pairs(s.position, s.radius, p.bond_gap_tolerance * d).size());
  EXPECT_DOUBLE_EQ(g.report.metrics.bonds_per_particle, g.report.metrics.coordination);
  // Ids are 0..N-1 after floater removal and bonds refer to them.
  for (std::size_t i = 0; i < s.size(); ++i) EXPECT_EQ(s.id[i], i);
  for (const BondSpec& b : s.bonds) EXPECT_LT(b.b, s.size());
  EXPECT_EQ(s.provenance.packing, "random_dense");
}

TEST(SpecimenRandomDense, FloatersAreRemovedOnRequest) {
  const auto& kept = genesis(4);
  EXPECT_EQ(kept.report.floaters_removed, 0u);
  const auto& removed = genesis(4, true);
  EXPECT_EQ(removed.report.floaters_found, kept.report.floaters_found);  // the same packing up to there
  EXPECT_GT(removed.report.floaters_found, 0u);
  EXPECT_EQ(removed.report.floaters_removed, removed.report.floaters_found);
  EXPECT_EQ(removed.specimen.size(), removed.report.particles_placed - removed.report.floaters_found);
}

TEST(SpecimenRandomDense, SameSeedSameSpecimenOtherSeedOther) {
  const auto& a = genesis(4);
  RandomDensePackingParams p = small_params(4);
  const Specimen b = random_dense_packing(p);
  ASSERT_EQ(a.specimen.size(), b.size());
  ASSERT_EQ(a.specimen.bonds.size(), b.bonds.size());
  EXPECT_EQ(std::memcmp(a.specimen.position.data(), b.position.data(), b.size() * sizeof(Vec3)), 0);
  EXPECT_EQ(std::memcmp(a.specimen.radius.data(), b.radius.data(), b.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.specimen.bonds.data(), b.bonds.data(), b.bonds.size() * sizeof(BondSpec)), 0);
  const auto& c = genesis(1);
  EXPECT_TRUE(c.specimen.size() != b.size() ||
              std::memcmp(c.specimen.position.data(), b.position.data(), b.size() * sizeof(Vec3)) != 0);
}

// `rockdem run --threads N` passes N to the genesis as well as to the experiment (specimen_from_scene's
// threads): before, the genesis took the scene's numerics.threads (0 = all cores), so the one-thread ranks of
// an ensemble each started an all-core genesis. The specimen is the same for any thread count.
TEST(SpecimenRandomDense, GenesisRunsOnTheThreadsItIsGiven) {
  // scenes/default.toml on a small prism (as small_params: 30 x 30 x 60 mm, porosity 0.45), 2 threads asked.
  const auto source = std::filesystem::path(__FILE__).parent_path().parent_path().parent_path();
  const Scene scene = load_scene((source / "scenes/default.toml").string(),
                                 {"specimen.length=0.03", "specimen.width=0.03", "specimen.height=0.06",
                                  "specimen.target_porosity=0.45", "specimen.seed=4", "numerics.threads=2"});
  RandomDensePackingReport one, scene_threads;
  const Specimen a = specimen_from_scene(scene, &one, 1);
  const Specimen b = specimen_from_scene(scene, &scene_threads);
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(scene_threads.threads, 2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.position.data(), b.position.data(), b.size() * sizeof(Vec3)), 0);
}

TEST(SpecimenRandomDense, BadParametersAreRefusedWithTheirValue) {
  RandomDensePackingParams p = small_params(4);
  p.target_porosity = 0.05;
  try {
    random_dense_packing(p);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("target_porosity 0.05"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rockdem
