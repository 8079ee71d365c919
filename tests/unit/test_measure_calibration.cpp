// Calibration (measure/calibration.h) on synthetic macro-models whose solution is known in closed form, so that
// the misfit forms, the target set, the ln- and linear-space parametrisations, Nelder-Mead, the 1-D secant and the
// stopping rules are checked without running the DEM.
#include "measure/calibration.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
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
  EXPECT_EQ(calibration_misfit({50e9, 200e6, false}, t), kFailedMisfit);
  EXPECT_EQ(calibration_misfit({NAN, 200e6, true}, t), kFailedMisfit);
  // A tolerance of 0.02 is on |value/target - 1|: 1.99 % low is met although |ln| = 0.0201 puts the misfit above 1.
  EXPECT_TRUE(calibration_targets_met({50e9 * 0.9801, 200e6, true}, t));
  EXPECT_GT(calibration_misfit({50e9 * 0.9801, 200e6, true}, t), 1.0);
  EXPECT_FALSE(calibration_targets_met({50e9 * 0.9799, 200e6, true}, t));
  EXPECT_FALSE(calibration_targets_met({50e9 * 1.0201, 200e6, true}, t));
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
  EXPECT_NEAR(m.youngs_modulus / 50e9, 1.0, 1e-4);
  EXPECT_NEAR(m.ucs / 200e6, 1.0, 1e-4);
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

// ---------------------------------------------------------------------------------------------- target sets

// The power-law model plus a Poisson ratio and a tensile share that fall and rise with lambda (monotonic, bounded).
MacroProperties four_model(const std::vector<double>& v) {
  MacroProperties m = power_model(v);
  const double s = v[1] / (1.0 + v[1]);
  m.poisson_ratio = 0.1 + 0.3 * s;
  m.tensile_share = 1.0 - 0.4 * s;
  return m;
}

CalibrationTargets one_target(MacroQuantity q, double value, double tolerance = 0.0) {
  return std::vector<CalibrationTarget>{{q, value, tolerance}};
}

// The quantity's own error, in the form the tolerance is written in (relative or absolute).
double error_in_tolerance_form(MacroQuantity q, double value, double target) {
  return macro_quantity_info(q).relative ? value / target - 1.0 : value - target;
}

TEST(MeasureCalibration, EachTargetAloneIsMetByTheSimplexAndOnlyItCounts) {
  // Targets from the model at (60 GPa, 0.8): reachable; start from (100 GPa, 0.5), two parameters, so Nelder-Mead.
  const MacroProperties at = four_model({60e9, 0.8});
  const std::vector<CalibrationParameter> p{{"bonds.modulus", 100e9, 10e9, 1e12}, {"bonds.radius_multiplier", 0.5, 0.05, 5.0}};
  CalibrationSettings s;
  s.max_evaluations = 80;
  s.simplex_tolerance = 1e-9;
  for (const auto& info : macro_quantities()) {
    SCOPED_TRACE(info.name);
    const CalibrationResult r = calibrate(p, one_target(info.quantity, at.get(info.quantity)), four_model, s);
    EXPECT_EQ(r.method, "nelder_mead");
    ASSERT_TRUE(r.converged) << r.stop_reason << " after " << r.history.size();
    EXPECT_EQ(r.stop_reason, "tolerance");
    const double tol = info.relative ? s.tolerance : info.default_tolerance;
    EXPECT_EQ(r.targets.list.at(0).tolerance, tol);
    const double err = error_in_tolerance_form(info.quantity, r.best_result.get(info.quantity), at.get(info.quantity));
    EXPECT_LE(std::abs(err), tol) << "best " << r.best_result.get(info.quantity) << " vs target " << at.get(info.quantity);
    for (const auto& e : r.history) ASSERT_EQ(e.errors.size(), 1u);  // the other three are not in the misfit
    // Every quantity is still recorded in every evaluation.
    EXPECT_TRUE(std::isfinite(r.best_result.youngs_modulus) && std::isfinite(r.best_result.poisson_ratio) &&
                std::isfinite(r.best_result.ucs) && std::isfinite(r.best_result.tensile_share));
  }
}

