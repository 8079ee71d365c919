#include "measure/measurement_particles.h"

#include <limits>
#include <stdexcept>

namespace rockdem::measure {
namespace {

// Picks, for each of n targets on one face, the nearest unused particle (distance from the target to the
// particle's outermost point in the face's outward direction).
std::vector<std::size_t> pick_face(std::span<const Vec3> position, std::span<const double> radius,
                                   const Vec3& outward, const Vec3& face_point, const Box& box, int per_face,
                                   std::vector<char>& used) {
  std::vector<std::size_t> out;
  const double h = box.size().z();
  for (int k = 1; k <= per_face; ++k) {
    Vec3 target = face_point;
    target.z() = box.lo.z() + h * k / (per_face + 1);
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_i = position.size();
    for (std::size_t i = 0; i < position.size(); ++i) {
      if (used[i]) continue;
      const double d = (position[i] + radius[i] * outward - target).squaredNorm();
      if (d < best) {
        best = d;
        best_i = i;
      }
    }
    if (best_i == position.size()) throw std::invalid_argument("select_measurement_particles: too few particles");
    used[best_i] = 1;
    out.push_back(best_i);
  }
  return out;
}

double mean_coordinate(const std::vector<std::size_t>& idx, std::span<const Vec3> p, int axis) {
  double s = 0;
  for (std::size_t i : idx) s += p[i][axis];
  return s / static_cast<double>(idx.size());
}

}  // namespace

MeasurementSet select_measurement_particles(std::span<const Vec3> position, std::span<const double> radius,
                                            const Box& box, int per_face) {
  if (position.size() != radius.size()) throw std::invalid_argument("select_measurement_particles: size mismatch");
  if (per_face < 1) throw std::invalid_argument("select_measurement_particles: per_face must be at least 1");
  std::vector<char> used(position.size(), 0);
  const Vec3 c = 0.5 * (box.lo + box.hi);
  MeasurementSet s;
  s.x_minus = pick_face(position, radius, -Vec3::UnitX(), Vec3(box.lo.x(), c.y(), 0), box, per_face, used);
  s.x_plus = pick_face(position, radius, Vec3::UnitX(), Vec3(box.hi.x(), c.y(), 0), box, per_face, used);
  s.y_minus = pick_face(position, radius, -Vec3::UnitY(), Vec3(c.x(), box.lo.y(), 0), box, per_face, used);
  s.y_plus = pick_face(position, radius, Vec3::UnitY(), Vec3(c.x(), box.hi.y(), 0), box, per_face, used);
  return s;
}

LateralStrain lateral_strain(const MeasurementSet& set, std::span<const Vec3> initial, std::span<const Vec3> current) {
  if (set.empty()) return {};
  const double wx0 = mean_coordinate(set.x_plus, initial, 0) - mean_coordinate(set.x_minus, initial, 0);
  const double wy0 = mean_coordinate(set.y_plus, initial, 1) - mean_coordinate(set.y_minus, initial, 1);
  const double wx = mean_coordinate(set.x_plus, current, 0) - mean_coordinate(set.x_minus, current, 0);
  const double wy = mean_coordinate(set.y_plus, current, 1) - mean_coordinate(set.y_minus, current, 1);
  return {(wx - wx0) / wx0, (wy - wy0) / wy0};
}

PoissonRatio poisson_ratio(const LateralStrain& lateral, double axial_strain) {
  if (axial_strain == 0) return {};
  // Extension-positive lateral strain against compression-positive axial strain: ν = ε_lat / ε_ax.
  return {(lateral.ex + lateral.ey) / (2 * axial_strain), lateral.ex / axial_strain, lateral.ey / axial_strain};
}

}  // namespace rockdem::measure
