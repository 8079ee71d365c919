// Specimen metrics: exact sphere-box volumes, coordination numbers and floater removal.
#include "specimen/bond_strength.h"
#include "specimen/bonding.h"
#include "specimen/regular_packing.h"
#include "specimen/specimen_metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rockdem {
namespace {

constexpr double kPi = std::numbers::pi;
double ball(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
double cap(double r, double h) { return kPi * h * h * (3.0 * r - h) / 3.0; }  // spherical cap of height h

TEST(SpecimenMetrics, SphereBoxVolumeClosedForms) {
  const double r = 2.0;
  const Vec3 c(1.0, -1.0, 0.5);
  const double tol = 1e-11 * ball(r);  // quadrature is asked for 1e-12 relative
  auto around = [&](Vec3 lo, Vec3 hi) { return Box{c + lo, c + hi}; };
  EXPECT_DOUBLE_EQ(sphere_box_volume(c, r, around(Vec3::Constant(-3), Vec3::Constant(3))), ball(r));
  EXPECT_EQ(sphere_box_volume(c, r, around(Vec3(2.5, -3, -3), Vec3(4, 3, 3))), 0.0);
  // One plane at distance 0.5 r: the ball minus a cap of height r/2 (closed-form slab path).
  EXPECT_NEAR(sphere_box_volume(c, r, around(Vec3(-3, -3, -3), Vec3(3, 3, 1.0))), ball(r) - cap(r, 1.0), tol);
  // The same plane along x (quadrature path).
  EXPECT_NEAR(sphere_box_volume(c, r, around(Vec3(-3, -3, -3), Vec3(1.0, 3, 3))), ball(r) - cap(r, 1.0), tol);
  // Centre on an edge and on a corner: a quarter and an eighth.
  EXPECT_NEAR(sphere_box_volume(c, r, around(Vec3(0, 0, -3), Vec3(3, 3, 3))), ball(r) / 4.0, tol);
  EXPECT_NEAR(sphere_box_volume(c, r, around(Vec3(0, 0, 0), Vec3(3, 3, 3))), ball(r) / 8.0, tol);
  // Cube of half-side 0.8 r around the centre: six disjoint caps of height 0.2 r cut off (adjacent caps
  // would meet only where x^2 + y^2 >= 2 (0.8 r)^2 > r^2, outside the ball).
  EXPECT_NEAR(sphere_box_volume(c, r, around(Vec3::Constant(-1.6), Vec3::Constant(1.6))), ball(r) - 6.0 * cap(r, 0.4), tol);
}

TEST(SpecimenMetrics, CoordinationOfAChain) {
  // Three touching spheres in a row and one far away: contacts 1, 2, 1, 0.
  Specimen s;
  s.id = {10, 11, 12, 13};
  s.position = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(4, 0, 0), Vec3(10, 0, 0)};
  s.radius = {1, 1, 1, 1};
  s.box = {Vec3::Constant(-1), Vec3(11, 1, 1)};
  EXPECT_DOUBLE_EQ(coordination_number(s, 1e-9), 1.0);
  // A tolerance that reaches the far sphere (gap 4) joins it.
  EXPECT_DOUBLE_EQ(coordination_number(s, 4.0), 2.0 * 4.0 / 4.0);
  EXPECT_EQ(find_floaters(s, 1, 1e-9), std::vector<std::size_t>{3});
}

TEST(SpecimenMetrics, FloatersRemovedWithTheirBondsUntilNoneIsLeft) {
  RegularPackingParams p;
  p.lattice = Lattice::SimpleCubic;
  p.radius = 1e-3;
  p.box = {Vec3::Zero(), Vec3(8e-3, 8e-3, 8e-3)};  // 4 x 4 x 4 spheres
  p.seed = 4;
  Specimen s = regular_packing(p);
  ASSERT_EQ(s.size(), 64u);
  // A dangling chain outside the block (two spheres: one touching a corner sphere, one touching it)
  // and a loose sphere; each has fewer than 3 contacts. Removing the outer link leaves the inner one
  // with 1 contact, so the removal must repeat.
  const Vec3 corner = s.position[0];
  s.box.lo -= Vec3::Constant(1e-2);
  for (const Vec3& x : {Vec3(corner - Vec3(2e-3, 0, 0)), Vec3(corner - Vec3(4e-3, 0, 0)), Vec3(corner - Vec3(0, 0, 9e-3))}) {
    s.position.push_back(x);
    s.radius.push_back(1e-3);
    s.id.push_back(static_cast<std::uint32_t>(100 + s.id.size()));
  }
  bond_near_pairs(s, 1e-9, StrengthModel{}, 4);
  const std::size_t bonds_before = s.bonds.size();
  EXPECT_EQ(find_floaters(s, 3, 1e-9).size(), 3u);
  EXPECT_EQ(remove_floaters(s, 3, 1e-9), 3u);
  EXPECT_EQ(s.size(), 64u);
  EXPECT_EQ(s.bonds.size(), bonds_before - 2u);  // the chain's two bonds
  for (std::uint32_t id : s.id) EXPECT_LT(id, 100u);
  // The corner spheres of the cube have exactly 3 contacts: none is a floater for k = 3; all are for k = 4.
  EXPECT_TRUE(find_floaters(s, 3, 1e-9).empty());
  EXPECT_EQ(find_floaters(s, 4, 1e-9).size(), 8u);
}

TEST(SpecimenMetrics, MeasureSummarisesALattice) {
  RegularPackingParams p;
  p.lattice = Lattice::FaceCentredCubic;
  p.radius = 3.5e-3;
  const Specimen s = regular_packing(p);
  const SpecimenMetrics m = measure_specimen(s, 1e-6 * p.radius, 3);
  EXPECT_EQ(m.particles, s.size());
  EXPECT_EQ(m.bonds, s.bonds.size());
  EXPECT_DOUBLE_EQ(m.bonds_per_particle, m.coordination);
  EXPECT_DOUBLE_EQ(m.interior_margin, 7e-3);
  // The interior box (margin D) is not whole unit cells: its porosity is near, not at, the bulk value
  // (within the 1-2 % a finite window of a lattice fluctuates).
  EXPECT_NEAR(m.interior_porosity, 1.0 - kPi / (3.0 * std::sqrt(2.0)), 0.02);
  EXPECT_GT(m.box_porosity, m.interior_porosity);
  EXPECT_DOUBLE_EQ(m.interior_coordination, 12.0);
  EXPECT_EQ(m.floaters, 0u);
}

}  // namespace
}  // namespace rockdem

