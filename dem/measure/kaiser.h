#pragma once
// Kaiser-effect analysis of a load–unload test (seed 000): for each reload, the stress at AE onset, the
// previous maximum stress and the felicity ratio FR = onset stress / previous maximum (FR ≈ 1: Kaiser effect).
#include <cstddef>
#include <span>
#include <vector>

namespace rockdem::measure {

struct KaiserSettings {
  // AE onset on a reload: the first sample at which the AE count accumulated since the start of that
  // reload reaches `onset_events`. A few events during the reversal can come from dynamics at the turn;
  // requiring several filters them out. The method is the "AE count threshold" onset of Lavrov (2003).
  std::size_t onset_events = 3;
};

struct KaiserCycle {
  std::size_t cycle = 0;            // 1 for the first reload
  double previous_max_stress = 0;   // Pa, the highest stress of everything before this reload
  double onset_stress = 0;          // Pa, stress at AE onset (0 when no onset)
  double felicity_ratio = 0;        // onset / previous max (0 when no onset)
  bool onset_found = false;
};

// stress: Pa per sample; ae_count: cumulative AE count per sample; loading: true for samples taken while the
// protocol is loading (stress rising), false while unloading or holding. A reload is a run of loading samples
// that follows an unloading run.
std::vector<KaiserCycle> kaiser_analysis(std::span<const double> stress, std::span<const double> ae_count,
                                         std::span<const char> loading, const KaiserSettings& settings = {});

}  // namespace rockdem::measure
