// Measurement particles, AE catalogue, failure plane and Kaiser analysis against constructed answers.
#include <gtest/gtest.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "measure/ae_catalogue.h"
#include "measure/failure_plane.h"
#include "measure/kaiser.h"
#include "measure/measurement_particles.h"

using namespace rockdem;
using namespace rockdem::measure;

namespace {
// A simple cubic block of spheres filling the box.
void cubic_block(const Box& box, double r, std::vector<Vec3>& p, std::vector<double>& rad) {
  const Vec3 s = box.size();
  const int nx = static_cast<int>(std::round(s.x() / (2 * r))), ny = static_cast<int>(std::round(s.y() / (2 * r))),
            nz = static_cast<int>(std::round(s.z() / (2 * r)));
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        p.push_back(box.lo + Vec3((2 * i + 1) * r, (2 * j + 1) * r, (2 * k + 1) * r));
        rad.push_back(r);
      }
}
}  // namespace

TEST(MeasurementParticles, SixPerFaceOnTheFacesAndAffinePoissonIsExact) {
  Box box{Vec3::Zero(), Vec3(0.1, 0.1, 0.2)};
  std::vector<Vec3> p;
  std::vector<double> r;
  cubic_block(box, 0.005, p, r);
  const MeasurementSet set = select_measurement_particles(p, r, box, 6);
  ASSERT_EQ(set.size(), 24u);
  for (auto i : set.x_minus) EXPECT_NEAR(p[i].x(), 0.005, 1e-12);
  for (auto i : set.x_plus) EXPECT_NEAR(p[i].x(), 0.095, 1e-12);
  for (auto i : set.y_minus) EXPECT_NEAR(p[i].y(), 0.005, 1e-12);
  for (auto i : set.y_plus) EXPECT_NEAR(p[i].y(), 0.095, 1e-12);
  // Heights spread over the specimen: strictly increasing along each face.
  for (std::size_t k = 1; k < set.x_minus.size(); ++k) EXPECT_GT(p[set.x_minus[k]].z(), p[set.x_minus[k - 1]].z());

  // An affine deformation with axial strain εz (compression) and lateral strains νx εz, νy εz about the centre.
  const double ez = 1e-3, nux = 0.20, nuy = 0.25;
  const Vec3 c = 0.5 * (box.lo + box.hi);
  std::vector<Vec3> q = p;
  for (auto& x : q) {
    x.x() = c.x() + (x.x() - c.x()) * (1 + nux * ez);
    x.y() = c.y() + (x.y() - c.y()) * (1 + nuy * ez);
    x.z() = c.z() + (x.z() - c.z()) * (1 - ez);
  }
  const PoissonRatio nu = poisson_ratio(lateral_strain(set, p, q), ez);
  EXPECT_NEAR(nu.nu_x, nux, 1e-9);
  EXPECT_NEAR(nu.nu_y, nuy, 1e-9);
  EXPECT_NEAR(nu.nu, 0.5 * (nux + nuy), 1e-9);
}

TEST(AeCatalogue, AngleToHorizontalIsSignedAndSenseless) {
  const double s = std::sqrt(0.5);
  EXPECT_NEAR(angle_to_horizontal_deg(Vec3(s, 0, s)), 45.0, 1e-12);
  EXPECT_NEAR(angle_to_horizontal_deg(Vec3(-s, 0, -s)), 45.0, 1e-12);  // the same line
  EXPECT_NEAR(angle_to_horizontal_deg(Vec3(s, 0, -s)), -45.0, 1e-12);
  EXPECT_NEAR(angle_to_horizontal_deg(Vec3(0, 0, -1)), 90.0, 1e-12);
  EXPECT_NEAR(angle_to_horizontal_deg(Vec3(0, 1, 0)), 0.0, 1e-12);
  EXPECT_NEAR(angle_to_horizontal_deg(Vec3(std::cos(0.5), 0, std::sin(0.5))), 0.5 * 180 / std::numbers::pi, 1e-12);
}

TEST(AeCatalogue, CountsHistogramsAndCurve) {
  std::vector<AeEvent> ev;
  const double s = std::sqrt(0.5);
  for (int i = 0; i < 10; ++i) {
    AeEvent e;
    e.strain = 1e-4 * i;
    e.mode = i < 7 ? BreakMode::Tensile : BreakMode::Shear;
    e.normal = Vec3(s, 0, i % 2 ? s : -s);
    e.shear_force = Vec3(std::cos(std::numbers::pi / 6), 0, std::sin(std::numbers::pi / 6));
    ev.push_back(e);
  }
  const ModeCounts m = count_modes(ev);
  EXPECT_EQ(m.total, 10u);
  EXPECT_EQ(m.tensile, 7u);
  EXPECT_EQ(m.shear, 3u);
  EXPECT_DOUBLE_EQ(m.tensile_fraction(), 0.7);
  const OrientationHistograms h = orientation_histograms(ev, 10.0);
  ASSERT_EQ(h.tensile_normal.counts.size(), 18u);
  // +45° lies in bin [40, 50) (index 13), −45° in [−50, −40) (index 4); the 3 shear breaks at 30° in [30, 40).
  EXPECT_EQ(h.tensile_normal.counts[13], 3u);
  EXPECT_EQ(h.tensile_normal.counts[4], 4u);
  EXPECT_EQ(h.shear_force.counts[12], 3u);
  const std::vector<double> samples = {0, 2.5e-4, 5e-4, 1e-3};
  const AeCurve c = ae_versus_strain(samples, ev);
  EXPECT_EQ(c.count, (std::vector<double>{1, 3, 6, 10}));
  EXPECT_NEAR(c.rate[1], (6 - 1) / 5e-4, 1e-6);
}

