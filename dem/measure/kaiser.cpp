#include "measure/kaiser.h"

#include <algorithm>
#include <stdexcept>

namespace rockdem::measure {

std::vector<KaiserCycle> kaiser_analysis(std::span<const double> stress, std::span<const double> ae_count,
                                         std::span<const char> loading, const KaiserSettings& settings) {
  if (stress.size() != ae_count.size() || stress.size() != loading.size())
    throw std::invalid_argument("kaiser_analysis: series differ in length");
  std::vector<KaiserCycle> cycles;
  double max_before = 0;
  bool seen_unload = false;
  std::size_t i = 0;
  const std::size_t n = stress.size();
  while (i < n) {
    if (!loading[i]) {
      seen_unload = true;
      max_before = std::max(max_before, stress[i]);
      ++i;
      continue;
    }
    // A loading run [i, j).
    std::size_t j = i;
    while (j < n && loading[j]) ++j;
    if (seen_unload) {
      KaiserCycle c;
      c.cycle = cycles.size() + 1;
      c.previous_max_stress = max_before;
      const double base = i > 0 ? ae_count[i - 1] : 0.0;
      for (std::size_t k = i; k < j; ++k)
        if (ae_count[k] - base >= static_cast<double>(settings.onset_events)) {
          c.onset_found = true;
          c.onset_stress = stress[k];
          c.felicity_ratio = max_before > 0 ? stress[k] / max_before : 0.0;
          break;
        }
      cycles.push_back(c);
    }
    for (std::size_t k = i; k < j; ++k) max_before = std::max(max_before, stress[k]);
    seen_unload = false;
    i = j;
  }
  return cycles;
}

}  // namespace rockdem::measure
