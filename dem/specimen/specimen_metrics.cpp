#include "specimen/specimen_metrics.h"

#include "specimen/contact_pairs.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <numbers>
#include <stdexcept>
#include <unordered_set>

namespace rockdem {

namespace {

// Area of the disc (centre 0, radius rho) in {x > a, y > b}. With G(x) = int_0^x sqrt(rho^2 - t^2) dt,
// for a, b >= 0: Q = G(w) - G(a) - b (w - a), w = sqrt(rho^2 - b^2), when a^2 + b^2 < rho^2 (else 0);
// a negative bound is reflected: Q(a, b) = S(b) - Q(-a, b), S(b) the area of {y > b}.
// sqrt(rho^2 - x^2) as sqrt((rho - x)(rho + x)), and asin(x / rho) as atan2(x, that root): both stay
// accurate near x = rho, where asin(x / rho) turns a rounding of 1e-16 in x / rho into 1e-8.
double chord_half(double x, double rho) { return std::sqrt(std::max((rho - x) * (rho + x), 0.0)); }
double primitive(double x, double rho) {
  x = std::clamp(x, -rho, rho);
  const double s = chord_half(x, rho);
  return 0.5 * (x * s + rho * rho * std::atan2(x, s));
}
double half_plane_area(double a, double rho) { return 2.0 * (primitive(rho, rho) - primitive(a, rho)); }
double quadrant_area(double a, double b, double rho) {
  a = std::clamp(a, -rho, rho);
  b = std::clamp(b, -rho, rho);
  if (a < 0.0) return half_plane_area(b, rho) - quadrant_area(-a, b, rho);
  if (b < 0.0) return half_plane_area(a, rho) - quadrant_area(a, -b, rho);
  if (a * a + b * b >= rho * rho) return 0.0;
  const double w = chord_half(b, rho);
  return primitive(w, rho) - primitive(a, rho) - b * (w - a);
}
// Area of the disc in the rectangle [x0, x1] x [y0, y1] (coordinates relative to the centre).
double disc_rectangle_area(double rho, double x0, double x1, double y0, double y1) {
  if (rho <= 0.0) return 0.0;
  return std::max(0.0, quadrant_area(x0, y0, rho) - quadrant_area(x1, y0, rho) - quadrant_area(x0, y1, rho) +
                           quadrant_area(x1, y1, rho));
}

struct Slice {
  double r, cz, x0, x1, y0, y1;
};

double slice_area(double z, void* params) {
  const auto* s = static_cast<const Slice*>(params);
  const double dz = z - s->cz;
  return disc_rectangle_area(chord_half(dz, s->r), s->x0, s->x1, s->y0, s->y1);
}

}  // namespace

double sphere_box_volume(const Vec3& c, double r, const Box& box) {
  const Vec3 lo = box.lo - c;  // box relative to the centre
  const Vec3 hi = box.hi - c;
  if ((lo.array() >= r).any() || (hi.array() <= -r).any()) return 0.0;
  const double z0 = std::max(lo.z(), -r);
  const double z1 = std::min(hi.z(), r);
  // Slab volume of the sphere between z0 and z1: pi int (r^2 - z^2) dz.
  auto slab = [r](double a, double b) { return std::numbers::pi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0); };
  const bool disc_inside = lo.x() <= -r && hi.x() >= r && lo.y() <= -r && hi.y() >= r;
  if (disc_inside) return slab(z0, z1);

  // Kinks of the slice area where the slice circle passes an edge or a corner of the rectangle.
  std::vector<double> points{z0, z1};
  auto add_kink = [&](double d2) {
    if (d2 < r * r) {
      const double h = std::sqrt(r * r - d2);
      for (double z : {-h, h})
        if (z > z0 && z < z1) points.push_back(z);
    }
  };
  for (double x : {lo.x(), hi.x()}) add_kink(x * x);
  for (double y : {lo.y(), hi.y()}) add_kink(y * y);
  for (double x : {lo.x(), hi.x()})
    for (double y : {lo.y(), hi.y()}) add_kink(x * x + y * y);
  std::sort(points.begin(), points.end());
  // Merge kinks closer than 1e-9 r (two edges at the same distance give the same kink up to round-off;
  // a sliver of an interval between them would stall the quadrature).
  points.erase(std::unique(points.begin(), points.end(), [r](double a, double b) { return b - a < 1e-9 * r; }),
               points.end());
  points.back() = z1;

