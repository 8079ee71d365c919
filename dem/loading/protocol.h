#pragma once
// Loading protocols: what the top platen does, decided once per control interval from the measured state.
// The bottom platen is fixed; the top platen moves along −z (loading) or +z (unloading) (seed 000: "the
// bottom load panel is fixed, and the top panel is declined as a constant rate"; seed 001: 0.03 m/s).
// One protocol is one file pair named after its scene keyword (loading.protocol): monotonic, cyclic.
#include <memory>
#include <string>

namespace rockdem {

struct LoadingParams;

struct ControlState {
  double time = 0;         // s
  double strain = 0;       // axial strain, compression positive
  double stress = 0;       // Pa, axial stress, compression positive
  double peak_stress = 0;  // Pa, highest stress so far
  double peak_strain = 0;  // strain at that stress
};

enum class PlatenPhase { Load, Unload, Done };

struct PlatenCommand {
  PlatenPhase phase = PlatenPhase::Load;
  double speed = 0;  // m/s, >= 0; the direction follows the phase
  int cycle = 0;     // 0 for the first loading, k for the k-th reload
  std::string reason;  // why a protocol finished (for the summary)
};

class LoadingProtocol {
 public:
  virtual ~LoadingProtocol() = default;
  virtual PlatenCommand update(const ControlState& state) = 0;
  virtual std::string name() const = 0;
};

// The protocol named by params.protocol; the registry (protocol.cpp) is the one place to add one.
std::unique_ptr<LoadingProtocol> make_protocol(const LoadingParams& params);

// The stop criterion shared by the protocols: strain limit, or stress below a fraction of the peak once
// the peak is meaningful (above `min_peak_fraction_of_reference` of the reference, i.e. real loading).
struct StopCriterion {
  double strain_limit = 0.02;
  double post_peak_fraction = 0.8;
  double min_peak = 1e6;  // Pa: below this the specimen is not loaded yet and "post peak" means nothing
  bool reached(const ControlState& s, std::string* reason) const;
  // The share of the run done, for the progress line's ETA (wall time goes with strain at a constant
  // platen speed). Until the peak is passed it is strain / strain limit, an upper bound of the run
  // (upper_bound = true): where the stress will fall is not known. Once a monotonic run is past its peak
  // (stress below 98 % of it), the post-peak stop is extrapolated along the mean softening slope since the
  // peak, (peak - stress) / (strain - peak strain). A cyclic run keeps the bound: it unloads below its peak.
  struct Progress {
    double fraction = 0;
    bool upper_bound = true;
  };
  Progress progress(const ControlState& s, bool monotonic) const;
};

// The stop criterion of the scene's loading (strain limit, post-peak fraction).
StopCriterion stop_criterion(const LoadingParams& params);

}  // namespace rockdem
