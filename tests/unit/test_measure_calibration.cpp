// Calibration by Nelder-Mead (measure/calibration.h) on synthetic macro-models whose solution is known in
// closed form, so that the minimiser, the ln-space parametrisation and the stopping rules are checked
// without running the DEM.
#include "measure/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace rockdem::measure {
namespace {

// A power-law model of the kind a bonded-particle material follows: E ~ Ebar^a lambda^b, UCS ~ lambda^c
// (Potyondy & Cundall 2004 report E rising with the bond modulus and strength with the bond radius).
MacroProperties power_model(const std::vector<double>& v) {
  return {30e9 * std::pow(v[0] / 100e9, 0.9) * std::pow(v[1], 0.4), 150e6 * std::pow(v[1], 1.5) * std::pow(v[0] / 100e9, 0.1), true};
}

TEST(MeasureCalibration, MisfitIsZeroOnTargetAndSymmetricInLn) {
  const CalibrationTargets t{50e9, 200e6};
  EXPECT_DOUBLE_EQ(calibration_misfit({50e9, 200e6, true}, t), 0.0);
  // ln(2)^2 either way: over- and under-shoot by the same factor cost the same.
  EXPECT_NEAR(calibration_misfit({100e9, 200e6, true}, t), calibration_misfit({25e9, 200e6, true}, t), 1e-15);
  EXPECT_EQ(calibration_misfit({50e9, 200e6, false}, t), 1e3);
  EXPECT_EQ(calibration_misfit({NAN, 200e6, true}, t), 1e3);
}

TEST(MeasureCalibration, RecoversTheClosedFormSolutionOfAPowerLawModel) {
  // Exact solution: from UCS, lambda^1.5 (Ebar/1e11)^0.1 = 4/3; from E, (Ebar/1e11)^0.9 lambda^0.4 = 5/3.
  const std::vector<CalibrationParameter> p{{"bonds.modulus", 100e9, 10e9, 1e12}, {"bonds.radius_multiplier", 0.5, 0.05, 5.0}};
  const CalibrationTargets t{50e9, 200e6};
  CalibrationSettings s;
  s.max_evaluations = 400;
  s.tolerance = 1e-4;
  s.simplex_tolerance = 1e-9;  // let the output tolerance, not the simplex size, end the search
  const CalibrationResult r = calibrate(p, t, power_model, s);
  ASSERT_TRUE(r.converged) << r.stop_reason;
  EXPECT_EQ(r.stop_reason, "tolerance");
  const MacroProperties m = power_model(r.best);
  EXPECT_NEAR(m.youngs_modulus / t.youngs_modulus, 1.0, 1e-4);
  EXPECT_NEAR(m.ucs / t.ucs, 1.0, 1e-4);
  // Solve the 2x2 linear system in ln space: 0.9 x + 0.4 y = ln(5/3), 0.1 x + 1.5 y = ln(4/3).
  const double a = std::log(5.0 / 3.0), b = std::log(4.0 / 3.0), det = 0.9 * 1.5 - 0.4 * 0.1;
  const double x = (a * 1.5 - 0.4 * b) / det, y = (0.9 * b - 0.1 * a) / det;
  // Tolerance 1e-4 on both outputs bounds the ln-parameter error by |J^-1| 1e-4 < 1e-3.
  EXPECT_NEAR(std::log(r.best[0] / 100e9), x, 1e-3);
  EXPECT_NEAR(std::log(r.best[1]), y, 1e-3);
}

TEST(MeasureCalibration, HistoryIsCompleteAndBestIsItsMinimum) {
  const std::vector<CalibrationParameter> p{{"a", 100e9, 10e9, 1e12}, {"b", 0.5, 0.05, 5.0}};
  CalibrationSettings s;
  s.max_evaluations = 7;
  s.tolerance = 1e-6;
  int calls = 0;
  const CalibrationResult r = calibrate(p, {50e9, 200e6}, [&](const std::vector<double>& v) { ++calls; return power_model(v); }, s);
  EXPECT_EQ(calls, 7);  // the budget is the number of model runs, exactly
  EXPECT_EQ(r.history.size(), 7u);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.stop_reason, "max_evaluations");
  double best = 1e300;
  for (const auto& e : r.history) best = std::min(best, e.misfit);
  EXPECT_EQ(r.best_misfit, best);
  // The first vertex is the initial guess (through exp(ln x): round-off only).
  EXPECT_NEAR(r.history.front().values[0] / 100e9, 1.0, 1e-14);
}

TEST(MeasureCalibration, ValuesStayInsideTheirBoundsAndFailedRunsAreAvoided) {
  // The model fails (a blow-up, say) above lambda = 1; the optimum lies beyond it, so the search must end at the bound
  // side without ever recording an accepted evaluation outside [lower, upper].
  const std::vector<CalibrationParameter> p{{"a", 100e9, 50e9, 200e9}, {"b", 0.5, 0.1, 2.0}};
  CalibrationSettings s;
  s.max_evaluations = 60;
  const CalibrationResult r = calibrate(p, {50e9, 600e6}, [](const std::vector<double>& v) {
    MacroProperties m = power_model(v);
    m.ok = v[1] <= 1.0;
    return m;
  }, s);
  for (const auto& e : r.history) {
    EXPECT_GE(e.values[0], 50e9);
    EXPECT_LE(e.values[0], 200e9);
    EXPECT_GE(e.values[1], 0.1);
    EXPECT_LE(e.values[1], 2.0);
  }
  EXPECT_TRUE(r.best_result.ok);
  EXPECT_LE(r.best[1], 1.0);
  EXPECT_FALSE(r.converged);  // 600 MPa needs lambda > 1, which fails
}

TEST(MeasureCalibration, FirstSimplexStepsInsideTheBounds) {
  // An initial value at its upper bound: the first simplex must not put a vertex onto the bound again
  // (it would repeat the initial point and waste a model run).
  const std::vector<CalibrationParameter> p{{"a", 100e9, 10e9, 1e12}, {"b", 1.0, 0.1, 1.0}};
  CalibrationSettings s;
  s.max_evaluations = 3;
  const CalibrationResult r = calibrate(p, {50e9, 200e6}, power_model, s);
  ASSERT_EQ(r.history.size(), 3u);
  EXPECT_NE(r.history[2].values[1], r.history[0].values[1]);
  EXPECT_NEAR(r.history[2].values[1], std::exp(-s.initial_step), 1e-12);
}

TEST(MeasureCalibration, RejectsInconsistentParameters) {
  EXPECT_THROW(calibrate({}, {50e9, 200e6}, power_model), std::invalid_argument);
  EXPECT_THROW(calibrate({{"a", 1.0, 2.0, 3.0}}, {50e9, 200e6}, power_model), std::invalid_argument);
  EXPECT_THROW(calibrate({{"a", 1.0, 0.5, 2.0}}, {0.0, 200e6}, power_model), std::invalid_argument);
}

}  // namespace
}  // namespace rockdem::measure
