// Modes of the orientation histograms (measure/ae_catalogue.h) against constructed angle samples: the double peaks
// of seed 001 Fig. 5 (±45° tensile normals, ±30° shear forces), a single peak, uniform angles, and a peak that
// wraps through ±90° (a line's angle is periodic with period 180°).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <vector>

#include "measure/ae_catalogue.h"

using namespace rockdem::measure;

namespace {

// Angle in (−90, 90] of the same line.
double wrap(double a) {
  while (a > 90) a -= 180;
  while (a <= -90) a += 180;
  return a;
}

std::vector<double> peaks(std::uint64_t seed, std::size_t n_each, std::vector<double> centres, double sd) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, sd);
  std::vector<double> a;
  for (double c : centres)
    for (std::size_t i = 0; i < n_each; ++i) a.push_back(wrap(c + g(rng)));
  return a;
}

void print(const char* what, const std::vector<HistogramMode>& m) {
  std::printf("%s: %zu modes", what, m.size());
  for (const auto& x : m) std::printf("  [%.1f deg, height %.0f, col %.0f]", x.angle_deg, x.height, x.col);
  std::printf("\n");
}

}  // namespace

TEST(OrientationModes, FindsTheDoublePeakAt45) {
  const auto h = angle_histogram(peaks(1, 1000, {-45, 45}, 8.0), 10.0);
  const auto m = histogram_modes(h);
  print("±45", m);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[0].angle_deg, -45.0, 5.0);
  EXPECT_NEAR(m[1].angle_deg, 45.0, 5.0);
  EXPECT_TRUE(is_double_peak(m, 45.0, 10.0));
  EXPECT_FALSE(is_double_peak(m, 30.0, 10.0));
}

TEST(OrientationModes, ASinglePeakIsNotADoublePeak) {
  const auto h = angle_histogram(peaks(2, 2000, {0}, 10.0), 10.0);
  const auto m = histogram_modes(h);
  print("0", m);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NEAR(m[0].angle_deg, 0.0, 5.0);
  EXPECT_FALSE(is_double_peak(m, 45.0, 10.0));
}

TEST(OrientationModes, UniformAnglesHaveNoSignificantMode) {
  for (std::uint64_t seed = 3; seed <= 7; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-90.0, 90.0);
    std::vector<double> a(5000);
    for (auto& x : a) x = u(rng);
    const auto m = histogram_modes(angle_histogram(a, 10.0));
    print("uniform", m);
    EXPECT_TRUE(m.empty()) << "seed " << seed;
    EXPECT_FALSE(is_double_peak(m, 45.0, 10.0)) << "seed " << seed;
  }
}

TEST(OrientationModes, FindsTheShearPeaksAt30) {
  const auto h = angle_histogram(peaks(8, 1000, {-30, 30}, 6.0), 10.0);
  const auto m = histogram_modes(h);
  print("±30", m);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_NEAR(m[0].angle_deg, -30.0, 5.0);
  EXPECT_NEAR(m[1].angle_deg, 30.0, 5.0);
  EXPECT_TRUE(is_double_peak(m, 30.0, 10.0));
  EXPECT_FALSE(is_double_peak(m, 45.0, 10.0));
}

TEST(OrientationModes, APeakThroughNinetyDegreesIsOneMode) {
  // Near-horizontal lines seen from both sides: +85° and −85° are 10° apart through ±90°.
  const auto h = angle_histogram(peaks(9, 1000, {-85, 85}, 4.0), 10.0);
  const auto m = histogram_modes(h);
  print("±85", m);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_GT(std::abs(m[0].angle_deg), 80.0);
  EXPECT_FALSE(is_double_peak(m, 85.0, 10.0));
}

TEST(OrientationModes, CountingNoiseSetsTheThreshold) {
  // Unsmoothed, a bump of c above a flat 100 is a mode when c > 2·sqrt(200 + c): c = 30 fails, 31 passes.
  AngleHistogram h = angle_histogram(std::vector<double>{}, 10.0);
  for (auto& c : h.counts) c = 100;
  ModeSettings raw;
  raw.smooth = false;
  h.counts[12] = 130;
  EXPECT_TRUE(histogram_modes(h, raw).empty());
  h.counts[12] = 131;
  const auto m = histogram_modes(h, raw);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_DOUBLE_EQ(m[0].angle_deg, 35.0);  // bin [30, 40], symmetric neighbours
  EXPECT_DOUBLE_EQ(m[0].col, 100.0);
}

TEST(OrientationModes, NormalisedHistogramIsADensityPerDegree) {
  const auto h = angle_histogram(peaks(10, 500, {-45, 45}, 8.0), 10.0);
  const auto d = normalised_histogram(h);
  ASSERT_EQ(d.size(), h.counts.size());
  double integral = 0;
  for (std::size_t i = 0; i < d.size(); ++i) integral += d[i] * (h.edges_deg[i + 1] - h.edges_deg[i]);
  EXPECT_NEAR(integral, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(d[13], static_cast<double>(h.counts[13]) / 1000.0 / 10.0);
  const auto empty = normalised_histogram(angle_histogram(std::vector<double>{}, 10.0));
  for (double v : empty) EXPECT_EQ(v, 0.0);
}
