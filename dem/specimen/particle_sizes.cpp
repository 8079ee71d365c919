#include "specimen/particle_sizes.h"

#include "specimen/seeding.h"

#include <fmt/core.h>

#include <stdexcept>

namespace rockdem {

SizeDistribution SizeDistribution::seed001(double mean_diameter) {
  SizeDistribution s;
  s.mean_diameter = mean_diameter;
  return s;
}

SizeDistribution SizeDistribution::uniform(double mean_diameter, double lower_factor, double upper_factor) {
  SizeDistribution s;
  s.kind = Kind::Uniform;
  s.mean_diameter = mean_diameter;
  s.lower_factor = lower_factor;
  s.upper_factor = upper_factor;
  return s;
}

Distribution SizeDistribution::diameters() const {
  if (!(mean_diameter > 0.0) || !(lower_factor > 0.0) || !(lower_factor <= 1.0) || !(upper_factor >= 1.0))
    throw std::invalid_argument(fmt::format(
        "size distribution: need mean_diameter > 0 and 0 < lower_factor <= 1 <= upper_factor, got {}, {}, {}",
        mean_diameter, lower_factor, upper_factor));
  const double lo = lower_factor * mean_diameter;
  const double hi = upper_factor * mean_diameter;
  if (kind == Kind::Uniform) return Distribution::uniform(lo, hi);
  return Distribution::normal(mean_diameter, relative_sd * mean_diameter, lo, hi);
}

std::string SizeDistribution::to_toml() const {
  return fmt::format(
      "[sizes]\nkind = \"{}\"\nmean_diameter = {:.17g}\nlower_factor = {:.17g}\nupper_factor = {:.17g}\n"
      "relative_sd = {:.17g}\n",
      kind == Kind::Uniform ? "uniform" : "truncated_normal", mean_diameter, lower_factor, upper_factor,
      relative_sd);
}

std::vector<double> sample_radii(const SizeDistribution& sizes, std::size_t n, std::uint64_t seed) {
  const Distribution d = sizes.diameters();
  GslRng rng = make_rng(derive_seed(seed, StreamTag::Sizes));
  std::vector<double> r(n);
  for (auto& x : r) x = 0.5 * d.sample(rng.get());
  return r;
}

}  // namespace rockdem