  Slice slice{r, 0.0, lo.x(), hi.x(), lo.y(), hi.y()};
  gsl_function fn{&slice_area, &slice};
  constexpr std::size_t kLimit = 200;
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
      gsl_integration_workspace_alloc(kLimit), gsl_integration_workspace_free);
  double result = 0.0;
  double error = 0.0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int status = gsl_integration_qagp(&fn, points.data(), points.size(), 1e-15 * r * r * r, 1e-12, kLimit, ws.get(),
                                          &result, &error);
  gsl_set_error_handler(old);
  if (status != 0 && status != GSL_EROUND)
    throw std::runtime_error(fmt::format("sphere_box_volume: GSL integration failed ({})", gsl_strerror(status)));
  return result;
}

double box_porosity(const Specimen& s) {
  const Vec3 size = s.box.size();
  const double volume = size.prod();
  if (!(volume > 0.0)) throw std::invalid_argument("box_porosity: the specimen box has no volume");
  double solid = 0.0;
  for (double r : s.radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  return 1.0 - solid / volume;
}

double region_porosity(const Specimen& s, const Box& region) {
  const double volume = region.size().prod();
  if (!(volume > 0.0)) throw std::invalid_argument("region_porosity: the region has no volume");
  double solid = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) solid += sphere_box_volume(s.position[i], s.radius[i], region);
  return 1.0 - solid / volume;
}

Box interior_box(const Box& box, double margin) {
  Box b{box.lo + Vec3::Constant(margin), box.hi - Vec3::Constant(margin)};
  if ((b.hi.array() <= b.lo.array()).any())
    throw std::invalid_argument(fmt::format("interior_box: margin {} m leaves nothing of the box", margin));
  return b;
}

double coordination_number(const Specimen& s, double gap_tolerance) {
  if (s.size() == 0) return 0.0;
  return 2.0 * static_cast<double>(near_pairs(s.position, s.radius, gap_tolerance).size()) / static_cast<double>(s.size());
}

namespace {
bool inside(const Vec3& x, const Box& b) { return (x.array() >= b.lo.array()).all() && (x.array() <= b.hi.array()).all(); }

double mean_count_in(const Specimen& s, const std::vector<unsigned>& count, const Box& region) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (inside(s.position[i], region)) {
      sum += count[i];
      ++n;
    }
  return n == 0 ? 0.0 : sum / static_cast<double>(n);
}
}  // namespace

double coordination_number_in(const Specimen& s, double gap_tolerance, const Box& region) {
  return mean_count_in(s, contact_counts(s.size(), near_pairs(s.position, s.radius, gap_tolerance)), region);
}

double bonds_per_particle(const Specimen& s) {
  return s.size() == 0 ? 0.0 : 2.0 * static_cast<double>(s.bonds.size()) / static_cast<double>(s.size());
}

std::vector<std::size_t> find_floaters(const Specimen& s, unsigned min_contacts, double gap_tolerance) {
  const auto count = contact_counts(s.size(), near_pairs(s.position, s.radius, gap_tolerance));
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < count.size(); ++i)
    if (count[i] < min_contacts) out.push_back(i);
  return out;
}

void remove_particles(Specimen& s, const std::vector<char>& drop) {
  if (drop.size() != s.size())
    throw std::invalid_argument(fmt::format("remove_particles: {} flags for {} particles", drop.size(), s.size()));
  std::unordered_set<std::uint32_t> dropped_ids;
  std::size_t k = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (drop[i]) {
      dropped_ids.insert(s.id[i]);
      continue;
    }
    s.id[k] = s.id[i];
    s.position[k] = s.position[i];
    s.radius[k] = s.radius[i];
    ++k;
  }
  s.id.resize(k);
  s.position.resize(k);
  s.radius.resize(k);
  std::erase_if(s.bonds, [&](const BondSpec& b) { return dropped_ids.count(b.a) || dropped_ids.count(b.b); });
}

