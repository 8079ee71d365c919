// Bond strengths: per-bond streams make a bond's strengths a function of (seed, bond) alone — not of bond
// order, storage order, id order within the bond or thread count — and the sampled strengths follow the
// truncated Weibull of seed 001.
#include "specimen/bond_strength.h"
#include "specimen/regular_packing.h"
#include "specimen/sample_statistics.h"
#include "specimen/seeding.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <utility>

namespace rockdem {
namespace {

std::vector<BondSpec> bonds_of_a_lattice() {
  RegularPackingParams p;
  p.lattice = Lattice::FaceCentredCubic;
  p.radius = 3.5e-3;
  p.box = {Vec3::Zero(), Vec3(0.05, 0.05, 0.1)};
  p.bond = true;
  p.seed = 17;
  return regular_packing(p).bonds;  // about 6000 bonds
}

using StrengthMap = std::map<std::pair<std::uint32_t, std::uint32_t>, std::pair<double, double>>;
StrengthMap by_bond(const std::vector<BondSpec>& bonds) {
  StrengthMap m;
  for (const BondSpec& b : bonds) m[{std::min(b.a, b.b), std::max(b.a, b.b)}] = {b.tensile_strength, b.shear_strength};
  return m;
}

TEST(SpecimenBondStrength, DependsOnlyOnSeedAndBond) {
  const StrengthModel model = StrengthModel::seed001();
  std::vector<BondSpec> bonds = bonds_of_a_lattice();
  ASSERT_GT(bonds.size(), 3000u);
  assign_bond_strengths(bonds, model, 99);
  const StrengthMap reference = by_bond(bonds);

  // Reversed order, with a and b swapped in every other bond.
  std::vector<BondSpec> other(bonds.rbegin(), bonds.rend());
  for (std::size_t k = 0; k < other.size(); k += 2) std::swap(other[k].a, other[k].b);
  for (BondSpec& b : other) b.tensile_strength = b.shear_strength = 0.0;
  assign_bond_strengths(other, model, 99);
  EXPECT_TRUE(by_bond(other) == reference);  // exact equality of doubles

  // A subset (as after removing floaters) keeps the strengths of the bonds that remain.
  std::vector<BondSpec> subset(bonds.begin(), bonds.begin() + 100);
  assign_bond_strengths(subset, model, 99);
  for (const BondSpec& b : subset) EXPECT_EQ(reference.at({b.a, b.b}).first, b.tensile_strength);
}

TEST(SpecimenBondStrength, IndependentOfThreadCount) {
  const StrengthModel model = StrengthModel::seed001();
  std::vector<BondSpec> one = bonds_of_a_lattice(), two = one;
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  assign_bond_strengths(one, model, 5);
  omp_set_num_threads(2);
  assign_bond_strengths(two, model, 5);
  omp_set_num_threads(saved);
  ASSERT_EQ(one.size(), two.size());
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(BondSpec)), 0);
}

TEST(SpecimenBondStrength, DifferentSeedDifferentStrengths) {
  const StrengthModel model = StrengthModel::seed001();
  std::vector<BondSpec> a = bonds_of_a_lattice(), b = a;
  assign_bond_strengths(a, model, 1);
  assign_bond_strengths(b, model, 2);
  std::size_t equal = 0;
  for (std::size_t k = 0; k < a.size(); ++k) equal += a[k].tensile_strength == b[k].tensile_strength;
  EXPECT_EQ(equal, 0u);
}

TEST(SpecimenBondStrength, Seed001StrengthsFollowTheTruncatedWeibull) {
  const StrengthModel model = StrengthModel::seed001();
  std::vector<BondSpec> bonds = bonds_of_a_lattice();
  assign_bond_strengths(bonds, model, 2026);
  std::vector<double> sigma;
  for (const BondSpec& b : bonds) {
    sigma.push_back(b.tensile_strength);
    EXPECT_EQ(b.shear_strength, 2.5 * b.tensile_strength);  // seed 001: shear 2.5 x tensile
    EXPECT_GE(b.tensile_strength, 40e6);
    EXPECT_LE(b.tensile_strength, 60e6);
  }
  // Per-bond streams, drawn across bonds, must still give the distribution (alpha = 1e-3, fixed seed).
  auto cdf = [&](double x) { return model.tensile.cdf(x); };
  EXPECT_GT(ks_test(sigma, cdf).p, 1e-3);
  EXPECT_GT(chi_square_equiprobable(sigma, cdf, 30).p, 1e-3);
  const Moments m = model.tensile.moments();
  EXPECT_NEAR(sample_moments(sigma).mean, m.mean, 4.0 * std::sqrt(m.variance / double(sigma.size())));
}

TEST(SpecimenBondStrength, IndependentShearDrawnFromItsOwnDistribution) {
  StrengthModel model = StrengthModel::seed001();
  model.shear_mode = StrengthModel::Shear::Independent;
  model.shear = Distribution::normal(125e6, 10e6, 100e6, 150e6);
  std::vector<BondSpec> bonds = bonds_of_a_lattice();
  assign_bond_strengths(bonds, model, 8);
  std::vector<double> tau, sigma;
  for (const BondSpec& b : bonds) {
    tau.push_back(b.shear_strength);
    sigma.push_back(b.tensile_strength);
  }
  EXPECT_GT(ks_test(tau, [&](double x) { return model.shear.cdf(x); }).p, 1e-3);
  // Tensile and shear strengths of a bond are (nearly) uncorrelated: |r| < 4 / sqrt(n).
  const Moments ms = sample_moments(sigma), mt = sample_moments(tau);
  double cov = 0.0;
  for (std::size_t k = 0; k < tau.size(); ++k) cov += (sigma[k] - ms.mean) * (tau[k] - mt.mean);
  cov /= double(tau.size() - 1);
  EXPECT_LT(std::abs(cov / std::sqrt(ms.variance * mt.variance)), 4.0 / std::sqrt(double(tau.size())));
}

TEST(SpecimenBondStrength, StreamSeedsAreSymmetricAndDistinct) {
  EXPECT_EQ(bond_stream_seed(3, 10, 20), bond_stream_seed(3, 20, 10));
  EXPECT_NE(bond_stream_seed(3, 10, 20), bond_stream_seed(3, 10, 21));
  EXPECT_NE(bond_stream_seed(3, 10, 20), bond_stream_seed(4, 10, 20));
  EXPECT_NE(derive_seed(3, StreamTag::Sizes), derive_seed(3, StreamTag::Positions));
}

}  // namespace
}  // namespace rockdem
