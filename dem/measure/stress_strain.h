#pragma once
// The macroscopic stress-strain curve of a platen test: effective area, UCS, strain at the peak,
// Young's modulus from the linear part, and the end of the linear stage.
#include <cstddef>
#include <span>

namespace rockdem::measure {

// Effective cross-section A_e = (L − βD)(B − βD) (seed 001, "effective cross sectional area", β = 1):
// the particles' centres span about one diameter less than the prism.
double effective_area(double length, double width, double mean_diameter, double beta);

struct ModulusWindow {
  // Young's modulus is the least-squares slope of stress on strain over the pre-peak samples whose stress
  // lies in [lower, upper] × UCS (an "average modulus of the linear portion", ISRM 1979/2007); the paper
  // (seed 001) calls it "the slope of the linear part of the curve" without a range.
  double lower = 0.1;
  double upper = 0.5;
  // End of the linear stage: the first pre-peak strain beyond the window at which the measured stress falls
  // below the fitted line by more than this fraction of the line's stress.
  double deviation = 0.02;
};

struct CurveSummary {
  double ucs = 0;                 // Pa, peak axial stress
  double peak_strain = 0;         // strain at the peak
  std::size_t peak_index = 0;     // sample index of the peak
  double youngs_modulus = 0;      // Pa, slope of the fit
  double fit_intercept = 0;       // Pa, stress of the fitted line at zero strain
  double fit_r2 = 0;              // coefficient of determination of the fit
  std::size_t fit_points = 0;     // samples used by the fit
  double linear_end_strain = 0;   // end of the linear stage (0 if not found before the peak)
  bool valid = false;             // false when fewer than 3 samples fall in the window
};

// strain and stress: one sample each, in loading order; compression positive.
CurveSummary summarise_curve(std::span<const double> strain, std::span<const double> stress,
                             const ModulusWindow& window = {});

// Index of the first sample after the peak at which the stress has dropped below `fraction` × peak
// (e.g. 0.8 for "80 % post-peak"); returns stress.size() when it never does. A drop counts only once the
// running peak exceeds `min_peak` (Pa), so that noise at the start of loading is not taken for failure.
std::size_t post_peak_drop_index(std::span<const double> stress, double fraction, double min_peak = 0.0);

}  // namespace rockdem::measure
