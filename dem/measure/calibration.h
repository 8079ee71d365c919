#pragma once
// Calibration of micro-parameters on macro-properties (seed 001 gives E = 49.4 GPa and UCS = 217.4 MPa but not
// the bond radius multiplier, bond modulus or stiffness ratio; papers/README.md "Not reported").
//
// The misfit of one evaluation is f = ln²(E / E*) + ln²(UCS / UCS*): relative, symmetric in over- and
// under-shoot, and zero only at the targets. The parameters are searched in ln space (they are positive and
// span decades), with GSL's Nelder-Mead simplex (gsl_multimin_fminimizer_nmsimplex2). The search stops when
// both E and UCS are within `tolerance` (relative), when the simplex is smaller than `simplex_tolerance` (in ln
// units), or after `max_evaluations` evaluations of the model. An evaluation that fails (a run that stopped,
// a non-finite result) gets a large misfit so that the simplex moves away from it.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace rockdem::measure {

struct CalibrationParameter {
  std::string key;        // scene key, e.g. "bonds.modulus"
  double initial = 1.0;   // starting value (SI units)
  double lower = 0.0;     // bounds (> 0); values are clamped into them before an evaluation
  double upper = 0.0;
};

struct CalibrationTargets {
  double youngs_modulus = 0.0;  // Pa
  double ucs = 0.0;             // Pa
};

struct CalibrationSettings {
  int max_evaluations = 20;
  double tolerance = 0.02;          // relative error on E and on UCS at which the search stops
  double initial_step = 0.3;        // simplex size in ln units (0.3: the first vertices are ~35 % away)
  double simplex_tolerance = 1e-3;  // ln units
};

// What one model evaluation returns (E and UCS measured on the specimen).
struct MacroProperties {
  double youngs_modulus = 0.0;  // Pa
  double ucs = 0.0;             // Pa
  bool ok = true;               // false: the run failed
};

struct CalibrationEvaluation {
  std::vector<double> values;  // parameter values used (SI)
  MacroProperties result;
  double misfit = 0.0;
  double wall_s = 0.0;
};

struct CalibrationResult {
  std::vector<double> best;               // parameter values of the best evaluation
  MacroProperties best_result;
  double best_misfit = 0.0;
  std::vector<CalibrationEvaluation> history;  // every evaluation, in order
  bool converged = false;                 // both relative errors <= tolerance at the best evaluation
  std::string stop_reason;                // "tolerance", "simplex", "max_evaluations"
};

using MacroModel = std::function<MacroProperties(const std::vector<double>& values)>;

// ln²(E/E*) + ln²(UCS/UCS*); 1e3 for a failed or non-finite evaluation.
double calibration_misfit(const MacroProperties& m, const CalibrationTargets& t);

// Nelder-Mead over ln(values). Throws std::invalid_argument for empty or inconsistent parameters.
CalibrationResult calibrate(const std::vector<CalibrationParameter>& parameters, const CalibrationTargets& targets,
                            const MacroModel& model, const CalibrationSettings& settings = {});

}  // namespace rockdem::measure
