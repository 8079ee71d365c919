#include "measure/stress_strain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rockdem::measure {

double effective_area(double length, double width, double mean_diameter, double beta) {
  const double a = length - beta * mean_diameter;
  const double b = width - beta * mean_diameter;
  if (a <= 0 || b <= 0) throw std::invalid_argument("effective_area: beta*D is not smaller than the prism section");
  return a * b;
}

CurveSummary summarise_curve(std::span<const double> strain, std::span<const double> stress,
                             const ModulusWindow& window) {
  if (strain.size() != stress.size()) throw std::invalid_argument("summarise_curve: strain and stress differ in length");
  CurveSummary s;
  if (stress.empty()) return s;
  const auto peak = std::max_element(stress.begin(), stress.end());
  s.peak_index = static_cast<std::size_t>(peak - stress.begin());
  s.ucs = *peak;
  s.peak_strain = strain[s.peak_index];

  // Least squares over the window (pre-peak samples only), centred sums for accuracy.
  const double lo = window.lower * s.ucs, hi = window.upper * s.ucs;
  double mx = 0, my = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i <= s.peak_index; ++i)
    if (stress[i] >= lo && stress[i] <= hi) {
      mx += strain[i];
      my += stress[i];
      ++n;
    }
  s.fit_points = n;
  if (n < 3) return s;
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t i = 0; i <= s.peak_index; ++i)
    if (stress[i] >= lo && stress[i] <= hi) {
      const double dx = strain[i] - mx, dy = stress[i] - my;
      sxx += dx * dx;
      sxy += dx * dy;
      syy += dy * dy;
    }
  if (sxx <= 0) return s;
  s.youngs_modulus = sxy / sxx;
  s.fit_intercept = my - s.youngs_modulus * mx;
  s.fit_r2 = syy > 0 ? (sxy * sxy) / (sxx * syy) : 1.0;
  s.valid = true;

  // End of the linear stage: first sample above the window that falls below the line by more than `deviation`.
  for (std::size_t i = 0; i <= s.peak_index; ++i) {
    if (stress[i] <= hi) continue;
    const double line = s.fit_intercept + s.youngs_modulus * strain[i];
    if (stress[i] < (1.0 - window.deviation) * line) {
      s.linear_end_strain = strain[i];
      break;
    }
  }
  return s;
}

std::size_t post_peak_drop_index(std::span<const double> stress, double fraction, double min_peak) {
  double peak = -INFINITY;
  for (std::size_t i = 0; i < stress.size(); ++i) {
    peak = std::max(peak, stress[i]);
    if (peak > min_peak && peak > 0 && stress[i] < fraction * peak) return i;
  }
  return stress.size();
}

}  // namespace rockdem::measure