TEST(MeasureCalibration, EachTargetAloneIsMetByTheSecantOnOneParameter) {
  // lambda alone (E-bar fixed): each of the four depends on it monotonically. Target from lambda* = 0.8.
  const auto model = [](const std::vector<double>& v) { return four_model({100e9, v[0]}); };
  const MacroProperties at = model({0.8});
  for (const auto& info : macro_quantities()) {
    SCOPED_TRACE(info.name);
    const CalibrationResult r = calibrate({{"bonds.radius_multiplier", 0.5, 0.1, 2.0}}, one_target(info.quantity, at.get(info.quantity)),
                                          model);
    EXPECT_EQ(r.method, "secant");
    ASSERT_TRUE(r.converged) << r.stop_reason;
    EXPECT_LE(r.history.size(), 6u);
    const double tol = r.targets.list[0].tolerance;
    EXPECT_LE(std::abs(error_in_tolerance_form(info.quantity, r.best_result.get(info.quantity), at.get(info.quantity))), tol);
  }
}

TEST(MeasureCalibration, PoissonRatioAndShareUseAnAbsoluteError) {
  const CalibrationTargets nu = one_target(MacroQuantity::poisson_ratio, 0.223, 0.01);
  MacroProperties m{50e9, 200e6, true, 0.233, 0.5};
  // (0.233 - 0.223) / 0.01 = 1 exactly in the absolute form; ln(0.233 / 0.223) / 0.01 = 4.39 in the relative one.
  EXPECT_NEAR(calibration_errors(m, nu).at(0), 0.010, 1e-15);
  EXPECT_NEAR(calibration_misfit(m, nu), 1.0, 1e-12);
  m.poisson_ratio = 0.213;
  EXPECT_NEAR(calibration_misfit(m, nu), 1.0, 1e-12);  // symmetric in the difference
  m.poisson_ratio = 0.2325;
  EXPECT_TRUE(calibration_targets_met(m, nu));
  m.poisson_ratio = 0.234;
  EXPECT_FALSE(calibration_targets_met(m, nu));
  // Default tolerances: 0.01 for nu, 0.02 for the share (absolute); settings.tolerance for E and UCS.
  CalibrationSettings s;
  s.tolerance = 0.05;
  const auto r = resolve_targets(std::vector<CalibrationTarget>{{MacroQuantity::poisson_ratio, 0.2, 0.0},
                                                                {MacroQuantity::tensile_share, 0.7, 0.0},
                                                                {MacroQuantity::ucs, 2e8, 0.0},
                                                                {MacroQuantity::youngs_modulus, 5e10, 0.03}},
                                 s);
  EXPECT_EQ(r.list[0].tolerance, 0.01);
  EXPECT_EQ(r.list[1].tolerance, 0.02);
  EXPECT_EQ(r.list[2].tolerance, 0.05);
  EXPECT_EQ(r.list[3].tolerance, 0.03);  // its own
  // A share of 0.1 for a target 0.12 is 0.02 off: just met in absolute terms, 17 % off in relative ones.
  EXPECT_TRUE(calibration_targets_met({50e9, 200e6, true, 0.2, 0.1}, one_target(MacroQuantity::tensile_share, 0.12)));
  // A targeted quantity that the model does not measure (NaN) is a failed evaluation; one that is not targeted is not.
  EXPECT_EQ(calibration_misfit({50e9, 200e6, true}, nu), kFailedMisfit);
  EXPECT_EQ(calibration_misfit({50e9, 200e6, true}, {50e9, 200e6}), 0.0);
}

TEST(MeasureCalibration, PoissonRatioWithAnAbsoluteToleranceIsCalibrated) {
  // nu = 0.1 + 0.3 lambda / (1 + lambda) = 0.223 at lambda = 0.41 / 0.59 = 0.6949; tolerance 0.002 absolute.
  const CalibrationResult r = calibrate({{"bonds.radius_multiplier", 1.5, 0.1, 3.0}}, one_target(MacroQuantity::poisson_ratio, 0.223, 0.002),
                                        [](const std::vector<double>& v) { return four_model({100e9, v[0]}); });
  ASSERT_TRUE(r.converged) << r.stop_reason;
  EXPECT_LE(std::abs(r.best_result.poisson_ratio - 0.223), 0.002);
  EXPECT_GT(std::abs(r.history.front().result.poisson_ratio - 0.223), 0.002);  // not met at the start
  EXPECT_NEAR(r.best[0], 0.123 / (0.3 - 0.123), 0.03);
}

