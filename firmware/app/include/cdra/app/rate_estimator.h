// Cable spooling rates from encoder lengths: the finite difference of
// successive samples through a first-order low-pass, since one count
// (0.004 mm) per 1 ms step is already 4 mm/s of quantisation. Its cut-off
// is 0x2081 sub 2 (module_controller.h).
#ifndef CDRA_APP_RATE_ESTIMATOR_H_
#define CDRA_APP_RATE_ESTIMATOR_H_

#include "cdra/app/low_pass.h"
#include "cdra/core/types.h"

namespace cdra::app {

class RateEstimator {
 public:
  RateEstimator() = default;
  explicit RateEstimator(float cutoff_hz) : filter_(cutoff_hz) {}

  // Starts from `length` at rest.
  void Reset(const core::CableVector<float>& length);

  // One sample, dt seconds after the previous one (dt > 0).
  void Update(const core::CableVector<float>& length, float dt);

  const core::CableVector<float>& rate() const { return filter_.output(); }

 private:
  CableLowPass filter_;
  core::CableVector<float> last_;
};

}  // namespace cdra::app

#endif  // CDRA_APP_RATE_ESTIMATOR_H_
