#pragma once
// Deterministic OpenMP loops: a range is cut into a number of chunks that depends only on its length
// (never on the thread count); per-chunk partial results are combined in chunk order afterwards.
// Each thread takes a contiguous block of chunks (static schedule): the storage order is spatial, so a
// thread keeps working on the same region of the specimen in every pass and reads mostly data that it
// wrote itself; a dynamic schedule made the other core's cache lines travel at every pass and cost
// 1.7-1.9 x the single-thread CPU time (docs/performance.md). The result is bitwise identical for any
// number of threads, since the chunks do not depend on it.
#include <algorithm>
#include <cstddef>

namespace rockdem {

// About `grain` items per chunk, at most 512 chunks.
inline std::size_t chunk_count(std::size_t n, std::size_t grain = 256) {
  return std::clamp<std::size_t>((n + grain - 1) / grain, 1, 512);
}

// One thread, or a range too short to share: a plain loop. (An `omp parallel if (false)` region still
// enters libgomp, which sets up a team of one on every call.)
template <class F>
void parallel_chunks(std::size_t n, std::size_t chunks, int threads, F&& f) {
  if (threads <= 1 || n <= 512) {
    for (std::size_t c = 0; c < chunks; ++c) f(c, n * c / chunks, n * (c + 1) / chunks);
    return;
  }
  const long nc = static_cast<long>(chunks);
#pragma omp parallel for schedule(static) num_threads(threads)
  for (long c = 0; c < nc; ++c) {
    const std::size_t uc = static_cast<std::size_t>(c);
    f(uc, n * uc / chunks, n * (uc + 1) / chunks);
  }
}

}  // namespace rockdem
