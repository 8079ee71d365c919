#include "engine/neighbor_search.h"

#include <algorithm>
#include <cmath>

#include "engine/parallel.h"

namespace rockdem {

void CellList::pairs(const std::vector<Vec3>& x, const std::vector<double>& r, double skin, int threads,
                     std::vector<std::uint32_t>& out_i, std::vector<std::uint32_t>& out_j) {
  out_i.clear();
  out_j.clear();
  const std::size_t n = x.size();
  if (n < 2) return;
  Vec3 lo = x[0], hi = x[0];
  double rmax = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    lo = lo.cwiseMin(x[k]);
    hi = hi.cwiseMax(x[k]);
    rmax = std::max(rmax, r[k]);
  }
  // Cells at least as wide as the largest cutoff, so that only the 27 surrounding cells matter;
  // widened if needed to keep the number of cells of the order of the number of particles.
  double h = 2.0 * rmax + skin;
  long nc[3];
  for (;;) {
    double total = 1.0;
    for (int d = 0; d < 3; ++d) {
      nc[d] = std::max(1L, static_cast<long>(std::floor((hi[d] - lo[d]) / h)));
      total *= static_cast<double>(nc[d]);
    }
    if (total <= 2.0 * static_cast<double>(n) + 64.0) break;
    h *= 1.26;
  }
  const std::size_t ncell = static_cast<std::size_t>(nc[0] * nc[1] * nc[2]);
  auto coord = [&](const Vec3& p, int d) {
    return std::clamp(static_cast<long>((p[d] - lo[d]) / h), 0L, nc[d] - 1);
  };
  cell_of_.resize(n);
  // at most 2 n + 64 cells (above): reserve that once
  reserve_headroom(cell_start_, 2 * n + 66);
  reserve_headroom(fill_, 2 * n + 66);
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t k = 0; k < n; ++k) {
    const long c = (coord(x[k], 2) * nc[1] + coord(x[k], 1)) * nc[0] + coord(x[k], 0);
    cell_of_[k] = static_cast<std::uint32_t>(c);
    ++cell_start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  fill_.assign(cell_start_.begin(), cell_start_.end() - 1);  // counting sort: ascending k within a cell
  for (std::size_t k = 0; k < n; ++k) cell_items_[fill_[cell_of_[k]]++] = static_cast<std::uint32_t>(k);
  const std::size_t chunks = chunk_count(n, 128);
  if (chunk_pairs_.size() < chunks) chunk_pairs_.resize(chunks);
  parallel_chunks(n, chunks, threads, [&](std::size_t c, std::size_t b, std::size_t e) {
    auto& out = chunk_pairs_[c];
    out.clear();
    reserve_headroom(out, 8 * (e - b));  // typically 3 to 6 candidates per particle
    for (std::size_t i = b; i < e; ++i) {
      const std::size_t first = out.size();
      const long cx = coord(x[i], 0), cy = coord(x[i], 1), cz = coord(x[i], 2);
      for (long z = std::max(0L, cz - 1); z <= std::min(nc[2] - 1, cz + 1); ++z)
        for (long y = std::max(0L, cy - 1); y <= std::min(nc[1] - 1, cy + 1); ++y)
          for (long xx = std::max(0L, cx - 1); xx <= std::min(nc[0] - 1, cx + 1); ++xx) {
            const std::size_t cell = static_cast<std::size_t>((z * nc[1] + y) * nc[0] + xx);
            for (std::uint32_t s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
              const std::uint32_t j = cell_items_[s];
              if (j <= i) continue;
              const double cut = r[i] + r[j] + skin;
              if ((x[j] - x[i]).squaredNorm() < cut * cut) out.emplace_back(static_cast<std::uint32_t>(i), j);
            }
          }
      std::sort(out.begin() + static_cast<long>(first), out.end());
    }
  });
  std::size_t total = 0;
  for (std::size_t c = 0; c < chunks; ++c) total += chunk_pairs_[c].size();
  reserve_headroom(out_i, total);
  reserve_headroom(out_j, total);
  for (std::size_t c = 0; c < chunks; ++c)
    for (const auto& pr : chunk_pairs_[c]) {
      out_i.push_back(pr.first);
      out_j.push_back(pr.second);
    }
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const std::vector<Vec3>& x,
                                                                       const std::vector<double>& r, double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t j = i + 1; j < x.size(); ++j) {
      const double cut = r[i] + r[j] + skin;
      if ((x[j] - x[i]).squaredNorm() < cut * cut)
        out.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  return out;
}

}  // namespace rockdem
