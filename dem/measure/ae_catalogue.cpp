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

std::vector<double> normalised_histogram(const AngleHistogram& h) {
  std::size_t total = 0;
  for (auto c : h.counts) total += c;
  std::vector<double> d(h.counts.size(), 0.0);
  if (total == 0) return d;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const double w = h.edges_deg.size() > i + 1 ? h.edges_deg[i + 1] - h.edges_deg[i] : h.bin_deg;
    d[i] = w > 0 ? static_cast<double>(h.counts[i]) / static_cast<double>(total) / w : 0.0;
  }
  return d;
}

std::vector<HistogramMode> histogram_modes(const AngleHistogram& h, const ModeSettings& st) {
  const std::size_t B = h.counts.size();
  std::vector<HistogramMode> modes;
  if (B < 3) return modes;
  auto at = [B](std::size_t i, long step) {  // circular neighbour
    const long b = static_cast<long>(B);
    return static_cast<std::size_t>(((static_cast<long>(i) + step) % b + b) % b);
  };
  std::vector<double> s(B);
  for (std::size_t i = 0; i < B; ++i) {
    const double c = static_cast<double>(h.counts[i]);
    s[i] = st.smooth ? 0.25 * (static_cast<double>(h.counts[at(i, -1)]) + 2 * c + static_cast<double>(h.counts[at(i, 1)]))
                     : c;
  }
  for (std::size_t i = 0; i < B; ++i) {
    const double l = s[at(i, -1)], r = s[at(i, 1)];
    // A maximum; on a plateau the first bin of it (so a plateau gives one mode).
    if (!(s[i] > l && s[i] >= r)) continue;
    double col_side[2];
    for (int side = 0; side < 2; ++side) {
      const long dir = side == 0 ? -1 : 1;
      double m = s[i];
      for (long k = 1; k < static_cast<long>(B); ++k) {
        const double v = s[at(i, dir * k)];
        if (v > s[i]) break;
        m = std::min(m, v);
      }
      col_side[side] = m;
    }
    const double col = std::max(col_side[0], col_side[1]);
    if (!(s[i] - col > st.noise_factor * std::sqrt(s[i] + col))) continue;
    double delta = 0;
    const double curv = l - 2 * s[i] + r;
    if (curv < 0) delta = std::clamp(0.5 * (l - r) / curv, -0.5, 0.5);
    const double centre = h.edges_deg.size() > i + 1 ? 0.5 * (h.edges_deg[i] + h.edges_deg[i + 1])
                                                       : -90.0 + h.bin_deg * (static_cast<double>(i) + 0.5);
    double a = centre + delta * h.bin_deg;
    if (a > 90.0) a -= 180.0;
    if (a <= -90.0) a += 180.0;
    modes.push_back({a, s[i], col, i});
  }
  std::sort(modes.begin(), modes.end(),
            [](const HistogramMode& x, const HistogramMode& y) { return x.angle_deg < y.angle_deg; });
  return modes;
}

bool is_double_peak(std::span<const HistogramMode> modes, double centre_deg, double half_width_deg) {
  if (modes.size() != 2) return false;
  const double a = modes[0].angle_deg, b = modes[1].angle_deg;
  auto near = [&](double x) { return std::abs(std::abs(x) - centre_deg) <= half_width_deg; };
  return a * b < 0 && near(a) && near(b);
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
