// Regular packings: exact bulk porosities and coordination numbers of SC, FCC and HCP, containment, and
// the cell-grid pair search against brute force.
#include "specimen/contact_pairs.h"
#include "specimen/regular_packing.h"
#include "specimen/seeding.h"
#include "specimen/specimen_metrics.h"

#include <gsl/gsl_rng.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace rockdem {
namespace {

constexpr double kR = 3.5e-3;  // seed 001's D = 7 mm
const Box kPrism{Vec3::Zero(), Vec3(0.1, 0.1, 0.2)};

Specimen packing(Lattice lattice, Box box = kPrism) {
  RegularPackingParams p;
  p.lattice = lattice;
  p.radius = kR;
  p.box = box;
  p.seed = 1;
  return regular_packing(p);
}

double bulk_porosity(Lattice l) {
  return l == Lattice::SimpleCubic ? 1.0 - std::numbers::pi / 6.0 : 1.0 - std::numbers::pi / (3.0 * std::sqrt(2.0));
}

unsigned bulk_coordination(Lattice l) { return l == Lattice::SimpleCubic ? 6u : 12u; }

class RegularPacking : public ::testing::TestWithParam<Lattice> {};

TEST_P(RegularPacking, SpheresInsideBoxWithoutOverlap) {
  const Specimen s = packing(GetParam());
  ASSERT_GT(s.size(), 1000u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    // Containment up to the centring round-off (1e-12 of the box).
    EXPECT_TRUE(((s.position[i].array() - kR) >= kPrism.lo.array() - 1e-13).all()) << "particle " << i;
    EXPECT_TRUE(((s.position[i].array() + kR) <= kPrism.hi.array() + 1e-13).all()) << "particle " << i;
  }
  // Touching neighbours have gap 0 up to round-off of positions of order 0.1 m (1e-17 m); none overlaps more.
  for (const NearPair& p : near_pairs(s.position, s.radius, 0.0)) EXPECT_GT(p.gap, -1e-15);
}

TEST_P(RegularPacking, InteriorPorosityIsTheExactBulkValue) {
  const Specimen s = packing(GetParam());
  // A measurement box of whole unit cells has the lattice's exact packing fraction wherever it lies (the
  // density is periodic); the offset is deliberately not a lattice vector.
  const Vec3 period = lattice_period(GetParam(), kR);
  const Vec3 lo = kPrism.lo + Vec3(0.0123, 0.0171, 0.0219);
  const Vec3 cells = Vec3(2, 2, 4) * 1.0;
  const Vec3 n = ((Vec3(0.06, 0.06, 0.15)).array() / period.array()).floor().max(cells.array());
  const Box region{lo, lo + Vec3(n.array() * period.array())};
  // Tolerance: the quadrature of cut spheres is accurate to 1e-12 relative each.
  EXPECT_NEAR(region_porosity(s, region), bulk_porosity(GetParam()), 1e-9);
  // Without boundary correction the whole box is looser (the gaps at the walls).
  EXPECT_GT(box_porosity(s), bulk_porosity(GetParam()) + 0.01);
}

TEST_P(RegularPacking, BulkCoordinationAndEveryContactBonded) {
  const Specimen s = packing(GetParam());
  const double tol = 1e-6 * kR;
  const auto count = contact_counts(s.size(), near_pairs(s.position, s.radius, tol));
  // Particles at least one diameter plus the block's centring gap from every face have the full shell.
  const Box interior = interior_box(kPrism, 2.5 * kR + 2.0 * kR);
  std::size_t checked = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!((s.position[i].array() >= interior.lo.array()).all() && (s.position[i].array() <= interior.hi.array()).all())) continue;
    EXPECT_EQ(count[i], bulk_coordination(GetParam())) << "particle " << i;
    ++checked;
  }
  EXPECT_GT(checked, s.size() / 4);
  // Lattice contacts are all bonded, so bonds per particle equals the coordination number.
  EXPECT_DOUBLE_EQ(bonds_per_particle(s), coordination_number(s, tol));
  for (const BondSpec& b : s.bonds) EXPECT_LT(b.a, b.b);
}

INSTANTIATE_TEST_SUITE_P(Lattices, RegularPacking,
                         ::testing::Values(Lattice::SimpleCubic, Lattice::FaceCentredCubic, Lattice::HexagonalClosePacked),
                         [](const auto& param_info) { return lattice_name(param_info.param); });

TEST(RegularPackingCounts, SimpleCubicFillsTheBoxByColumns) {
  // floor(L / 2R) spheres along each edge: 14 x 14 x 28 in the 100 x 100 x 200 mm prism with D = 7 mm.
  EXPECT_EQ(packing(Lattice::SimpleCubic).size(), 14u * 14u * 28u);
  // A box of exactly 3 x 2 x 5 diameters holds 30 spheres.
  const Specimen s = packing(Lattice::SimpleCubic, Box{Vec3::Zero(), Vec3(6, 4, 10) * kR});
  EXPECT_EQ(s.size(), 30u);
  EXPECT_EQ(s.bonds.size(), 2u * 5u * 2u + 3u * 1u * 5u + 3u * 2u * 4u);  // x-, y- and z-neighbour pairs
}

TEST(RegularPackingCounts, BlockIsCentred) {
  for (Lattice l : {Lattice::SimpleCubic, Lattice::FaceCentredCubic, Lattice::HexagonalClosePacked}) {
    const Specimen s = packing(l);
    Vec3 lo = s.position[0], hi = s.position[0];
    for (const Vec3& x : s.position) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
    const Vec3 gap_lo = lo - kPrism.lo, gap_hi = kPrism.hi - hi;
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(gap_lo[k], gap_hi[k], 1e-12) << lattice_name(l) << " axis " << k;
  }
}

TEST(RegularPackingCounts, UnknownLatticeNameListsTheKnownOnes) {
  EXPECT_EQ(lattice_from_name("hcp"), Lattice::HexagonalClosePacked);
  try {
    lattice_from_name("bcc");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("simple_cubic, fcc, hcp"), std::string::npos) << e.what();
  }
}

TEST(ContactPairs, CellGridMatchesBruteForce) {
  // A random polydisperse cloud with overlaps and gaps: identical pair lists (same order, same gaps).
  GslRng rng = make_rng(3);
  std::vector<Vec3> x(800);
  std::vector<double> r(800);
  for (std::size_t i = 0; i < x.size(); ++i) {
    x[i] = Vec3(gsl_rng_uniform(rng.get()), gsl_rng_uniform(rng.get()), 2.0 * gsl_rng_uniform(rng.get())) * 0.05;
    r[i] = 1e-3 * (1.0 + 2.0 * gsl_rng_uniform(rng.get()));
  }
  for (double tol : {0.0, 1e-4, 2e-3}) {
    const auto a = near_pairs(x, r, tol);
    const auto b = near_pairs_brute_force(x, r, tol);
    ASSERT_EQ(a.size(), b.size()) << "tolerance " << tol;
    ASSERT_GT(a.size(), 10u);
    for (std::size_t k = 0; k < a.size(); ++k) {
      EXPECT_EQ(a[k].i, b[k].i);
      EXPECT_EQ(a[k].j, b[k].j);
      EXPECT_EQ(a[k].gap, b[k].gap);
    }
  }
}

}  // namespace
}  // namespace rockdem
