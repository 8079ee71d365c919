#include "measure/ae_catalogue.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rockdem::measure {

double angle_to_horizontal_deg(const Vec3& d_in) {
  Vec3 d = d_in;
  if (d.squaredNorm() == 0) return 0.0;
  const bool flip = d.x() < 0 || (d.x() == 0 && (d.y() < 0 || (d.y() == 0 && d.z() < 0)));
  if (flip) d = -d;
  const double horizontal = std::hypot(d.x(), d.y());
  return std::atan2(d.z(), horizontal) * 180.0 / std::numbers::pi;
}

ModeCounts count_modes(std::span<const AeEvent> events) {
  ModeCounts c;
  c.total = events.size();
  for (const auto& e : events) (e.mode == BreakMode::Tensile ? c.tensile : c.shear)++;
  return c;
}

AngleHistogram angle_histogram(std::span<const double> angles_deg, double bin_deg) {
  if (!(bin_deg > 0) || bin_deg > 180) throw std::invalid_argument("angle_histogram: bin width must be in (0, 180]");
  AngleHistogram h;
  h.bin_deg = bin_deg;
  const auto bins = static_cast<std::size_t>(std::ceil(180.0 / bin_deg - 1e-9));
  h.counts.assign(bins, 0);
  for (std::size_t i = 0; i <= bins; ++i) h.edges_deg.push_back(std::min(90.0, -90.0 + bin_deg * static_cast<double>(i)));
  for (double a : angles_deg) {
    if (!(a >= -90.0 && a <= 90.0)) continue;
    auto k = static_cast<std::size_t>((a + 90.0) / bin_deg);
    h.counts[std::min(k, bins - 1)]++;
  }
  return h;
}

OrientationHistograms orientation_histograms(std::span<const AeEvent> events, double bin_deg) {
  std::vector<double> tn, sf;
  for (const auto& e : events) {
    if (e.mode == BreakMode::Tensile)
      tn.push_back(angle_to_horizontal_deg(e.normal));
    else
      sf.push_back(angle_to_horizontal_deg(e.shear_force));
  }
  return {angle_histogram(tn, bin_deg), angle_histogram(sf, bin_deg)};
}

AeCurve ae_versus_strain(std::span<const double> strain_samples, std::span<const AeEvent> events) {
  std::vector<double> es;
  es.reserve(events.size());
  for (const auto& e : events) es.push_back(e.strain);
  std::sort(es.begin(), es.end());
  AeCurve c;
  c.count.resize(strain_samples.size());
  for (std::size_t i = 0; i < strain_samples.size(); ++i)
    c.count[i] = static_cast<double>(std::upper_bound(es.begin(), es.end(), strain_samples[i]) - es.begin());
  c.rate.assign(strain_samples.size(), 0.0);
  for (std::size_t i = 0; i < strain_samples.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = std::min(i + 1, strain_samples.size() - 1);
    const double de = strain_samples[b] - strain_samples[a];
    if (b > a && de != 0) c.rate[i] = (c.count[b] - c.count[a]) / de;
  }
  return c;
}

}  // namespace rockdem::measure
