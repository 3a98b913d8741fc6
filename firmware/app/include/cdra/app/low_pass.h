// A first-order low-pass per cable, y' = 2 pi fc (x - y), discretised
// exactly for the step actually taken (stable for any dt, so a late control
// step does not upset it). Used on the encoder-derived rates
// (rate_estimator.h) and on the tension sensors' signal (0x2081,
// module_controller.h): the strain-gauge bridge's analog output (§5.3.2,
// Fig. 5.20-5.21) is linear in the load but its signal processing is left
// to future work there, so the filter is the firmware's.
//
// A cut-off of 0 passes the signal through unfiltered. The first sample
// after Reset is taken as the state (no ramp up from zero), and a
// non-finite sample (a dead ADC) passes through as it is, so that the
// checks downstream see it, and the filter starts again from the next
// finite one instead of staying NaN.
#ifndef CDRA_APP_LOW_PASS_H_
#define CDRA_APP_LOW_PASS_H_

#include "cdra/core/types.h"

namespace cdra::app {

class CableLowPass {
 public:
  CableLowPass() = default;
  explicit CableLowPass(float cutoff_hz) : cutoff_hz_(cutoff_hz) {}

  float cutoff_hz() const { return cutoff_hz_; }

  // Forgets the state: the next sample starts the filter.
  void Reset() { primed_ = false; }
  // Starts from `y`.
  void Reset(const core::CableVector<float>& y);

  // One sample, dt seconds (> 0) after the previous one; returns the output.
  const core::CableVector<float>& Update(const core::CableVector<float>& x,
                                         float dt);

  const core::CableVector<float>& output() const { return y_; }

 private:
  float cutoff_hz_ = 0.0f;
  bool primed_ = false;
  core::CableVector<float> y_;
};

}  // namespace cdra::app

#endif  // CDRA_APP_LOW_PASS_H_
