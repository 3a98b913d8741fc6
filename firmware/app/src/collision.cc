#include "cdra/app/collision.h"

namespace cdra::app {

CollisionMonitor::CollisionMonitor(const Parameters& p)
    : threshold_(p.safety.collision_threshold_nmm),
      persist_s_(p.safety.collision_persist_s),
      estimate_(core::WrenchVector<float>::Zero(p.dof())) {}

bool CollisionMonitor::Update(const core::StructureMatrix<float>& A,
                              const core::CableVector<float>& tension,
                              const core::WrenchVector<float>& expected,
                              bool armed, float dt) {
  if (!armed || A.cols() != tension.size() || A.rows() != expected.size()) {
    estimate_.setZero();
    magnitude_ = 0.0f;
    time_ = 0.0f;
    reported_ = false;
    return false;
  }
  estimate_ = expected - A * tension;
  magnitude_ = estimate_.norm();
  // NaN (a dead sensor) is no collision: the tension faults name it.
  const bool above = magnitude_ > threshold_;
  time_ = above ? time_ + dt : 0.0f;
  if (!above) {
    reported_ = false;
    return false;
  }
  // Within half a step: the sum of float steps rounds.
  if (reported_ || time_ < persist_s_ - 0.5f * dt) return false;
  reported_ = true;
  return true;
}

}  // namespace cdra::app
