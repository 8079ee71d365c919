#include "measure/failure_plane.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <vector>

namespace rockdem::measure {
namespace {

PlaneFit fit(std::span<const Vec3> pts, const std::vector<std::size_t>& use) {
  PlaneFit f;
  f.points_used = use.size();
  if (use.size() < 3) return f;
  Vec3 c = Vec3::Zero();
  for (auto i : use) c += pts[i];
  c /= static_cast<double>(use.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (auto i : use) {
    const Vec3 d = pts[i] - c;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);  // eigenvalues ascending
  const Eigen::Vector3d lam = es.eigenvalues();
  if (!(lam(1) > 0)) return f;
  Vec3 n = es.eigenvectors().col(0).normalized();
  if (n.z() < 0) n = -n;
  f.centroid = c;
  f.normal = n;
  // Angle between plane and axis = 90° − angle(normal, axis) = asin(|n_z|).
  f.angle_to_axis_deg = std::asin(std::min(1.0, std::abs(n.z()))) * 180.0 / std::numbers::pi;
  f.planarity = 1.0 - lam(0) / lam(1);
  f.valid = true;
  return f;
}

}  // namespace

PlaneFit fit_failure_plane(std::span<const Vec3> points, double keep_fraction, int trim_passes) {
  std::vector<std::size_t> use(points.size());
  std::iota(use.begin(), use.end(), std::size_t{0});
  PlaneFit f = fit(points, use);
  for (int pass = 0; pass < trim_passes && f.valid; ++pass) {
    const auto keep = static_cast<std::size_t>(std::ceil(keep_fraction * static_cast<double>(use.size())));
    if (keep < 3 || keep >= use.size()) break;
    std::vector<double> dist(points.size());
    for (auto i : use) dist[i] = std::abs((points[i] - f.centroid).dot(f.normal));
    // Stable order for equal distances keeps the result independent of sort implementation details.
    std::stable_sort(use.begin(), use.end(), [&](std::size_t a, std::size_t b) { return dist[a] < dist[b]; });
    use.resize(keep);
    std::sort(use.begin(), use.end());
    f = fit(points, use);
  }
  return f;
}

}  // namespace rockdem::measure
