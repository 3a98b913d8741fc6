#include "cdra/app/rate_estimator.h"

namespace cdra::app {

void RateEstimator::Reset(const core::CableVector<float>& length) {
  last_ = length;
  filter_.Reset(core::CableVector<float>::Zero(length.size()));
}

void RateEstimator::Update(const core::CableVector<float>& length, float dt) {
  if (length.size() != last_.size()) {
    Reset(length);
    return;
  }
  filter_.Update((length - last_) / dt, dt);
  last_ = length;
}

}  // namespace cdra::app
