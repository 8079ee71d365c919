#pragma once
// Progress of a run: on a terminal one line rewritten in place (strain, stress, AE count, ETA); when the
// output is not a terminal (a log file, CI), plain lines at most every `interval_s` seconds of wall time.
// Wall time is used for display only and never feeds back into the simulation.
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace rockdem {

struct ProgressState {
  std::int64_t step = 0;
  double time = 0.0;        // s, simulated
  double strain = 0.0;      // -
  double stress = 0.0;      // Pa
  std::int64_t ae_count = 0;
  double fraction = 0.0;    // of the run done, in [0, 1] (e.g. strain / strain limit): gives the ETA
  bool upper_bound = false; // the fraction is a lower bound (of a run that may stop early): "ETA <= ..."
};

// The genesis of a random dense specimen (specimen/random_dense_packing.h, GenesisProgress): its stage,
// porosity, unbalanced-force ratio and mean wall stress; the ETA takes steps / expected steps of the
// genesis cost model, and the step bound (3 x expected) gives the most it can take.
struct GenesisProgressState {
  std::string stage;
  std::int64_t step = 0;
  double expected_steps = 0.0;
  std::int64_t step_bound = 0;
  double porosity = 0.0;          // -, box porosity at the current radii
  double unbalanced_ratio = 0.0;  // -
  double wall_stress = 0.0;       // Pa
};

class ProgressReporter {
 public:
  enum class Style { Auto, Terminal, Plain };
  // interval_s: between plain lines; terminal_interval_s: between rewrites of the terminal line.
  ProgressReporter(std::FILE* out, double interval_s, Style style = Style::Auto, double terminal_interval_s = 0.1);
  // Reports if due (the first call always reports).
  void update(const ProgressState& s);
  // The final report, always printed, ending the terminal line.
  void finish(const ProgressState& s);
  // The same for the genesis.
  void update(const GenesisProgressState& s);
  void finish(const GenesisProgressState& s);
  bool terminal() const { return terminal_; }
  // The text of one report, without line control characters.
  static std::string line(const ProgressState& s, double elapsed_s);
  static std::string line(const GenesisProgressState& s, double elapsed_s);

 private:
  template <class State>
  void print(const State& s, bool final);
  bool due() const;
  std::FILE* out_;
  double interval_s_;
  double terminal_interval_s_;
  bool terminal_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace rockdem
