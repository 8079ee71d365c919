#pragma once
// The acoustic-emission catalogue: each broken bond is one AE event (seed 000), classified tensile or shear
// by the criterion that broke it (Potyondy & Cundall 2004), with the orientation of its normal and of its
// shear force relative to the horizontal plane (seed 001, Fig. 5).
#include <cstddef>
#include <span>
#include <vector>

#include "specimen/specimen.h"

namespace rockdem::measure {

enum class BreakMode { Tensile, Shear };

// One AE event as the measurement layer sees it (the engine's break event plus the macroscopic state).
struct AeEvent {
  double time = 0;      // s
  double strain = 0;    // axial strain at the event (compression positive)
  double stress = 0;    // Pa, axial stress at the event
  Vec3 position = Vec3::Zero();     // contact point, m
  Vec3 normal = Vec3::UnitZ();      // unit bond normal
  Vec3 shear_force = Vec3::Zero();  // N, shear force at failure
  BreakMode mode = BreakMode::Tensile;
};

// Signed angle (degrees, in [−90, 90]) between a line of direction d and the horizontal plane. A line has no
// sense, so d is first turned to point into the half-space x > 0 (y > 0 when x = 0, z > 0 when horizontal
// components vanish); the sign then tells whether the line rises (+) or falls (−) along +x — the dip seen
// in the x–z view of seed 001 Fig. 5, where double peaks near ±45° appear. Returns 0 for a zero vector.
double angle_to_horizontal_deg(const Vec3& d);

struct ModeCounts {
  std::size_t total = 0, tensile = 0, shear = 0;
  double tensile_fraction() const { return total ? static_cast<double>(tensile) / static_cast<double>(total) : 0.0; }
};
ModeCounts count_modes(std::span<const AeEvent> events);

// Histogram of angles in [−90, 90] with bins of `bin_deg` degrees (an angle of exactly 90 goes in the last bin).
struct AngleHistogram {
  double bin_deg = 10;
  std::vector<double> edges_deg;       // bins + 1 edges
  std::vector<std::size_t> counts;     // per bin
};
AngleHistogram angle_histogram(std::span<const double> angles_deg, double bin_deg = 10.0);

// Orientation histograms of seed 001 Fig. 5: tensile breaks by their normal, shear breaks by their shear force.
struct OrientationHistograms {
  AngleHistogram tensile_normal;
  AngleHistogram shear_force;
};
OrientationHistograms orientation_histograms(std::span<const AeEvent> events, double bin_deg = 10.0);

// Cumulative AE count at each strain sample (events counted at or before each sample's strain, for a
// monotonically loaded test) and the rate dN/dε by central differences.
struct AeCurve {
  std::vector<double> count;
  std::vector<double> rate;
};
AeCurve ae_versus_strain(std::span<const double> strain_samples, std::span<const AeEvent> events);

}  // namespace rockdem::measure
