// Macroscopic curve measures against curves whose answers are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "measure/stress_strain.h"

using namespace rockdem::measure;

namespace {
// A curve that is exactly linear (slope E) to strain e1, then bends over a parabola to a peak, then softens.
struct Curve {
  std::vector<double> strain, stress;
};
Curve make_curve(double E, double e1, double epeak, int n) {
  Curve c;
  const double s1 = E * e1;
  // Parabola from (e1, s1) with slope E to the peak at epeak with zero slope.
  const double a = E / (2 * (epeak - e1));
  const double speak = s1 + a * (epeak - e1) * (epeak - e1);
  for (int i = 0; i <= n; ++i) {
    const double e = 1.5 * epeak * i / n;
    double s;
    if (e <= e1) s = E * e;
    else if (e <= epeak) s = speak - a * (epeak - e) * (epeak - e);
    else s = speak * (1.0 - 2.0 * (e - epeak) / epeak);
    c.strain.push_back(e);
    c.stress.push_back(s);
  }
  return c;
}
}  // namespace

TEST(StressStrain, EffectiveAreaOfSeed001) {
  // (100 − 7)(100 − 7) mm² for D = 7 mm, β = 1 (seed 001).
  EXPECT_DOUBLE_EQ(effective_area(0.1, 0.1, 0.007, 1.0), 0.093 * 0.093);
  EXPECT_THROW(effective_area(0.01, 0.1, 0.02, 1.0), std::invalid_argument);
}

TEST(StressStrain, ModulusPeakAndLinearEndOfAKnownCurve) {
  const double E = 49.4e9, e1 = 2.5e-3, ep = 5.2e-3;
  const Curve c = make_curve(E, e1, ep, 3000);
  const CurveSummary s = summarise_curve(c.strain, c.stress);
  ASSERT_TRUE(s.valid);
  // The window [0.1, 0.5] UCS lies inside the exactly linear part: slope exact to round-off.
  EXPECT_NEAR(s.youngs_modulus / E, 1.0, 1e-12);
  EXPECT_NEAR(s.fit_intercept, 0.0, 1e-3 * E * 1e-6);
  EXPECT_NEAR(s.fit_r2, 1.0, 1e-12);
  const double speak = E * e1 + E / (2 * (ep - e1)) * (ep - e1) * (ep - e1);
  // The sampled peak is within one sample spacing (1.5 ep / 3000) of the true one; the parabola is flat there.
  EXPECT_NEAR(s.peak_strain, ep, 1.5 * ep / 3000);
  EXPECT_NEAR(s.ucs / speak, 1.0, 1e-6);
  // Deviation of 2 %: E e − [s1 + E(e−e1) − a(e−e1)²] = a (e − e1)² = 0.02 E e solves for the strain.
  const double a = E / (2 * (ep - e1));
  const double d = 0.02 * E;
  // a x² − d x − d e1 = 0 with x = e − e1 (line value E e, stress below it by 2 % of E e).
  const double x = (d + std::sqrt(d * d + 4 * a * d * e1)) / (2 * a);
  EXPECT_NEAR(s.linear_end_strain, e1 + x, 2 * 1.5 * ep / 3000);
}

TEST(StressStrain, TooFewPointsIsInvalidNotWrong) {
  const std::vector<double> e = {0, 1e-3}, s = {0, 1e6};
  EXPECT_FALSE(summarise_curve(e, s).valid);
}

TEST(StressStrain, PostPeakDropIndex) {
  const std::vector<double> s = {0, 2, 1.5, 5, 10, 9, 8.1, 7.9, 3};
  EXPECT_EQ(post_peak_drop_index(s, 0.8), 2u);        // 1.5 < 0.8 × 2: noise counts without a floor
  EXPECT_EQ(post_peak_drop_index(s, 0.8, 3.0), 7u);   // with a floor, the first value below 8 after the peak 10
  EXPECT_EQ(post_peak_drop_index(s, 0.1, 3.0), s.size());
}
