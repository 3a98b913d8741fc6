#include "cdra/app/lost_cable.h"

namespace cdra::app {

LostCableDetector::LostCableDetector(const Parameters& p)
    : low_n_(p.faults.low_tension_fraction * p.limits.min_tension_n),
      travel_mm_(p.safety.lost_travel_mm),
      persist_s_(p.safety.lost_persist_s) {}

core::CableMask LostCableDetector::Update(
    const core::CableVector<float>& tension,
    const core::CableVector<float>& following, core::CableMask lost, bool armed,
    float dt) {
  winding_ = 0;
  core::CableMask fresh = 0;
  for (int i = 0; i < tension.size() && i < kMaxCables; ++i) {
    const auto bit = static_cast<core::CableMask>(1u << i);
    // The low-tension fault's own clock (safety_monitor.h); NaN (a dead
    // ADC) is no evidence of a wound-in drum: tension_low names it.
    const bool low = armed && !(lost & bit) && tension(i) < low_n_;
    time_[i] = low ? time_[i] + dt : 0.0f;
    if (!low || !(following(i) < 0.0f)) continue;
    winding_ = static_cast<core::CableMask>(winding_ | bit);
    travel_[i] = -following(i);
    // Within half a step, as the tension fault: the sum of float steps
    // rounds.
    if (time_[i] >= persist_s_ - 0.5f * dt && travel_[i] > travel_mm_) {
      fresh = static_cast<core::CableMask>(fresh | bit);
    }
  }
  return fresh;
}

void DropCables(core::CableMask lost, core::StructureMatrix<float>* A) {
  for (int i = 0; i < A->cols(); ++i) {
    if ((lost >> i) & 1u) A->col(i).setZero();
  }
}

core::ModuleGeometry<float> RemainingGeometry(
    const core::ModuleGeometry<float>& g, core::CableMask lost) {
  core::ModuleGeometry<float> r = g;
  const int keep = g.cables() - core::CountCables(lost);
  r.base.resize(3, keep);
  r.platform.resize(3, keep);
  int k = 0;
  for (int i = 0; i < g.cables(); ++i) {
    if ((lost >> i) & 1u) continue;
    r.base.col(k) = g.base.col(i);
    r.platform.col(k) = g.platform.col(i);
    ++k;
  }
  return r;
}

core::CableVector<float> RemainingValues(const core::CableVector<float>& v,
                                         core::CableMask lost) {
  core::CableVector<float> r(v.size() - core::CountCables(lost));
  int k = 0;
  for (int i = 0; i < v.size(); ++i) {
    if (!((lost >> i) & 1u)) r(k++) = v(i);
  }
  return r;
}

}  // namespace cdra::app
