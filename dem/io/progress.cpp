#include "io/progress.h"

#include <fmt/core.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace rockdem {

namespace {

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto t = static_cast<long long>(std::llround(s));
  if (t >= 3600) return fmt::format("{}h{:02d}m", t / 3600, (t % 3600) / 60);
  if (t >= 60) return fmt::format("{}m{:02d}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

}  // namespace

ProgressReporter::ProgressReporter(std::FILE* out, double interval_s, Style style, double terminal_interval_s)
    : out_(out),
      interval_s_(interval_s),
      terminal_interval_s_(terminal_interval_s),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {
  terminal_ = style == Style::Terminal || (style == Style::Auto && ::isatty(::fileno(out)) == 1);
}

std::string ProgressReporter::line(const ProgressState& s, double elapsed_s) {
  const double f = std::min(std::max(s.fraction, 0.0), 1.0);
  const double eta = f > 0 ? elapsed_s * (1.0 - f) / f : std::nan("");
  return fmt::format("step {:>9}  t {:.4e} s  strain {:.3e}  stress {:8.2f} MPa  AE {:>7}  {:5.1f} %  elapsed {}  ETA {}{}",
                     s.step, s.time, s.strain, s.stress / 1e6, s.ae_count, 100.0 * f, duration(elapsed_s),
                     s.upper_bound ? "<= " : "", duration(eta));
}

std::string ProgressReporter::line(const GenesisProgressState& s, double elapsed_s) {
  // Fraction of the cost model's steps (an estimate: the genesis may need fewer or more, up to the bound).
  const double f = s.expected_steps > 0 ? std::min(static_cast<double>(s.step) / s.expected_steps, 0.99) : 0.0;
  const double eta = f > 0 ? elapsed_s * (1.0 - f) / f : std::nan("");
  const double rate = s.step > 0 ? elapsed_s / static_cast<double>(s.step) : std::nan("");
  const double worst = rate * static_cast<double>(std::max<std::int64_t>(0, s.step_bound - s.step));
  return fmt::format("genesis: {}  step {:>7}  porosity {:.4f}  unbalanced {:.3g}  wall stress {:.3f} MPa  elapsed {}  "
                     "ETA ~{} (<= {} at the step bound {})",
                     s.stage, s.step, s.porosity, s.unbalanced_ratio, s.wall_stress / 1e6, duration(elapsed_s),
                     duration(eta), duration(worst), s.step_bound);
}

template <class State>
void ProgressReporter::print(const State& s, bool final) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  last_ = now;
  printed_ = true;
  if (terminal_) {
    // \r returns to the line start, ESC[K clears the rest of the previous line.
    fmt::print(out_, "\r{}\x1b[K{}", line(s, elapsed), final ? "\n" : "");
  } else {
    fmt::print(out_, "{}\n", line(s, elapsed));
  }
  std::fflush(out_);
}

bool ProgressReporter::due() const {
  const double since = std::chrono::duration<double>(std::chrono::steady_clock::now() - last_).count();
  return !printed_ || since >= (terminal_ ? terminal_interval_s_ : interval_s_);
}

void ProgressReporter::update(const ProgressState& s) {
  if (due()) print(s, false);
}

void ProgressReporter::finish(const ProgressState& s) { print(s, true); }

void ProgressReporter::update(const GenesisProgressState& s) {
  if (due()) print(s, false);
}

void ProgressReporter::finish(const GenesisProgressState& s) { print(s, true); }

}  // namespace rockdem
