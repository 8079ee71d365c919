#include "loading/cyclic.h"

#include <stdexcept>
#include <utility>

namespace rockdem {

CyclicProtocol::CyclicProtocol(std::vector<double> targets_Pa, double holding_Pa, Speeds speeds, bool to_failure,
                               const StopCriterion& stop)
    : targets_(std::move(targets_Pa)), holding_(holding_Pa), speeds_(speeds), to_failure_(to_failure), stop_(stop) {
  if (targets_.empty()) throw std::invalid_argument("cyclic protocol: no stress targets");
  for (std::size_t i = 0; i < targets_.size(); ++i)
    if (targets_[i] <= holding_ || (i > 0 && targets_[i] <= targets_[i - 1]))
      throw std::invalid_argument("cyclic protocol: targets must increase and exceed the holding stress");
}

PlatenCommand CyclicProtocol::update(const ControlState& s) {
  PlatenCommand c;
  c.cycle = static_cast<int>(target_);
  if (final_loading_) {
    c.speed = speeds_.reload;
    if (stop_.reached(s, &c.reason)) c.phase = PlatenPhase::Done;
    return c;
  }
  if (!unloading_ && s.stress >= targets_[target_]) unloading_ = true;
  if (unloading_ && s.stress <= holding_) {
    unloading_ = false;
    ++target_;
    c.cycle = static_cast<int>(target_);
    if (target_ == targets_.size()) {
      if (!to_failure_) {
        c.phase = PlatenPhase::Done;
        c.reason = "last cycle unloaded";
        return c;
      }
      final_loading_ = true;
    }
  }
  if (unloading_) {
    c.phase = PlatenPhase::Unload;
    c.speed = speeds_.unload;
  } else {
    c.phase = PlatenPhase::Load;
    c.speed = target_ == 0 ? speeds_.load : speeds_.reload;
  }
  // A specimen that fails before reaching a target ends the test like a monotonic one.
  if (stop_.reached(s, &c.reason)) c.phase = PlatenPhase::Done;
  return c;
}

}  // namespace rockdem
