#include "cdra/app/take_up.h"

#include <cmath>

namespace cdra::app {

bool TakeUp::Step(const core::CableVector<float>& tension,
                  const core::CableVector<float>& rate, float min_tension,
                  float dt) {
  if (!active_) return false;
  bool taut = true;
  for (int i = 0; i < tension.size(); ++i) {
    // NaN (a dead ADC) is never taut.
    taut = taut && tension(i) >= params_.taut_fraction * min_tension &&
           std::fabs(rate(i)) <= params_.rest_mm_s;
  }
  taut_s_ = taut ? taut_s_ + dt : 0.0f;
  // Within half a step: the sum of float steps rounds.
  if (taut_s_ < params_.hold_s - 0.5f * dt) return false;
  active_ = false;
  return true;
}

}  // namespace cdra::app