std::size_t remove_floaters(Specimen& s, unsigned min_contacts, double gap_tolerance) {
  std::size_t removed = 0;
  for (;;) {
    const auto floaters = find_floaters(s, min_contacts, gap_tolerance);
    if (floaters.empty()) return removed;
    std::vector<char> drop(s.size(), 0);
    for (std::size_t i : floaters) drop[i] = 1;
    remove_particles(s, drop);
    removed += floaters.size();
  }
}

Eigen::Matrix3d fabric_tensor(const Specimen& s, double gap_tolerance, const Box& region) {
  Eigen::Matrix3d phi = Eigen::Matrix3d::Zero();
  std::size_t n = 0;
  for (const NearPair& c : near_pairs(s.position, s.radius, gap_tolerance)) {
    if (!inside(s.position[c.i], region) || !inside(s.position[c.j], region)) continue;
    const Vec3 u = (s.position[c.j] - s.position[c.i]).normalized();
    phi += u * u.transpose();
    ++n;
  }
  return n == 0 ? phi : Eigen::Matrix3d(phi / static_cast<double>(n));
}

double fabric_deviator(const Eigen::Matrix3d& phi) {
  if (phi.trace() == 0.0) return 0.0;
  const Eigen::Matrix3d dev = phi - phi.trace() / 3.0 * Eigen::Matrix3d::Identity();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(dev, Eigen::EigenvaluesOnly).eigenvalues().cwiseAbs().maxCoeff();
}

double mechanical_coordination(const std::vector<unsigned>& count) {
  double contacts2 = 0.0;  // 2 C
  std::size_t n0 = 0, n1 = 0;
  for (unsigned c : count) {
    contacts2 += c;
    n0 += c == 0;
    n1 += c == 1;
  }
  const double n = static_cast<double>(count.size() - n0 - n1);
  return n > 0.0 ? (contacts2 - static_cast<double>(n1)) / n : 0.0;
}

SpecimenMetrics measure_specimen(const Specimen& s, double gap_tolerance, unsigned min_contacts, double margin) {
  SpecimenMetrics m;
  m.particles = s.size();
  m.bonds = s.bonds.size();
  if (s.size() == 0) return m;
  if (margin < 0.0) margin = 2.0 * *std::max_element(s.radius.begin(), s.radius.end());
  const Box interior = interior_box(s.box, margin);
  const auto pairs = near_pairs(s.position, s.radius, gap_tolerance);
  const auto count = contact_counts(s.size(), pairs);
  m.box_porosity = box_porosity(s);
  m.interior_porosity = region_porosity(s, interior);
  m.interior_margin = margin;
  m.coordination = 2.0 * static_cast<double>(pairs.size()) / static_cast<double>(s.size());
  m.interior_coordination = mean_count_in(s, count, interior);
  m.bonds_per_particle = bonds_per_particle(s);
  m.floaters = static_cast<std::size_t>(std::count_if(count.begin(), count.end(), [&](unsigned c) { return c < min_contacts; }));
  m.mechanical_coordination = mechanical_coordination(count);
  const auto touching = contact_counts(s.size(), near_pairs(s.position, s.radius, 0.0));
  m.touching_coordination = std::accumulate(touching.begin(), touching.end(), 0.0) / static_cast<double>(s.size());
  m.touching_mechanical_coordination = mechanical_coordination(touching);
  m.coordination_histogram.assign(*std::max_element(count.begin(), count.end()) + 1u, 0);
  for (unsigned c : count) ++m.coordination_histogram[c];
  m.fabric = fabric_tensor(s, gap_tolerance, interior);
  m.fabric_deviator = fabric_deviator(m.fabric);
  return m;
}

}  // namespace rockdem