TEST(FailurePlane, RecoversAnInclinedPlaneFromNoisyScatter) {
  // Points on a plane at 45° to the z axis (normal (1,0,1)/√2), thickness noise 2 mm, plus 15 % uniform
  // scatter through the prism; the trimmed fit must find the plane within a few degrees.
  gsl_rng* rng = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(rng, 42);
  const Vec3 n = Vec3(1, 0, 1).normalized();
  const Vec3 c(0.05, 0.05, 0.1);
  const Vec3 u = Vec3(1, 0, -1).normalized(), v = Vec3::UnitY();
  std::vector<Vec3> pts;
  for (int i = 0; i < 2000; ++i) {
    const double a = gsl_ran_flat(rng, -0.06, 0.06), b = gsl_ran_flat(rng, -0.05, 0.05);
    pts.push_back(c + a * u + b * v + gsl_ran_gaussian(rng, 0.002) * n);
  }
  for (int i = 0; i < 300; ++i)
    pts.emplace_back(gsl_ran_flat(rng, 0, 0.1), gsl_ran_flat(rng, 0, 0.1), gsl_ran_flat(rng, 0, 0.2));
  gsl_rng_free(rng);
  const PlaneFit f = fit_failure_plane(pts);
  ASSERT_TRUE(f.valid);
  EXPECT_NEAR(f.angle_to_axis_deg, 45.0, 3.0);
  EXPECT_GT(std::abs(f.normal.dot(n)), std::cos(3.0 * std::numbers::pi / 180));
  EXPECT_GT(f.planarity, 0.9);
  // An isotropic cloud has no plane: planarity near 0 tells the reader not to trust the angle.
  std::vector<Vec3> cloud;
  gsl_rng* r2 = gsl_rng_alloc(gsl_rng_mt19937);
  gsl_rng_set(r2, 7);
  for (int i = 0; i < 3000; ++i) cloud.emplace_back(gsl_ran_gaussian(r2, 1), gsl_ran_gaussian(r2, 1), gsl_ran_gaussian(r2, 1));
  gsl_rng_free(r2);
  EXPECT_LT(fit_failure_plane(cloud, 1.0, 0).planarity, 0.2);
}

TEST(Kaiser, OnsetAtThePreviousMaximumGivesFelicityOne) {
  // Load to 10, unload to 1, reload to 20, unload, reload to 30. AE occurs only above the previous maximum
  // (ideal Kaiser effect), one event per 0.1 of stress; onset needs 3 events, so it is found 0.3 above.
  std::vector<double> s, ae;
  std::vector<char> load;
  double count = 0, maxs = 0;
  auto ramp = [&](double from, double to, bool up) {
    const int n = 1000;
    for (int i = 1; i <= n; ++i) {
      const double x = from + (to - from) * i / n;
      if (up && x > maxs) {
        count += (x - std::max(maxs, from)) / 0.1;
        maxs = x;
      }
      s.push_back(x);
      ae.push_back(std::floor(count + 1e-9));
      load.push_back(up ? 1 : 0);
    }
  };
  ramp(0, 10, true);
  ramp(10, 1, false);
  ramp(1, 20, true);
  ramp(20, 1, false);
  ramp(1, 30, true);
  const auto cycles = kaiser_analysis(s, ae, load);
  ASSERT_EQ(cycles.size(), 2u);
  EXPECT_DOUBLE_EQ(cycles[0].previous_max_stress, 10.0);
  EXPECT_TRUE(cycles[0].onset_found);
  EXPECT_NEAR(cycles[0].onset_stress, 10.3, 0.02);
  EXPECT_NEAR(cycles[0].felicity_ratio, 1.03, 0.002);
  EXPECT_DOUBLE_EQ(cycles[1].previous_max_stress, 20.0);
  EXPECT_NEAR(cycles[1].felicity_ratio, 20.3 / 20.0, 0.002);
}

TEST(Kaiser, EarlyEmissionGivesFelicityBelowOne) {
  // Damage lowers the onset: on reload AE starts at half the previous maximum.
  std::vector<double> s, ae;
  std::vector<char> load;
  for (int i = 0; i <= 100; ++i) { s.push_back(i); ae.push_back(i / 10); load.push_back(1); }
  for (int i = 99; i >= 0; --i) { s.push_back(i); ae.push_back(10); load.push_back(0); }
  for (int i = 1; i <= 150; ++i) { s.push_back(i); ae.push_back(i < 50 ? 10 : 10 + (i - 49)); load.push_back(1); }
  const auto cycles = kaiser_analysis(s, ae, load);
  ASSERT_EQ(cycles.size(), 1u);
  EXPECT_DOUBLE_EQ(cycles[0].onset_stress, 52.0);  // 3 events since reload start at i = 52
  EXPECT_NEAR(cycles[0].felicity_ratio, 0.52, 1e-12);
}
