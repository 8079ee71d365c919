#pragma once
// Orientation of the macro-fracture: a plane fitted to the post-peak bond breaks (seed 001 reports a plane
// inclined about 45° to the axis). Least-squares plane through the points (normal = eigenvector of the
// smallest eigenvalue of their covariance), refitted after trimming the points farthest from it, so that
// scattered breaks away from the band weigh less.
#include <span>

#include "specimen/specimen.h"

namespace rockdem::measure {

struct PlaneFit {
  Vec3 centroid = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();       // unit, with normal.z() >= 0
  double angle_to_axis_deg = 0;      // angle between the plane and the load axis z: 0 vertical, 90 horizontal
  double planarity = 0;              // 1 − λmin/λmid: 1 for points on a plane, about 0 for an isotropic cloud
  std::size_t points_used = 0;
  bool valid = false;                // false with fewer than 3 points or a degenerate (collinear) cloud
};

// keep_fraction: the share of points kept at each of `trim_passes` refits (the nearest to the current plane).
PlaneFit fit_failure_plane(std::span<const Vec3> points, double keep_fraction = 0.8, int trim_passes = 2);

}  // namespace rockdem::measure
