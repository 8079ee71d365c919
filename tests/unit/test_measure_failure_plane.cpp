// The band search for the failure plane (measure/failure_plane.h) against constructed clouds in the 0.1 × 0.1 ×
// 0.2 m prism of seed 001: bands of known orientation, with and without diffuse breaks, and pure noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "measure/failure_plane.h"

using namespace rockdem;
using namespace rockdem::measure;

namespace {

constexpr double kH = 0.0035;       // band half-thickness of the search, m
constexpr double kSpread = 0.002;   // constructed bands: points within ±2 mm of their plane
const Box kBox{Vec3(0, 0, 0), Vec3(0.1, 0.1, 0.2)};
const Vec3 kCentre(0.05, 0.05, 0.1);

double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

Vec3 uniform_in_box(std::mt19937_64& rng) {
  const double x = unit(rng), y = unit(rng), z = unit(rng);
  return kBox.lo + Vec3(x * 0.1, y * 0.1, z * 0.2);
}

void add_uniform(std::mt19937_64& rng, std::size_t n, std::vector<Vec3>& p) {
  for (std::size_t i = 0; i < n; ++i) p.push_back(uniform_in_box(rng));
}

// Points uniform in the part of the box within ±kSpread of the plane through `c` with normal `n` (rejection).
void add_band(std::mt19937_64& rng, std::size_t n, const Vec3& normal, const Vec3& c, std::vector<Vec3>& p) {
  const Vec3 u = normal.normalized();
  for (std::size_t k = 0; k < n;) {
    const Vec3 x = uniform_in_box(rng);
    if (std::abs(u.dot(x - c)) <= kSpread) { p.push_back(x); ++k; }
  }
}

// Normal of a plane at `deg` to the load axis that dips in the x–z plane: the angle between plane and axis is
// asin(n_z), so n = (cos, 0, sin).
Vec3 normal_at(double deg, double sign_x = 1) {
  const double a = deg * std::numbers::pi / 180;
  return Vec3(sign_x * std::cos(a), 0, std::sin(a));
}

FailurePlaneSettings settings() {
  FailurePlaneSettings s;
  s.band_half_thickness = kH;
  return s;
}

void print(const char* what, const FailurePlane& f) {
  std::printf("%s: found %d angle %.2f deg dip dir %.1f, k %zu of %zu (share %.3f, uniform %.3f), "
              "null %.1f ± %.1f, z %.1f, p %.3f\n",
              what, f.found, f.angle_to_axis_deg, f.dip_direction_deg, f.inliers, f.points, f.inlier_share,
              f.expected_share, f.null_mean, f.null_sd, f.z_score, f.p_value);
}

// Difference of two azimuths on the circle, in [0, 180].
double azimuth_difference_deg(double a, double b) {
  const double d = std::fmod(std::abs(a - b), 360.0);
  return std::min(d, 360.0 - d);
}

double angle_between_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::min(1.0, std::abs(a.normalized().dot(b.normalized())))) * 180 / std::numbers::pi;
}

}  // namespace

TEST(FailurePlaneBand, FindsA45DegreeBand) {
  std::mt19937_64 rng(1);
  std::vector<Vec3> p;
  add_band(rng, 2000, normal_at(45), kCentre, p);
  const auto r = find_failure_planes(p, kBox, settings());
  ASSERT_GE(r.size(), 1u);
  print("45 deg band", r[0]);
  EXPECT_TRUE(r[0].found);
  EXPECT_NEAR(r[0].angle_to_axis_deg, 45.0, 3.0);
  EXPECT_LT(angle_between_deg(r[0].normal, normal_at(45)), 3.0);
  EXPECT_LT(azimuth_difference_deg(r[0].dip_direction_deg, 0.0), 5.0);  // the normal leans towards +x
  EXPECT_GT(r[0].inlier_share, 0.95);
  EXPECT_LE(r[0].p_value, 0.01);
  EXPECT_GE(r[0].z_score, 3.0);
  EXPECT_LT(std::abs(r[0].normal.dot(r[0].point - kCentre)), kSpread);
}

TEST(FailurePlaneBand, FindsA60DegreeBand) {
  // 60° is not symmetric under swapping the plane's and the normal's angle: a wrong convention reads 30°.
  std::mt19937_64 rng(2);
  std::vector<Vec3> p;
  add_band(rng, 2000, normal_at(60), kCentre, p);
  const auto r = find_failure_planes(p, kBox, settings());
  ASSERT_GE(r.size(), 1u);
  print("60 deg band", r[0]);
  EXPECT_TRUE(r[0].found);
  EXPECT_NEAR(r[0].angle_to_axis_deg, 60.0, 3.0);
}

