#include "specimen/contact_pairs.h"

#include "engine/neighbor_search.h"

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace rockdem {

namespace {

void check_sizes(std::span<const Vec3> position, std::span<const double> radius, double gap_tolerance) {
  if (position.size() != radius.size())
    throw std::invalid_argument(fmt::format("near_pairs: {} positions but {} radii", position.size(), radius.size()));
  if (!(gap_tolerance >= 0.0) || !std::isfinite(gap_tolerance))
    throw std::invalid_argument(fmt::format("near_pairs: gap tolerance must be finite and >= 0, got {}", gap_tolerance));
}

}  // namespace

std::vector<NearPair> near_pairs(std::span<const Vec3> position, std::span<const double> radius,
                                 double gap_tolerance) {
  check_sizes(position, radius, gap_tolerance);
  std::vector<NearPair> out;
  if (position.size() < 2) return out;
  // The engine's cell list finds the candidates (|x_i - x_j| < r_i + r_j + skin, sorted by (i, j)); a skin a
  // little above the tolerance makes the test inclusive, the exact test below keeps gap <= tolerance.
  const std::vector<Vec3> x(position.begin(), position.end());
  const std::vector<double> r(radius.begin(), radius.end());
  const double skin = gap_tolerance * (1.0 + 1e-9) + 1e-12 * (r.empty() ? 0.0 : r[0]);
  CellList cells;
  std::vector<std::uint32_t> ci, cj;
  cells.pairs(x, r, skin, 1, ci, cj);
  out.reserve(ci.size());
  for (std::size_t k = 0; k < ci.size(); ++k) {
    const double gap = (x[cj[k]] - x[ci[k]]).norm() - (r[ci[k]] + r[cj[k]]);
    if (gap <= gap_tolerance) out.push_back({ci[k], cj[k], gap});
  }
  return out;
}

std::vector<NearPair> near_pairs_brute_force(std::span<const Vec3> position, std::span<const double> radius,
                                             double gap_tolerance) {
  check_sizes(position, radius, gap_tolerance);
  std::vector<NearPair> out;
  for (std::size_t i = 0; i < position.size(); ++i)
    for (std::size_t j = i + 1; j < position.size(); ++j) {
      const double gap = (position[j] - position[i]).norm() - (radius[i] + radius[j]);
      if (gap <= gap_tolerance) out.push_back({i, j, gap});
    }
  return out;
}

std::vector<unsigned> contact_counts(std::size_t n, const std::vector<NearPair>& pairs) {
  std::vector<unsigned> count(n, 0);
  for (const NearPair& p : pairs) {
    ++count[p.i];
    ++count[p.j];
  }
  return count;
}

}  // namespace rockdem
