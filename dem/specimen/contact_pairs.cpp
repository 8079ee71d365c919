#include "specimen/contact_pairs.h"

#include <fmt/core.h>

#include <algorithm>
#include <array>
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
  const std::size_t n = position.size();
  std::vector<NearPair> out;
  if (n < 2) return out;

  Vec3 lo = position[0], hi = position[0];
  double rmax = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    lo = lo.cwiseMin(position[i]);
    hi = hi.cwiseMax(position[i]);
    rmax = std::max(rmax, radius[i]);
  }
  const double cell = std::max(2.0 * rmax + gap_tolerance, 1e-300);
  std::array<std::int64_t, 3> dims{};
  for (int k = 0; k < 3; ++k) dims[static_cast<std::size_t>(k)] = static_cast<std::int64_t>(std::floor((hi[k] - lo[k]) / cell)) + 1;
  auto coord = [&](const Vec3& x, int k) {
    const auto c = static_cast<std::int64_t>(std::floor((x[k] - lo[k]) / cell));
    return std::clamp<std::int64_t>(c, 0, dims[static_cast<std::size_t>(k)] - 1);
  };
  const std::int64_t ncell = dims[0] * dims[1] * dims[2];

  // Counting sort of particles into cells (particles of a cell in increasing index order).
  std::vector<std::int64_t> cell_of(n);
  std::vector<std::size_t> start(static_cast<std::size_t>(ncell) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& x = position[i];
    cell_of[i] = (coord(x, 2) * dims[1] + coord(x, 1)) * dims[0] + coord(x, 0);
    ++start[static_cast<std::size_t>(cell_of[i]) + 1];
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(ncell); ++c) start[c + 1] += start[c];
  std::vector<std::size_t> members(n);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) members[fill[static_cast<std::size_t>(cell_of[i])]++] = i;
  }

  std::vector<NearPair> mine;
  for (std::size_t i = 0; i < n; ++i) {
    mine.clear();
    const Vec3& xi = position[i];
    const std::int64_t cx = coord(xi, 0), cy = coord(xi, 1), cz = coord(xi, 2);
    for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, dims[2] - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, dims[1] - 1); ++y)
        for (std::int64_t x = std::max<std::int64_t>(cx - 1, 0); x <= std::min(cx + 1, dims[0] - 1); ++x) {
          const auto c = static_cast<std::size_t>((z * dims[1] + y) * dims[0] + x);
          for (std::size_t m = start[c]; m < start[c + 1]; ++m) {
            const std::size_t j = members[m];
            if (j <= i) continue;
            const double gap = (position[j] - xi).norm() - (radius[i] + radius[j]);
            if (gap <= gap_tolerance) mine.push_back({i, j, gap});
          }
        }
    std::sort(mine.begin(), mine.end(), [](const NearPair& a, const NearPair& b) { return a.j < b.j; });
    out.insert(out.end(), mine.begin(), mine.end());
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