TEST(FailurePlaneBand, FindsA45DegreeBandInHalfDiffuseBreaks) {
  // The one-plane least-squares fit is pulled towards the prism's shape here (34–37°, docs/theory.md eq. 11).
  std::mt19937_64 rng(3);
  std::vector<Vec3> p;
  add_band(rng, 1000, normal_at(45), kCentre, p);
  add_uniform(rng, 1000, p);
  const auto r = find_failure_planes(p, kBox, settings());
  ASSERT_GE(r.size(), 1u);
  print("45 deg band + 50 % noise", r[0]);
  EXPECT_TRUE(r[0].found);
  EXPECT_NEAR(r[0].angle_to_axis_deg, 45.0, 4.0);
  EXPECT_GE(r[0].z_score, 3.0);
  EXPECT_GT(std::abs(fit_failure_plane(p).angle_to_axis_deg - 45.0), 5.0);
  // Not a second band: the diffuse half has none.
  if (r.size() > 1) {
    print("  second search", r[1]);
    EXPECT_FALSE(r[1].found);
  }
}

// Uniform clouds have a densest slab too (a vertical diagonal one: the prism's largest cross-section); the null
// clouds have the same, so the test must not call it a plane. Five seeds, one test each (each about 0.2 s).
class FailurePlaneNoise : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(FailurePlaneNoise, FindsNoPlaneInUniformNoise) {
  const std::uint64_t seed = GetParam();
  std::mt19937_64 rng(seed);
  std::vector<Vec3> p;
  add_uniform(rng, 2000, p);
  const auto r = find_failure_planes(p, kBox, settings());
  ASSERT_EQ(r.size(), 1u);  // no second search after a first plane not found
  print("uniform noise", r[0]);
  EXPECT_FALSE(r[0].found);
  EXPECT_LT(r[0].z_score, 3.0);
  EXPECT_GT(r[0].p_value, 0.01);
}

INSTANTIATE_TEST_SUITE_P(Seeds, FailurePlaneNoise, ::testing::Values(11u, 12u, 13u, 14u, 15u));

TEST(FailurePlaneBand, FindsTwoConjugateBands) {
  // +45° and −45° dip in the x–z plane, crossing at the centre, 1000 points each.
  std::mt19937_64 rng(4);
  std::vector<Vec3> p;
  add_band(rng, 1000, normal_at(45, +1), kCentre, p);
  add_band(rng, 1000, normal_at(45, -1), kCentre, p);
  const auto r = find_failure_planes(p, kBox, settings());
  ASSERT_EQ(r.size(), 2u);
  print("conjugate band 1", r[0]);
  print("conjugate band 2", r[1]);
  EXPECT_TRUE(r[0].found);
  EXPECT_TRUE(r[1].found);
  for (const auto& f : r) EXPECT_NEAR(f.angle_to_axis_deg, 45.0, 3.0);
  // Mirror images through the plane x = const: n_x of opposite signs, n_z alike.
  EXPECT_LT(std::abs(r[0].normal.x() + r[1].normal.x()), 0.08);
  EXPECT_NEAR(r[0].normal.z(), r[1].normal.z(), 0.08);
  EXPECT_NEAR(angle_between_deg(r[0].normal, r[1].normal), 90.0, 5.0);
  // Dip directions 180° apart (towards +x and −x).
  EXPECT_NEAR(azimuth_difference_deg(r[0].dip_direction_deg, r[1].dip_direction_deg), 180.0, 5.0);
  EXPECT_GT(r[1].inliers, 800u);
}

TEST(FailurePlaneBand, ReadsVerticalAndHorizontalBands) {
  {
    std::mt19937_64 rng(5);
    std::vector<Vec3> p;
    add_band(rng, 2000, Vec3::UnitX(), kCentre, p);  // the plane x = 0.05 contains the axis
    const auto r = find_failure_planes(p, kBox, settings());
    ASSERT_GE(r.size(), 1u);
    print("vertical band", r[0]);
    EXPECT_TRUE(r[0].found);
    EXPECT_NEAR(r[0].angle_to_axis_deg, 0.0, 3.0);
    EXPECT_LT(angle_between_deg(r[0].normal, Vec3::UnitX()), 3.0);
  }
  {
    std::mt19937_64 rng(6);
    std::vector<Vec3> p;
    add_band(rng, 2000, Vec3::UnitZ(), kCentre, p);  // the plane z = 0.1
    const auto r = find_failure_planes(p, kBox, settings());
    ASSERT_GE(r.size(), 1u);
    print("horizontal band", r[0]);
    EXPECT_TRUE(r[0].found);
    EXPECT_NEAR(r[0].angle_to_axis_deg, 90.0, 3.0);
    EXPECT_NEAR(r[0].normal.z(), 1.0, 1e-3);
    EXPECT_NEAR(r[0].point.z(), 0.1, kSpread);
  }
}

