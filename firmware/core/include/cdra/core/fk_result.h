// What every forward-kinematics solver of a module returns, and the rule
// that picks one pose among the candidates of a closed form (§3.2.1a,
// §3.3.1a): the residual over ALL m cable lengths first, then the joint
// limits, then tension closure.
//
// The residual max_i |l_i(R) - l_i| (mm) is the sensor-consistency check of
// the module: with m > n cables the lengths over-determine the pose, so a
// residual well above the sensors' noise means a cable, encoder or model is
// wrong. Safety code relies on it.
#ifndef CDRA_CORE_FK_RESULT_H_
#define CDRA_CORE_FK_RESULT_H_

#include <cmath>
#include <limits>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "cdra/core/module_joints.h"
#include "cdra/core/scalar.h"
#include "cdra/core/tension_closure.h"
#include "cdra/core/types.h"

namespace cdra::core {

enum class FkStatus { kOk, kNoSolution, kNotConverged, kBadInput };

inline const char* ToString(FkStatus s) {
  switch (s) {
    case FkStatus::kOk:
      return "ok";
    case FkStatus::kNoSolution:
      return "no pose has these cable lengths";
    case FkStatus::kNotConverged:
      return "the numeric forward kinematics did not converge";
    case FkStatus::kBadInput:
      return "bad input (cable count, NaN or non-positive length)";
  }
  return "unknown";
}

template <typename T>
struct ModuleFkResult {
  FkStatus status = FkStatus::kBadInput;
  Mat3<T> rotation = Mat3<T>::Identity();  // platform orientation R
  T residual = T(0);            // max_i |l_i(R) - l_i| over all m cables, mm
  bool tension_closed = false;  // IsTensionClosed(A) at R (§4.3.3)
  int candidates = 0;           // closed forms: real candidate poses examined
  int iterations = 0;           // numeric path: iterations used
};

// A result that carries no pose: rotation and residual are NaN, so a caller
// that ignores the status cannot mistake it for a measurement.
template <typename T>
inline ModuleFkResult<T> FailedFk(FkStatus status) {
  using Real = typename ScalarTraits<T>::Real;
  const T nan = T(std::numeric_limits<Real>::quiet_NaN());
  ModuleFkResult<T> r;
  r.status = status;
  r.rotation = Mat3<T>::Constant(nan);
  r.residual = nan;
  return r;
}

// Cable count matches the module, every length is finite and positive, and
// the module has at least n + 1 cables (§3.1.2).
template <typename T>
inline bool ValidFkInput(const ModuleGeometry<T>& g,
                         const CableVector<T>& lengths) {
  const int m = g.cables();
  if (g.platform.cols() != m || m < g.dof() + 1) return false;
  if (lengths.size() != m) return false;
  for (int i = 0; i < m; ++i) {
    const auto l = Value(lengths(i));
    if (!(l > 0) || !std::isfinite(l)) return false;
  }
  return true;
}

// max_i |l_i(R) - l_i| (mm) over all m cables.
template <typename T>
inline T LengthResidual(const CableVector<T>& model,
                        const CableVector<T>& measured) {
  T worst = T(0);
  for (int i = 0; i < model.size(); ++i) {
    const T d = model(i) - measured(i);
    const T a = d < T(0) ? -d : d;
    if (a > worst) worst = a;
  }
  return worst;
}

// One candidate pose of a closed form, scored on all m cables. The limit
// and closure flags cost far more than the residual (15 planes for six
// cables, §4.3.3), so they are filled in (`flagged`) only when needed.
template <typename T>
struct FkCandidate {
  Mat3<T> rotation;
  T residual;
  bool within_limits = false;
  bool tension_closed = false;
  bool flagged = false;
};

// Whether candidate a is preferable to b (both flagged). The lengths decide
// first: the residual over all cables, the "remaining cable lengths" check
// of §3.2.1(a) and of the text after (3.30). Only candidates the lengths
// cannot tell apart (residuals equal to within `tie`, i.e. rounding) are
// then decided by the joint limits (§3.2.1a) and by tension closure
// (§3.3.1a). The limits do not filter outright: sensor noise at a limit
// (the elbow rests at alpha = 0) would otherwise discard the true pose and
// leave only wrong branches.
template <typename T>
inline bool Preferable(const FkCandidate<T>& a, const FkCandidate<T>& b,
                       const T& tie) {
  const auto d = Value(a.residual) - Value(b.residual);
  if (d < -Value(tie)) return true;
  if (d > Value(tie)) return false;
  if (a.within_limits != b.within_limits) return a.within_limits;
  if (a.tension_closed != b.tension_closed) return a.tension_closed;
  return d < 0;
}

// Keeps the preferable one of the candidate poses offered so far.
template <typename T>
class CandidatePicker {
 public:
  // Residuals within a few rounding units of the longest length count as
  // ties: only then are the candidates indistinguishable by the lengths.
  // (Wider, e.g. RelTol, would let a closure verdict flipping near the
  // closure boundary override a real length misfit in float.)
  CandidatePicker(const ModuleGeometry<T>& g, const CableVector<T>& lengths)
      : g_(g),
        lengths_(lengths),
        tie_(T(16) * std::numeric_limits<T>::epsilon() * lengths.maxCoeff()) {}

  // A candidate with a non-finite residual (a degenerate construction) is
  // not a pose and is not counted.
  void Offer(const Mat3<T>& R) {
    FkCandidate<T> c{R, LengthResidual(CableLengths(g_, R), lengths_)};
    if (!std::isfinite(Value(c.residual))) return;
    if (count_++ == 0) {
      best_ = c;
      return;
    }
    const auto d = Value(c.residual) - Value(best_.residual);
    if (d > Value(tie_)) return;
    // A tie with the same pose (found again from another cable or pair of
    // points) needs no flags; a tie with another pose does.
    if (d >= -Value(tie_) && !SamePose(c.rotation, best_.rotation)) {
      Flag(&c);
      Flag(&best_);
    }
    if (Preferable(c, best_, tie_)) best_ = c;
  }

  ModuleFkResult<T> Result() {
    if (count_ == 0) return FailedFk<T>(FkStatus::kNoSolution);
    Flag(&best_);
    ModuleFkResult<T> r;
    r.status = FkStatus::kOk;
    r.rotation = best_.rotation;
    r.residual = best_.residual;
    r.tension_closed = best_.tension_closed;
    r.candidates = count_;
    return r;
  }

 private:
  static bool SamePose(const Mat3<T>& a, const Mat3<T>& b) {
    return Value((a - b).cwiseAbs().maxCoeff()) <= Value(RelTol<T>());
  }

  void Flag(FkCandidate<T>* c) const {
    if (c->flagged) return;
    c->within_limits = WithinLimits(g_, ModuleJoints(g_, c->rotation));
    c->tension_closed =
        IsTensionClosed(Structure(g_, ComputeCables(g_, c->rotation)));
    c->flagged = true;
  }

  const ModuleGeometry<T>& g_;
  const CableVector<T>& lengths_;
  T tie_;
  FkCandidate<T> best_{};
  int count_ = 0;
};

}  // namespace cdra::core

#endif  // CDRA_CORE_FK_RESULT_H_
