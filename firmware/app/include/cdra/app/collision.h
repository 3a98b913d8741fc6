// A collision: an external moment on the platform that no model expects
// (docs/safety.md).
//
// At rest the platform is in equilibrium, A t = D (4.1, §4.3): the cables'
// moment about the joint centre balances the loads. D_expected is the
// moment the module expects its cables to exert: the known moment
// (gravity, payload; ModuleController::known_moment) under the all-position
// law, the law's D (ModuleController::wrench, the known moment plus the
// position cables' estimate) under the hybrid law. From the measured
// tensions at the measured pose (A at the FK's pose, the lost cables'
// columns dropped), the unexpected external moment is
//   M_ext = D_expected - A(pose) t_measured      (N mm, base axes)
// the moment some unmodelled load applies to the platform, the sign of an
// applied moment. Above the threshold (0x20A1 sub 1) for the persistence
// (sub 3) while the module is driven past the take-up, it is a collision.
// In motion A t also carries the platform's inertia and the loops' damping
// (I omega_dot is not in D): the threshold's default sits above what the
// default moves produce (docs/safety.md gives the measured spread).
#ifndef CDRA_APP_COLLISION_H_
#define CDRA_APP_COLLISION_H_

#include "cdra/app/parameters.h"
#include "cdra/core/null_space.h"
#include "cdra/core/types.h"

namespace cdra::app {

class CollisionMonitor {
 public:
  CollisionMonitor() = default;
  explicit CollisionMonitor(const Parameters& p);

  // One step of dt seconds. `A` is the structure matrix at the measured
  // pose (lost columns dropped), `tension` the measured tensions (N),
  // `expected` D_expected (N mm); `armed` while the drives are on past the
  // take-up. Returns true on the step the collision is detected (once per
  // excursion above the threshold).
  bool Update(const core::StructureMatrix<float>& A,
              const core::CableVector<float>& tension,
              const core::WrenchVector<float>& expected, bool armed, float dt);
  // The last estimate M_ext (N mm; zeros while not armed) and its norm.
  const core::WrenchVector<float>& estimate() const { return estimate_; }
  float magnitude() const { return magnitude_; }
  bool colliding() const { return reported_; }

 private:
  float threshold_ = 0.0f;
  float persist_s_ = 0.0f;
  core::WrenchVector<float> estimate_;
  float magnitude_ = 0.0f;
  float time_ = 0.0f;
  bool reported_ = false;
};

}  // namespace cdra::app

#endif  // CDRA_APP_COLLISION_H_
