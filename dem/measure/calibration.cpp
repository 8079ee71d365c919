#include "measure/calibration.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_vector.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace rockdem::measure {

double calibration_misfit(const MacroProperties& m, const CalibrationTargets& t) {
  if (!m.ok || !(m.youngs_modulus > 0) || !(m.ucs > 0) || !std::isfinite(m.youngs_modulus) || !std::isfinite(m.ucs))
    return 1e3;
  const double a = std::log(m.youngs_modulus / t.youngs_modulus);
  const double b = std::log(m.ucs / t.ucs);
  return a * a + b * b;
}

namespace {

struct Context {
  const std::vector<CalibrationParameter>* params;
  const CalibrationTargets* targets;
  const MacroModel* model;
  CalibrationResult* result;
  int max_evaluations;
  double tolerance;
  bool done = false;  // tolerance reached: later calls return the best misfit without running the model
};

std::vector<double> to_values(const gsl_vector* x, const std::vector<CalibrationParameter>& p) {
  std::vector<double> v(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) v[i] = std::clamp(std::exp(gsl_vector_get(x, i)), p[i].lower, p[i].upper);
  return v;
}

bool within(const MacroProperties& m, const CalibrationTargets& t, double tol) {
  return m.ok && std::abs(m.youngs_modulus / t.youngs_modulus - 1.0) <= tol && std::abs(m.ucs / t.ucs - 1.0) <= tol;
}

double objective(const gsl_vector* x, void* data) {
  auto& c = *static_cast<Context*>(data);
  auto& r = *c.result;
  if (c.done || static_cast<int>(r.history.size()) >= c.max_evaluations) return r.best_misfit;
  CalibrationEvaluation e;
  e.values = to_values(x, *c.params);
  const auto t0 = std::chrono::steady_clock::now();
  e.result = (*c.model)(e.values);
  e.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  e.misfit = calibration_misfit(e.result, *c.targets);
  if (r.history.empty() || e.misfit < r.best_misfit) {
    r.best = e.values;
    r.best_result = e.result;
    r.best_misfit = e.misfit;
  }
  r.history.push_back(e);
  if (within(e.result, *c.targets, c.tolerance)) c.done = true;
  return e.misfit;
}

struct MinimizerDeleter {
  void operator()(gsl_multimin_fminimizer* m) const { gsl_multimin_fminimizer_free(m); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};

}  // namespace

CalibrationResult calibrate(const std::vector<CalibrationParameter>& parameters, const CalibrationTargets& targets,
                            const MacroModel& model, const CalibrationSettings& settings) {
  if (parameters.empty()) throw std::invalid_argument("calibrate: no parameters to calibrate");
  if (!(targets.youngs_modulus > 0) || !(targets.ucs > 0))
    throw std::invalid_argument("calibrate: the target E and UCS must be positive");
  for (const auto& p : parameters)
    if (!(p.lower > 0) || !(p.upper >= p.lower) || p.initial < p.lower || p.initial > p.upper)
      throw std::invalid_argument("calibrate: parameter '" + p.key + "' needs 0 < lower <= initial <= upper");
  if (settings.max_evaluations < 1) throw std::invalid_argument("calibrate: max_evaluations must be >= 1");

  CalibrationResult result;
  Context ctx{&parameters, &targets, &model, &result, settings.max_evaluations, settings.tolerance};
  const std::size_t n = parameters.size();
  std::unique_ptr<gsl_vector, VectorDeleter> x(gsl_vector_alloc(n)), step(gsl_vector_alloc(n));
  for (std::size_t i = 0; i < n; ++i) {
    gsl_vector_set(x.get(), i, std::log(parameters[i].initial));
    // Step towards the inside: a vertex beyond a bound would be clamped back onto it and repeat a point.
    const bool down = parameters[i].initial * std::exp(settings.initial_step) > parameters[i].upper;
    gsl_vector_set(step.get(), i, down ? -settings.initial_step : settings.initial_step);
  }
  gsl_multimin_function f{&objective, n, &ctx};
  std::unique_ptr<gsl_multimin_fminimizer, MinimizerDeleter> s(
      gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, n));
  gsl_multimin_fminimizer_set(s.get(), &f, x.get(), step.get());  // evaluates the n + 1 vertices
  result.stop_reason = "max_evaluations";
  while (!ctx.done && static_cast<int>(result.history.size()) < settings.max_evaluations) {
    if (gsl_multimin_fminimizer_iterate(s.get()) != GSL_SUCCESS) break;
    if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s.get()), settings.simplex_tolerance) == GSL_SUCCESS) {
      result.stop_reason = "simplex";
      break;
    }
  }
  if (ctx.done) result.stop_reason = "tolerance";
  result.converged = within(result.best_result, targets, settings.tolerance);
  return result;
}

}  // namespace rockdem::measure
