// General forward kinematics of a module with any m by Levenberg-Marquardt
// on SO(3) (§3.3.1a leaves the general case to a Newton-type method; §3.1.1
// starts it from the previous pose). The residual is r_i = l_i(R) - l_i; a
// step omega turns R into Exp(omega) R with omega in base axes, for which
// dl = J_// omega (3.20-3.21), so J_// is the Jacobian of r. For the revolute
// module omega = (0, w_y, 0) and J_// has one column (§3.2.2).
#ifndef CDRA_CORE_FK_NUMERIC_H_
#define CDRA_CORE_FK_NUMERIC_H_

#include <Eigen/Cholesky>
#include <cmath>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/fk_result.h"
#include "cdra/core/module.h"
#include "cdra/core/rotation.h"
#include "cdra/core/scalar.h"
#include "cdra/core/tension_closure.h"
#include "cdra/core/types.h"

namespace cdra::core {

inline constexpr int kNumericFkMaxIterations = 100;

namespace internal {

template <typename T>
using DofVector = Eigen::Matrix<T, Eigen::Dynamic, 1, Eigen::ColMajor, 3, 1>;
template <typename T>
using DofMatrix =
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;

// The step as an angular velocity in base axes (n = 1: about y). A fixed
// size 3-vector also keeps GCC's -Warray-bounds quiet about Eigen's packet
// loads on a dynamic-size vector of at most 3 floats.
template <typename T>
inline Vec3<T> StepOmega(const ModuleGeometry<T>& g, const DofVector<T>& step) {
  return g.dof() == 1 ? Vec3<T>(T(0), step(0), T(0))
                      : Vec3<T>(step(0), step(1), step(2));
}

// Exp(omega) R with the rotation of angle |omega| about omega (Rodrigues,
// 3.39).
template <typename T>
inline Mat3<T> Retract(const Mat3<T>& R, const Vec3<T>& omega) {
  const T angle = omega.norm();
  if (!(Value(angle) > 0)) return R;
  return AngleAxis<T>(omega / angle, angle) * R;
}

// The start of the iteration: the initial guess, for a revolute module
// reduced to its rotation about y.
template <typename T>
inline Mat3<T> StartRotation(const ModuleGeometry<T>& g, const Mat3<T>& R) {
  using std::atan2;
  if (g.type == JointType::kRevolute) return Ry<T>(atan2(R(0, 2), R(0, 0)));
  return R;
}

template <typename T>
inline bool AllFinite(const Mat3<T>& R) {
  for (int i = 0; i < 9; ++i) {
    if (!std::isfinite(Value(R(i)))) return false;
  }
  return true;
}

// The damped Gauss-Newton step (J^T J + mu I) step = -J^T r, mu = lambda
// times the largest diagonal entry of J^T J (scale-free damping). Lazy
// (coefficient-wise) products: with up to kMaxCables = 8 terms Eigen would
// otherwise take its blocked GEMM path, which links malloc.
template <typename T>
inline DofVector<T> DampedStep(const CableJacobian<T>& J,
                               const CableVector<T>& r, const T& lambda) {
  DofMatrix<T> N = J.transpose().lazyProduct(J);
  const T mu = lambda * N.diagonal().maxCoeff();
  N.diagonal().array() += mu;
  const DofVector<T> rhs = -J.transpose().lazyProduct(r);
  return N.ldlt().solve(rhs);
}

}  // namespace internal

// Levenberg-Marquardt FK from `initial_guess` (e.g. the previous pose). It
// stops when a step shorter than RelTol (rad) has been tried (kOk: the last
// accepted steps converge quadratically, so the pose is accurate far below
// that) or after `max_iterations` tried steps (kNotConverged, with the last
// iterate and its residual). Converging means a local minimum of the sum of
// squared length errors: the residual tells whether it fits the lengths.
template <typename T>
inline ModuleFkResult<T> SolveNumericFk(
    const ModuleGeometry<T>& g, const CableVector<T>& lengths,
    const Mat3<T>& initial_guess,
    int max_iterations = kNumericFkMaxIterations) {
  if (!ValidFkInput(g, lengths) || !internal::AllFinite(initial_guess)) {
    return FailedFk<T>(FkStatus::kBadInput);
  }
  Mat3<T> R = internal::StartRotation(g, initial_guess);
  CableState<T> s = ComputeCables(g, R);
  CableVector<T> r = s.length - lengths;
  T cost = r.squaredNorm();
  T lambda = T(1e-3);
  ModuleFkResult<T> out;
  out.status = FkStatus::kNotConverged;
  out.candidates = 1;
  while (out.iterations < max_iterations) {
    ++out.iterations;
    const Vec3<T> omega = internal::StepOmega(
        g, internal::DampedStep<T>(Jacobian(g, s), r, lambda));
    const Mat3<T> trial = internal::Retract(R, omega);
    const CableState<T> ts = ComputeCables(g, trial);
    const CableVector<T> tr = ts.length - lengths;
    const T trial_cost = tr.squaredNorm();
    if (Value(trial_cost) <= Value(cost)) {
      R = trial;
      s = ts;
      r = tr;
      cost = trial_cost;
      if (Value(lambda) > Value(T(1e-9))) lambda /= T(10);
    } else {
      lambda *= T(10);
    }
    if (Value(omega.norm()) < Value(RelTol<T>())) {
      out.status = FkStatus::kOk;
      break;
    }
  }
  out.rotation = R;
  out.residual = LengthResidual(s.length, lengths);
  out.tension_closed = IsTensionClosed(Structure(g, s));
  return out;
}

}  // namespace cdra::core

#endif  // CDRA_CORE_FK_NUMERIC_H_
