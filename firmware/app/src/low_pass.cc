#include "cdra/app/low_pass.h"

#include <cmath>

#include "cdra/core/scalar.h"

namespace cdra::app {

void CableLowPass::Reset(const core::CableVector<float>& y) {
  y_ = y;
  primed_ = true;
}

const core::CableVector<float>& CableLowPass::Update(
    const core::CableVector<float>& x, float dt) {
  if (!primed_ || x.size() != y_.size() || !(cutoff_hz_ > 0.0f)) {
    Reset(x);
    return y_;
  }
  const float a = 1.0f - std::exp(-2.0f * core::Pi<float>() * cutoff_hz_ * dt);
  for (int i = 0; i < x.size(); ++i) {
    if (std::isfinite(x(i)) && std::isfinite(y_(i))) {
      y_(i) += a * (x(i) - y_(i));
    } else {
      y_(i) = x(i);  // NaN through; restarts from the next finite sample
    }
  }
  return y_;
}

}  // namespace cdra::app
