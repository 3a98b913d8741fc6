// A lost cable (cut, or off its drum) and the module without it (thesis
// §2.3: "the presence of redundant cables ensure the arm is still able to
// function in the event of cable failure"; docs/safety.md).
//
// Detection. Every loop commands at least T_min on every cable, so a cable
// whose drum turns against no load is wound in: its measured length (from
// the encoder) falls below its reference. An intact cable cannot stay so
// and slack: a cable shorter than its path is stretched, and a stretch of
// a millimetre is hundreds of newtons (k'/l, 4.11); a slack intact cable
// being wound in is taut again within a few milliseconds. So a cable is
// lost when, in position control past the take-up, its tension has stayed
// below the low-tension threshold (0x2082 sub 1 of T_min) for at least the
// lost-cable persistence (0x20A0 sub 2) and it is shorter than its
// reference by more than the wind-in travel (0x20A0 sub 1). Both short
// (10 ms, 1 mm by default): the remaining cables were balanced against the
// lost one's pull, and until the optimum is made without it the platform
// swings (a light wrist by 0.03 rad in 10 ms). A slack cable not wound in
// past its reference within the tension persistence (0x2082 sub 3: a dead
// sensor, a cable paid out) stays the tension_low fault it always was.
// Meanwhile a cable low and shorter than its reference is `winding`: its
// length error is the loss's signature, not a following error.
//
// Without it. A cable's column of A dropped (zeroed) is the module without
// that cable: the minimum-norm optimum over A with a zero column gives the
// lost cable the lower level and the others exactly the optimum over the
// remaining columns (the problem separates), the null projector of that A
// maps the lost cable's error onto itself and the rest as the remaining
// cables' projector does, and tension closure (§4.3.3, precheck 1) ignores
// a zero column. So the controller keeps its m-cable vectors and drops the
// lost columns wherever it forms A.
//
// Holding without it. Tension closure (§4.3.3) says some positive tensions
// balance any moment; it does not say the loops can hold the pose. The
// position loops hold by moving each cable's tension both ways about the
// optimum, and a cable at T_min can only pull harder: the wrist at home
// without cable 1 is closed, but only with a 27 : 1 spread (135 N on two
// cables, 5 N = T_min on three), and against the two taut cables'
// geometric stiffness (the change of their moment with the pose at constant
// tension, which the elastic K of 4.12 leaves out: some -7800 N mm/rad
// here) the three at T_min give no restoring pull: it drifts into its
// limits. So the remaining cables hold the module when they are closed and
// carry the known moment with every cable at the lower level (0x2070
// sub 1) or above, within T_max: each cable then has the margin down to
// T_min both ways (19.5 N by default: 1 mm at the default 20 N/mm).
#ifndef CDRA_APP_LOST_CABLE_H_
#define CDRA_APP_LOST_CABLE_H_

#include "cdra/app/parameters.h"
#include "cdra/core/module.h"
#include "cdra/core/position_cables.h"
#include "cdra/core/types.h"

namespace cdra::app {

// What the remaining cables can do at a pose.
enum class RemainingCables {
  kHolding,     // closed, and the optimum at the lower level is feasible
  kClosedOnly,  // closed, but only with cables at a spread below it
  kOpen,        // not tension-closed
};

class LostCableDetector {
 public:
  LostCableDetector() = default;
  explicit LostCableDetector(const Parameters& p);

  // One step of dt seconds. `following` is l - l_ref (mm); `armed` while a
  // position mode runs past the take-up with operation enabled. Cables of
  // `lost` are not judged again. Returns the cables newly judged lost.
  core::CableMask Update(const core::CableVector<float>& tension,
                         const core::CableVector<float>& following,
                         core::CableMask lost, bool armed, float dt);
  // The cables low and shorter than their reference now.
  core::CableMask winding() const { return winding_; }
  // How far cable i was wound in past its reference when last judged (mm).
  float travel_mm(int i) const { return travel_[i]; }

 private:
  float low_n_ = 0.0f;
  float travel_mm_ = 0.0f;
  float persist_s_ = 0.0f;
  core::CableMask winding_ = 0;
  float time_[kMaxCables] = {};
  float travel_[kMaxCables] = {};
};

// A with the columns of `lost` zeroed (the module without those cables).
void DropCables(core::CableMask lost, core::StructureMatrix<float>* A);

// The geometry of the cables not in `lost`, and their lengths (for the FK
// over the remaining cables).
core::ModuleGeometry<float> RemainingGeometry(
    const core::ModuleGeometry<float>& g, core::CableMask lost);
core::CableVector<float> RemainingValues(const core::CableVector<float>& v,
                                         core::CableMask lost);

}  // namespace cdra::app

#endif  // CDRA_APP_LOST_CABLE_H_