TEST(FailurePlaneBand, IsBitwiseReproducible) {
  std::mt19937_64 rng(7);
  std::vector<Vec3> p;
  add_band(rng, 300, normal_at(50), kCentre, p);
  add_uniform(rng, 700, p);
  const auto a = find_failure_planes(p, kBox, settings());
  const auto b = find_failure_planes(p, kBox, settings());
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), 2u);  // the second search ran too
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].found, b[i].found);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(a[i].normal(c), b[i].normal(c));
      EXPECT_EQ(a[i].point(c), b[i].point(c));
    }
    EXPECT_EQ(a[i].angle_to_axis_deg, b[i].angle_to_axis_deg);
    EXPECT_EQ(a[i].inliers, b[i].inliers);
    EXPECT_EQ(a[i].inlier_index, b[i].inlier_index);
    EXPECT_EQ(a[i].null_mean, b[i].null_mean);
    EXPECT_EQ(a[i].null_sd, b[i].null_sd);
    EXPECT_EQ(a[i].z_score, b[i].z_score);
    EXPECT_EQ(a[i].p_value, b[i].p_value);
  }
  // A different seed changes the null clouds, not the observed slab (10 null clouds suffice to see it).
  FailurePlaneSettings s = settings();
  s.null_clouds = 10;
  s.max_planes = 1;
  const auto c1 = find_failure_planes(p, kBox, s);
  s.seed += 1;
  const auto c2 = find_failure_planes(p, kBox, s);
  ASSERT_EQ(c1.size(), 1u);
  ASSERT_EQ(c2.size(), 1u);
  EXPECT_EQ(c1[0].inlier_index, a[0].inlier_index);
  EXPECT_EQ(c2[0].inlier_index, a[0].inlier_index);
  EXPECT_NE(c1[0].null_mean, c2[0].null_mean);
}

TEST(FailurePlaneBand, TooFewPointsAreNotSearched) {
  std::vector<Vec3> p = {kCentre, kCentre + Vec3(0.01, 0, 0)};
  EXPECT_TRUE(find_failure_planes(p, kBox, settings()).empty());
  FailurePlaneSettings bad = settings();
  bad.band_half_thickness = 0;
  EXPECT_THROW(find_failure_planes(p, kBox, bad), std::invalid_argument);
}

TEST(FailurePlaneBand, BandVolumeMatchesClosedFormsAndMonteCarlo) {
  const double h = kH;
  // A horizontal band: 2h times the cross-section 0.01 m².
  EXPECT_NEAR(band_volume_in_box(kBox, Vec3::UnitZ(), 0.1, h), 2 * h * 0.01, 1e-15);
  // Half outside the box: half of it.
  EXPECT_NEAR(band_volume_in_box(kBox, Vec3::UnitZ(), 0.0, h), h * 0.01, 1e-15);
  // 45° through the centre: the cross-section is 0.1 × 0.1·√2 and the band stays clear of the z faces.
  EXPECT_NEAR(band_volume_in_box(kBox, normal_at(45), normal_at(45).dot(kCentre), h), 2 * h * 0.01 * std::sqrt(2.0),
              1e-12);
  // A vertical band along the diagonal: cross-section 0.2 × 0.1·√2 less the corners the band cuts off.
  const Vec3 nd = Vec3(1, -1, 0).normalized();
  EXPECT_NEAR(band_volume_in_box(kBox, nd, nd.dot(kCentre), h), 0.2 * (2 * h * 0.1 * std::sqrt(2.0) - 2 * h * h),
              1e-12);
  // An oblique normal, against a Monte Carlo estimate (σ ≈ 0.2 % of the volume with 4·10⁶ points).
  const Vec3 n = Vec3(0.3, -0.5, 0.8).normalized();
  const double d = n.dot(kCentre) + 0.01;
  std::mt19937_64 rng(8);
  std::size_t in = 0;
  const std::size_t N = 4000000;
  for (std::size_t i = 0; i < N; ++i) in += std::abs(n.dot(uniform_in_box(rng)) - d) <= h;
  const double mc = 0.002 * static_cast<double>(in) / static_cast<double>(N);
  EXPECT_NEAR(band_volume_in_box(kBox, n, d, h), mc, 0.01 * mc);
}