TEST(MeasureCalibration, TheFirstPointThatMeetsEveryTargetIsTheBestEvenWithAHigherMisfit) {
  // Scripted results: run 0 has E 2.2 % off and UCS exact (misfit 1.21, not met); run 1 has both 1.8 % off
  // (misfit 1.59, met). The search stops at run 1, and that is the best point, which has converged.
  int call = 0;
  const auto scripted = [&](const std::vector<double>&) -> MacroProperties {
    return call++ == 0 ? MacroProperties{50e9 * std::exp(0.022), 200e6, true} : MacroProperties{50e9 * 1.018, 200e6 * 1.018, true};
  };
  const CalibrationResult r = calibrate({{"a", 1.0, 0.1, 10.0}, {"b", 1.0, 0.1, 10.0}}, {50e9, 200e6}, scripted);
  ASSERT_EQ(r.history.size(), 2u);
  EXPECT_LT(r.history[0].misfit, r.history[1].misfit);
  EXPECT_EQ(r.best_index, 1u);
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.stop_reason, "tolerance");
}

TEST(MeasureCalibration, ObserverSeesEveryEvaluationAndModelErrorsPropagate) {
  CalibrationSettings s;
  s.max_evaluations = 9;
  s.tolerance = 1e-9;
  std::vector<std::size_t> seen;
  const CalibrationResult r = calibrate({{"a", 100e9, 10e9, 1e12}, {"b", 0.5, 0.05, 5.0}}, {50e9, 200e6}, power_model, s,
                                        [&](std::size_t i, const CalibrationEvaluation& e) {
                                          EXPECT_EQ(e.errors.size(), 2u);
                                          seen.push_back(i);
                                        });
  ASSERT_EQ(seen.size(), r.history.size());
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], i);
  // An exception of the model is not swallowed (by GSL's C code or otherwise), whichever the method.
  const auto throwing = [](const std::vector<double>&) -> MacroProperties { throw std::runtime_error("model"); };
  EXPECT_THROW(calibrate({{"a", 100e9, 10e9, 1e12}, {"b", 0.5, 0.05, 5.0}}, {50e9, 200e6}, throwing), std::runtime_error);
  EXPECT_THROW(calibrate({{"a", 1.0, 0.5, 2.0}}, one_target(MacroQuantity::ucs, 1e8), throwing), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------- linear parameters

TEST(MeasureCalibration, LinearParameterIncludesZeroAndStopsAtItsBound) {
  // share = 1 - 0.4 w, UCS = 150 MPa lambda^1.5; the share target 0.5 needs w = 1.25 beyond the bound 1.
  const auto model = [](const std::vector<double>& v) {
    return MacroProperties{50e9, 150e6 * std::pow(v[1], 1.5), true, 0.25, 1.0 - 0.4 * v[0]};
  };
  const std::vector<CalibrationParameter> p{{"bonds.moment_weight", 0.0, 0.0, 1.0, true}, {"bonds.radius_multiplier", 1.0, 0.1, 3.0}};
  const CalibrationTargets t = std::vector<CalibrationTarget>{{MacroQuantity::tensile_share, 0.5, 0.0}, {MacroQuantity::ucs, 200e6, 0.0}};
  CalibrationSettings s;
  s.max_evaluations = 60;
  const CalibrationResult r = calibrate(p, t, model, s);
  EXPECT_EQ(r.history.front().values[0], 0.0);  // the initial value 0 is a valid point in linear space
  EXPECT_NEAR(r.history[1].values[0], 0.3, 1e-15);  // the first simplex step: 0.3 of the range, linearly
  for (const auto& e : r.history) {
    EXPECT_GE(e.values[0], 0.0);
    EXPECT_LE(e.values[0], 1.0);
  }
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.best[0], 0.95);  // pressed against the bound
  EXPECT_NEAR(r.best_result.tensile_share, 0.6, 0.02);
  EXPECT_NEAR(r.best_result.ucs / 200e6, 1.0, 0.05);
  // In ln space the same range is refused: 0 has no logarithm.
  EXPECT_THROW(calibrate({{"bonds.moment_weight", 0.5, 0.0, 1.0}}, t, model), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------- 1-D secant

// UCS = c lambda^2 (c = 100 MPa): the exact lambda for 217.4 MPa is sqrt(2.174).
MacroProperties quadratic_ucs(const std::vector<double>& v) { return {50e9, 100e6 * v[0] * v[0], true, 0.25, 0.5}; }

TEST(MeasureCalibration, SecantFitsOneParameterToOneTargetInFewRuns) {
  const std::vector<CalibrationParameter> p{{"bonds.radius_multiplier", 1.0, 0.5, 3.0}};
  const CalibrationTargets t = one_target(MacroQuantity::ucs, 217.4e6, 1e-3);
  CalibrationSettings s;
  s.max_evaluations = 60;
  const CalibrationResult r = calibrate(p, t, quadratic_ucs, s);
  EXPECT_EQ(r.method, "secant");
  ASSERT_TRUE(r.converged) << r.stop_reason;
  EXPECT_EQ(r.stop_reason, "tolerance");
  // ln UCS is linear in ln lambda: the initial point, one step, and the exact secant root.
  EXPECT_EQ(r.history.size(), 3u);
  EXPECT_NEAR(r.history[1].values[0], std::exp(0.3), 1e-12);  // the first step is --step in ln units
  EXPECT_NEAR(r.best[0], std::sqrt(2.174), 1e-9);

  // Nelder-Mead on the same problem spends more runs.
  s.method = CalibrationMethod::nelder_mead;
  const CalibrationResult nm = calibrate(p, t, quadratic_ucs, s);
  EXPECT_EQ(nm.method, "nelder_mead");
  EXPECT_LT(r.history.size(), nm.history.size()) << "Nelder-Mead: " << nm.history.size() << " (" << nm.stop_reason << ")";

  // A weight in linear space: share = 1 - 0.4 w, target 0.77 at w = 0.575.
  const auto share = [](const std::vector<double>& v) { return MacroProperties{50e9, 200e6, true, 0.25, 1.0 - 0.4 * v[0]}; };
  const CalibrationResult w = calibrate({{"bonds.moment_weight", 0.2, 0.0, 1.0, true}},
                                        one_target(MacroQuantity::tensile_share, 0.77, 1e-4), share);
  ASSERT_TRUE(w.converged) << w.stop_reason;
  EXPECT_EQ(w.history.size(), 3u);
  EXPECT_NEAR(w.best[0], 0.575, 1e-9);
}

TEST(MeasureCalibration, SecantBracketsANonlinearResponseAndConvergesWithIllinois) {
  // share = exp(-3 w): convex, so plain regula falsi would keep one end for many runs. Target 0.3 at
  // w* = ln(1/0.3)/3 = 0.40132, tolerance 1e-5; the first step (0.2 -> 0.5) already crosses the root.
  const auto model = [](const std::vector<double>& v) { return MacroProperties{50e9, 200e6, true, 0.25, std::exp(-3.0 * v[0])}; };
  CalibrationSettings s;
  s.max_evaluations = 40;
  s.simplex_tolerance = 1e-12;
  const CalibrationResult r = calibrate({{"w", 0.2, 0.0, 1.0, true}}, one_target(MacroQuantity::tensile_share, 0.3, 1e-5), model, s);
  ASSERT_TRUE(r.converged) << r.stop_reason << " after " << r.history.size();
  EXPECT_NEAR(r.best[0], std::log(1.0 / 0.3) / 3.0, 1e-4);
  EXPECT_LE(r.history.size(), 8u);
  // Every later point lies inside the first bracket [0.2, 0.5].
  for (std::size_t i = 2; i < r.history.size(); ++i) {
    EXPECT_GT(r.history[i].values[0], 0.2);
    EXPECT_LT(r.history[i].values[0], 0.5);
  }
}

TEST(MeasureCalibration, SecantSearchesTheOtherWayAndGrowsItsStep) {
  // The first step goes up and makes the error worse: the search turns round and, the response being weak
  // (UCS ~ lambda^0.2), extrapolates with steps that grow up to 4x per run.
  const auto weak = [](const std::vector<double>& v) { return MacroProperties{50e9, 100e6 * std::pow(v[0], 0.2), true, 0.25, 0.5}; };
  const CalibrationResult r = calibrate({{"l", 1.0, 1e-6, 10.0}}, one_target(MacroQuantity::ucs, 50e6), weak);
  ASSERT_TRUE(r.converged) << r.stop_reason;
  EXPECT_GT(r.history[1].values[0], 1.0);   // up first
  EXPECT_LT(r.history[2].values[0], 1.0);   // then down
  EXPECT_NEAR(r.best[0], std::pow(0.5, 5.0), 0.1 * std::pow(0.5, 5.0));
  EXPECT_LE(r.history.size(), 6u);
  // The step from run 0 to run 2 is 4 x 0.3 at most (ln units).
  EXPECT_LE(std::abs(std::log(r.history[2].values[0])), 4.0 * 0.3 + 1e-12);
}

TEST(MeasureCalibration, SecantReportsATargetBeyondTheBoundsAsNotBracketed) {
  // share = 1 - 0.4 w on [0, 1] never reaches 0.5 (w = 1.25).
  const auto share = [](const std::vector<double>& v) { return MacroProperties{50e9, 200e6, true, 0.25, 1.0 - 0.4 * v[0]}; };
  CalibrationSettings s;
  s.max_evaluations = 30;
  const CalibrationResult r = calibrate({{"w", 0.5, 0.0, 1.0, true}}, one_target(MacroQuantity::tensile_share, 0.5), share, s);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.stop_reason, "not_bracketed_within_bounds");
  EXPECT_EQ(r.best[0], 1.0);  // the closest it can get, at the bound
  EXPECT_LE(r.history.size(), 4u);  // it stops at the bound instead of spending the budget
  // The same at an initial value on the bound, with the target beyond it: two runs.
  const CalibrationResult b = calibrate({{"w", 1.0, 0.0, 1.0, true}}, one_target(MacroQuantity::tensile_share, 0.5), share, s);
  EXPECT_EQ(b.stop_reason, "not_bracketed_within_bounds");
  EXPECT_EQ(b.history.size(), 2u);
}

TEST(MeasureCalibration, SecantStopsOnAFailedStartAndKeepsItsBudget) {
  const auto failing = [](const std::vector<double>&) { return MacroProperties{50e9, 200e6, false}; };
  const CalibrationResult f = calibrate({{"l", 1.0, 0.5, 2.0}}, one_target(MacroQuantity::ucs, 100e6), failing);
  EXPECT_EQ(f.stop_reason, "failed_evaluation");
  EXPECT_EQ(f.history.size(), 1u);
  EXPECT_FALSE(f.converged);
  // The run fails above lambda = 1.2 and the target needs 1.47: the search backs off from the failures and
  // never takes a failed run as the best.
  const auto fails_high = [](const std::vector<double>& v) {
    MacroProperties m = quadratic_ucs(v);
    m.ok = v[0] <= 1.2;
    return m;
  };
  CalibrationSettings s;
  s.max_evaluations = 12;
  const CalibrationResult h = calibrate({{"l", 1.0, 0.5, 3.0}}, one_target(MacroQuantity::ucs, 217.4e6), fails_high, s);
  EXPECT_FALSE(h.converged);
  EXPECT_TRUE(h.best_result.ok);
  EXPECT_LE(h.best[0], 1.2);
  EXPECT_GT(h.best[0], 1.1);  // it approached the failure limit from below
  EXPECT_LE(h.history.size(), 12u);
  // And the budget is a hard limit.
  s.max_evaluations = 2;
  EXPECT_EQ(calibrate({{"l", 1.0, 0.5, 3.0}}, one_target(MacroQuantity::ucs, 217.4e6), quadratic_ucs, s).history.size(), 2u);
}

TEST(MeasureCalibration, SecantIsRefusedForMoreThanOneParameterOrTarget) {
  CalibrationSettings s;
  s.method = CalibrationMethod::secant;
  EXPECT_THROW(calibrate({{"a", 1.0, 0.5, 2.0}, {"b", 1.0, 0.5, 2.0}}, one_target(MacroQuantity::ucs, 1e8), quadratic_ucs, s),
               std::invalid_argument);
  EXPECT_THROW(calibrate({{"a", 1.0, 0.5, 2.0}}, {50e9, 200e6}, quadratic_ucs, s), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------- parsing

TEST(MeasureCalibration, ParsesTargets) {
  const CalibrationTarget nu = parse_target("nu=0.223:0.01");
  EXPECT_EQ(nu.quantity, MacroQuantity::poisson_ratio);
  EXPECT_EQ(nu.value, 0.223);
  EXPECT_EQ(nu.tolerance, 0.01);
  const CalibrationTarget e = parse_target("E=49.4e9");
  EXPECT_EQ(e.quantity, MacroQuantity::youngs_modulus);
  EXPECT_EQ(e.value, 49.4e9);
  EXPECT_EQ(e.tolerance, 0.0);  // the default
  EXPECT_EQ(parse_target("ucs=217.4e6").quantity, MacroQuantity::ucs);  // names in any case
  EXPECT_EQ(parse_target("e=1e9:0.05").tolerance, 0.05);
  EXPECT_EQ(parse_target("Tensile_Share=0.77").quantity, MacroQuantity::tensile_share);
  EXPECT_EQ(parse_target("NU=-0.2").value, -0.2);  // auxetic values are admissible
  for (const char* bad : {"foo=1", "E", "=1", "E=", "E=abc", "E=1e9x", "E=-1", "E=0", "ucs=-2e8", "nu=0.5", "nu=-1",
                          "nu=0.7", "tensile_share=0", "tensile_share=1", "tensile_share=1.2", "E=1e9:0", "E=1e9:-0.1",
                          "E=1e9:x", "E=1e9:0.02:3", "E=nan", "E=inf"})
    EXPECT_THROW((void)parse_target(bad), std::invalid_argument) << bad;
  // The message names what was given and what is available.
  try {
    (void)parse_target("youngs=1e9");
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& x) {
    const std::string m = x.what();
    EXPECT_NE(m.find("youngs"), std::string::npos) << m;
    EXPECT_NE(m.find("tensile_share"), std::string::npos) << m;
  }
  // Sets: non-empty, no duplicates.
  EXPECT_THROW(validate_targets({}), std::invalid_argument);
  EXPECT_THROW(validate_targets(std::vector<CalibrationTarget>{parse_target("E=1e9"), parse_target("ucs=1e8"), parse_target("e=2e9")}),
               std::invalid_argument);
  EXPECT_NO_THROW(validate_targets(std::vector<CalibrationTarget>{parse_target("E=1e9"), parse_target("nu=0.2")}));
  EXPECT_THROW(calibrate({{"a", 1.0, 0.5, 2.0}}, std::vector<CalibrationTarget>{{MacroQuantity::poisson_ratio, 0.6, 0.0}}, power_model),
               std::invalid_argument);
}

TEST(MeasureCalibration, ParsesParameters) {
  const CalibrationParameter w = parse_parameter("bonds.moment_weight=0.5:0:1:linear");
  EXPECT_EQ(w.key, "bonds.moment_weight");
  EXPECT_EQ(w.initial, 0.5);
  EXPECT_EQ(w.lower, 0.0);
  EXPECT_EQ(w.upper, 1.0);
  EXPECT_TRUE(w.linear);
  const CalibrationParameter m = parse_parameter("bonds.modulus=40e9:3e9:300e9");
  EXPECT_FALSE(m.linear);
  EXPECT_EQ(m.lower, 3e9);
  const CalibrationParameter d = parse_parameter("bonds.radius_multiplier=1.5");  // a decade either side
  EXPECT_DOUBLE_EQ(d.lower, 0.15);
  EXPECT_DOUBLE_EQ(d.upper, 15.0);
  EXPECT_FALSE(parse_parameter("k=1:0.5:2:ln").linear);
  EXPECT_EQ(parse_parameter("k=-0.5:-1:1:linear").initial, -0.5);  // linear space allows signs
  for (const char* bad : {"k", "=1", "k=", "k=x", "k=1:2", "k=1:0.5:2:3", "k=0.5:0:1", "k=0:0:1", "k=-1", "k=0.5:linear",
                          "k=2:0:1:linear", "k=1:2:0.5", "k=1:0.5:2:cubic"})
    EXPECT_THROW((void)parse_parameter(bad), std::invalid_argument) << bad;
}

// ---------------------------------------------------------------------------------------------- record

TEST(MeasureCalibration, RecordHasTargetsParametersAndAllFourQuantitiesOfEveryEvaluation) {
  // One ln-space and one linear parameter, targets UCS and nu; the model measures no tensile share (NaN -> null).
  const auto model = [](const std::vector<double>& v) {
    return MacroProperties{40e9, 100e6 * v[0] * v[0], true, 0.1 + 0.3 * v[1]};
  };
  const std::vector<CalibrationParameter> p{{"bonds.radius_multiplier", 1.0, 0.5, 3.0}, {"bonds.moment_weight", 0.2, 0.0, 1.0, true}};
  CalibrationSettings s;
  s.max_evaluations = 40;
  const CalibrationResult r = calibrate(p, std::vector<CalibrationTarget>{parse_target("UCS=217.4e6"), parse_target("nu=0.223")}, model, s);
  const nlohmann::json j = calibration_record(p, s, r);
  ASSERT_EQ(j["targets"].size(), 2u);
  EXPECT_EQ(j["targets"][0]["name"], "UCS");
  EXPECT_EQ(j["targets"][0]["key"], "ucs_Pa");
  EXPECT_EQ(j["targets"][0]["form"], "relative");
  EXPECT_EQ(j["targets"][0]["tolerance"], 0.02);
  EXPECT_EQ(j["targets"][1]["form"], "absolute");
  EXPECT_EQ(j["targets"][1]["tolerance"], 0.01);
  EXPECT_EQ(j["parameters"][0]["space"], "ln");
  EXPECT_EQ(j["parameters"][1]["space"], "linear");
  EXPECT_EQ(j["method"], "nelder_mead");
  ASSERT_EQ(j["evaluations"].size(), r.history.size());
  for (const auto& e : j["evaluations"]) {
    for (const char* key : {"youngs_modulus_Pa", "poisson_ratio", "ucs_Pa", "tensile_fraction"}) EXPECT_TRUE(e.contains(key)) << key;
    EXPECT_EQ(e["youngs_modulus_Pa"], 40e9);      // recorded although not a target
    EXPECT_TRUE(e["tensile_fraction"].is_null());  // not measured
    EXPECT_TRUE(e["errors"].contains("UCS") && e["errors"].contains("nu") && !e["errors"].contains("E"));
  }
  EXPECT_EQ(j["converged"], r.converged);
  EXPECT_TRUE(r.converged) << r.stop_reason;
  EXPECT_EQ(j["stop_reason"], "tolerance");
  EXPECT_EQ(j["best"]["index"], r.best_index);
  EXPECT_EQ(j["best"]["ucs_Pa"], r.best_result.ucs);
  const std::vector<std::string> o = calibration_overrides(p, r.best);
  EXPECT_EQ(j["best"]["overrides"], o);
  EXPECT_EQ(j["best"]["set"], "--set " + o[0] + " --set " + o[1]);
  EXPECT_EQ(calibration_overrides(p, {1.23456789, 0.0}), (std::vector<std::string>{"bonds.radius_multiplier=1.23457", "bonds.moment_weight=0"}));
}

}  // namespace
}  // namespace rockdem::measure
