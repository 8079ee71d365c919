#include "specimen/sample_statistics.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_math.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_sf_gamma.h>

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace rockdem {

KsResult ks_test(std::vector<double> samples, const std::function<double(double)>& cdf) {
  if (samples.empty()) throw std::invalid_argument("ks_test: no samples");
  std::sort(samples.begin(), samples.end());
  const double n = static_cast<double>(samples.size());
  double d = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double f = cdf(samples[i]);
    const double above = static_cast<double>(i + 1) / n - f;  // i/n - F(x_(i)) with 1-based i
    const double below = f - static_cast<double>(i) / n;      // F(x_(i)) - (i-1)/n
    d = std::max({d, above, below});
  }
  return {d, ks_p_value(d, samples.size()), samples.size()};
}

double ks_p_value(double d, std::size_t n) {
  const double sn = std::sqrt(static_cast<double>(n));
  const double lambda = (sn + 0.12 + 0.11 / sn) * d;
  // The alternating series converges fast for lambda >~ 0.3; below that p is 1 to double precision
  // (Q_KS(0.3) = 1 - 1e-9), where the series would need many terms.
  if (lambda < 0.3) return 1.0;
  double sum = 0.0;
  double sign = 1.0;
  for (int k = 1; k <= 100; ++k) {
    const double term = sign * 2.0 * std::exp(-2.0 * k * k * lambda * lambda);
    sum += term;
    if (std::abs(term) <= 1e-16 * std::abs(sum)) break;
    sign = -sign;
  }
  return std::clamp(sum, 0.0, 1.0);
}

ChiSquareResult chi_square_equiprobable(const std::vector<double>& samples,
                                        const std::function<double(double)>& cdf, int bins) {
  if (bins < 2) throw std::invalid_argument("chi_square_equiprobable: need at least 2 bins");
  if (samples.empty()) throw std::invalid_argument("chi_square_equiprobable: no samples");
  std::vector<double> count(static_cast<std::size_t>(bins), 0.0);
  for (double x : samples) {
    const double f = cdf(x);
    const int k = std::clamp(static_cast<int>(std::floor(f * bins)), 0, bins - 1);
    count[static_cast<std::size_t>(k)] += 1.0;
  }
  const double expected = static_cast<double>(samples.size()) / bins;
  double chi2 = 0.0;
  for (double c : count) chi2 += (c - expected) * (c - expected) / expected;
  const int dof = bins - 1;
  return {chi2, dof, gsl_cdf_chisq_Q(chi2, dof)};
}

Moments truncated_normal_moments(double mu, double sigma, double lower, double upper) {
  if (!(sigma > 0.0) || !(lower < upper)) throw std::invalid_argument("truncated_normal_moments: need sigma > 0, lower < upper");
  const double alpha = (lower - mu) / sigma;
  const double beta = (upper - mu) / sigma;
  // phi(+-inf) = 0 and x phi(x) -> 0 at +-inf.
  const double phi_a = std::isinf(alpha) ? 0.0 : gsl_ran_ugaussian_pdf(alpha);
  const double phi_b = std::isinf(beta) ? 0.0 : gsl_ran_ugaussian_pdf(beta);
  const double aphi_a = std::isinf(alpha) ? 0.0 : alpha * phi_a;
  const double bphi_b = std::isinf(beta) ? 0.0 : beta * phi_b;
  // Z from the tail on the side where it is more accurate.
  const double z = (alpha > 0.0) ? gsl_cdf_ugaussian_Q(alpha) - gsl_cdf_ugaussian_Q(beta)
                                 : gsl_cdf_ugaussian_P(beta) - gsl_cdf_ugaussian_P(alpha);
  const double r = (phi_a - phi_b) / z;
  return {mu + sigma * r, sigma * sigma * (1.0 + (aphi_a - bphi_b) / z - r * r)};
}

