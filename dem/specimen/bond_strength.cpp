#include "specimen/bond_strength.h"

#include "specimen/seeding.h"

#include <fmt/core.h>

#include <cstddef>
#include <stdexcept>

namespace rockdem {

StrengthModel StrengthModel::seed001(Distribution::MeanOf mean_of) {
  StrengthModel m;
  m.tensile = Distribution::weibull_with_mean(50e6, 6.0, 0.8 * 50e6, 1.2 * 50e6, mean_of);
  m.shear_mode = Shear::Ratio;
  m.shear_ratio = 2.5;
  return m;
}

StrengthModel StrengthModel::normal(double mean, double sd, double lower, double upper, double shear_ratio) {
  StrengthModel m;
  m.tensile = Distribution::normal(mean, sd, lower, upper);
  m.shear_mode = Shear::Ratio;
  m.shear_ratio = shear_ratio;
  return m;
}

std::string StrengthModel::to_toml() const {
  std::string s = fmt::format("[bond_strength]\ntensile = \"{}\"\n", tensile.describe());
  if (shear_mode == Shear::Ratio)
    s += fmt::format("shear_ratio = {:.17g}\n", shear_ratio);
  else
    s += fmt::format("shear = \"{}\"\n", shear.describe());
  return s;
}

void assign_bond_strengths(std::span<BondSpec> bonds, const StrengthModel& model, std::uint64_t scene_seed) {
  if (model.shear_mode == StrengthModel::Shear::Ratio && !(model.shear_ratio > 0.0))
    throw std::invalid_argument(fmt::format("bond strength: shear_ratio must be > 0, got {}", model.shear_ratio));
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(bonds.size());
#pragma omp parallel
  {
    // Tausworthe taus2 (L'Ecuyer 1996): simulation quality, and seeding costs 20 ns against 5 us for MT19937,
    // which matters with one stream per bond.
    GslRng rng(gsl_rng_alloc(gsl_rng_taus2));
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < n; ++i) {
      BondSpec& b = bonds[static_cast<std::size_t>(i)];
      gsl_rng_set(rng.get(), static_cast<unsigned long>(bond_stream_seed(scene_seed, b.a, b.b)));
      b.tensile_strength = model.tensile.sample(rng.get());
      b.shear_strength = model.shear_mode == StrengthModel::Shear::Ratio ? model.shear_ratio * b.tensile_strength
                                                                          : model.shear.sample(rng.get());
    }
  }
}

}  // namespace rockdem