namespace rockdem {
namespace {

// Fabric phi = <n n>: a simple cubic lattice's contacts are the three axes in equal numbers, phi = I / 3 exactly
// in the bulk; a single column along z is the extreme fabric diag(0, 0, 1), deviator 2/3.
TEST(SpecimenMetrics, FabricOfALatticeAndOfAColumn) {
  RegularPackingParams p;
  p.lattice = Lattice::SimpleCubic;
  p.radius = 0.5;
  p.box = {Vec3::Zero(), Vec3(6, 6, 6)};
  p.bond = false;
  const Specimen s = regular_packing(p);
  const Eigen::Matrix3d phi = fabric_tensor(s, 1e-9, s.box);
  EXPECT_NEAR((phi - Eigen::Matrix3d::Identity() / 3.0).cwiseAbs().maxCoeff(), 0.0, 1e-12) << phi;
  EXPECT_NEAR(fabric_deviator(phi), 0.0, 1e-12);
  Specimen column;
  for (int k = 0; k < 5; ++k) {
    column.id.push_back(static_cast<std::uint32_t>(k));
    column.position.push_back(Vec3(0.5, 0.5, 0.5 + k));
    column.radius.push_back(0.5);
  }
  column.box = {Vec3::Zero(), Vec3(1, 1, 5)};
  const Eigen::Matrix3d z = fabric_tensor(column, 1e-9, column.box);
  EXPECT_NEAR(z(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(fabric_deviator(z), 2.0 / 3.0, 1e-12);
  // Only pairs with both centres in the region count: none here.
  EXPECT_EQ(fabric_tensor(column, 1e-9, Box{Vec3(0, 0, 10), Vec3(1, 1, 11)}).norm(), 0.0);
}

// Thornton's mechanical coordination (2C - N1) / (N - N0 - N1): particles with 0 or 1 contacts carry no load.
TEST(SpecimenMetrics, MechanicalCoordinationLeavesRattlersOut) {
  // Counts {0, 1, 3, 4}: 2C = 8, N0 = N1 = 1, so (8 - 1) / 2 = 3.5 (the plain mean is 2).
  EXPECT_DOUBLE_EQ(mechanical_coordination({0, 1, 3, 4}), 3.5);
  EXPECT_DOUBLE_EQ(mechanical_coordination({6, 6, 6}), 6.0);
  EXPECT_DOUBLE_EQ(mechanical_coordination({0, 0}), 0.0);
}

}  // namespace
}  // namespace rockdem