Moments truncated_weibull_moments(double scale, double shape, double lower, double upper) {
  if (!(scale > 0.0) || !(shape > 0.0) || lower < 0.0 || !(lower < upper))
    throw std::invalid_argument("truncated_weibull_moments: need scale, shape > 0 and 0 <= lower < upper");
  const double tl = std::pow(lower / scale, shape);
  const double tu = std::isinf(upper) ? std::numeric_limits<double>::infinity() : std::pow(upper / scale, shape);
  auto p_inc = [](double s, double t) { return std::isinf(t) ? 1.0 : gsl_sf_gamma_inc_P(s, t); };
  // Mass of the window: F(U) - F(L) = exp(-tl) - exp(-tu).
  const double z = std::exp(-tl) - (std::isinf(tu) ? 0.0 : std::exp(-tu));
  // Raw moments in units of the scale (x / scale), to keep the subtraction for the variance well scaled.
  const double s1 = 1.0 + 1.0 / shape;
  const double s2 = 1.0 + 2.0 / shape;
  const double m1 = gsl_sf_gamma(s1) * (p_inc(s1, tu) - p_inc(s1, tl)) / z;
  const double m2 = gsl_sf_gamma(s2) * (p_inc(s2, tu) - p_inc(s2, tl)) / z;
  return {scale * m1, scale * scale * (m2 - m1 * m1)};
}

namespace {

struct Integrand {
  const std::function<double(double)>* f;
  int power;
  double shift;
};

double integrand(double x, void* params) {
  const auto* p = static_cast<const Integrand*>(params);
  const double w = (*p->f)(x);
  const double y = x - p->shift;
  return p->power == 0 ? w : (p->power == 1 ? w * y : w * y * y);
}

double integrate(const std::function<double(double)>& f, int power, double shift, double lower, double upper) {
  constexpr std::size_t kLimit = 1000;
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
      gsl_integration_workspace_alloc(kLimit), gsl_integration_workspace_free);
  Integrand params{&f, power, shift};
  gsl_function fn{&integrand, &params};
  double result = 0.0;
  double error = 0.0;
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  const int status = gsl_integration_qags(&fn, lower, upper, 0.0, 1e-12, kLimit, ws.get(), &result, &error);
  gsl_set_error_handler(old);
  if (status != 0 && status != GSL_EROUND)
    throw std::runtime_error(fmt::format("moments_by_quadrature: GSL integration failed ({})", status));
  return result;
}

}  // namespace

Moments moments_by_quadrature(const std::function<double(double)>& pdf, double lower, double upper) {
  if (!std::isfinite(lower) || !std::isfinite(upper) || !(lower < upper))
    throw std::invalid_argument("moments_by_quadrature: need finite bounds lower < upper");
  const double mass = integrate(pdf, 0, 0.0, lower, upper);
  const double mean = integrate(pdf, 1, 0.0, lower, upper) / mass;
  // Central second moment directly (no E[X^2] - E[X]^2 cancellation).
  const double var = integrate(pdf, 2, mean, lower, upper) / mass;
  return {mean, var};
}

Moments sample_moments(const std::vector<double>& samples) {
  if (samples.size() < 2) throw std::invalid_argument("sample_moments: need at least 2 samples");
  // Two passes: mean first, then the sum of squared deviations.
  double sum = 0.0;
  for (double x : samples) sum += x;
  const double n = static_cast<double>(samples.size());
  const double mean = sum / n;
  double ss = 0.0;
  for (double x : samples) ss += (x - mean) * (x - mean);
  return {mean, ss / (n - 1.0)};
}

double weibull_plot_slope(std::vector<double> samples) {
  if (samples.size() < 3) throw std::invalid_argument("weibull_plot_slope: need at least 3 samples");
  std::sort(samples.begin(), samples.end());
  if (!(samples.front() > 0.0)) throw std::invalid_argument("weibull_plot_slope: samples must be positive");
  const double n = static_cast<double>(samples.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const double f = (static_cast<double>(i + 1) - 0.3) / (n + 0.4);
    const double x = std::log(samples[i]);
    const double y = std::log(-std::log1p(-f));
    sx += x; sy += y; sxx += x * x; sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace rockdem
