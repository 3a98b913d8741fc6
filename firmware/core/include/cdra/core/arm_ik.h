// Inverse kinematics of the 7-DOF arm by the thesis's task decomposition
// (§3.4.1(b), 3.36-3.43): the elbow sets the shoulder-wrist distance |SW|
// (step 1), the shoulder turns S->W onto the target and then about it by the
// redundancy angle theta_os2 (step 2, 3.38-3.41), and the wrist supplies the
// remaining orientation (step 3, 3.43). theta_os2 is given or chosen to
// maximise the shoulder manipulability (3.42) subject to the joint limits and
// tension closure of the shoulder and the wrist (the elbow does not depend on
// it). Works for general mounts M_S, M_E, M_W and tool M_F (arm_geometry.h).
#ifndef CDRA_CORE_ARM_IK_H_
#define CDRA_CORE_ARM_IK_H_

#include <cmath>
#include <cstdint>
#include <limits>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/manipulability.h"
#include "cdra/core/module.h"
#include "cdra/core/module_joints.h"
#include "cdra/core/rotation.h"
#include "cdra/core/scalar.h"
#include "cdra/core/tension_closure.h"
#include "cdra/core/types.h"

namespace cdra::core {

template <typename T>
struct ArmJoints {
  Vec3<T> shoulder = Vec3<T>::Zero();  // (phi, theta, sigma)
  T elbow = T(0);                      // alpha
  Vec3<T> wrist = Vec3<T>::Zero();     // (phi, theta, sigma)
};

// Why a solution is infeasible: one bit per module and condition.
enum IkReason : uint32_t {
  kShoulderLimits = 1u << 0,
  kShoulderClosure = 1u << 1,
  kElbowLimits = 1u << 2,
  kElbowClosure = 1u << 3,
  kWristLimits = 1u << 4,
  kWristClosure = 1u << 5,
};

// Every IkReason, in bit order (to turn a bit set into texts).
inline constexpr IkReason kIkReasons[] = {kShoulderLimits, kShoulderClosure,
                                          kElbowLimits,    kElbowClosure,
                                          kWristLimits,    kWristClosure};

inline const char* ToString(IkReason r) {
  switch (r) {
    case kShoulderLimits:
      return "shoulder joint limits exceeded";
    case kShoulderClosure:
      return "shoulder cables not tension-closed";
    case kElbowLimits:
      return "elbow joint limits exceeded";
    case kElbowClosure:
      return "elbow cables not tension-closed";
    case kWristLimits:
      return "wrist joint limits exceeded";
    case kWristClosure:
      return "wrist cables not tension-closed";
  }
  return "unknown";
}

// kUnreachable: |SW| outside the elbow's reach, or non-finite input.
enum class IkStatus { kOk, kUnreachable };

template <typename T>
struct ArmIkOptions {
  bool optimise = true;  // choose theta_os2 by (3.42); else use theta_os2
  T theta_os2 = T(0);
  int samples = 72;  // angles sampled in [0, 2 pi) before refining
};

// Most samples of theta_os2 (the optimiser keeps one m_J per sample on the
// stack).
inline constexpr int kMaxIkSamples = 360;

template <typename T>
struct ArmIkResult {
  IkStatus status = IkStatus::kUnreachable;
  ArmJoints<T> joints;
  // R_OS, R_SE, R_EW, each in its module's base frame.
  Mat3<T> rotation[kModuleCount] = {Mat3<T>::Identity(), Mat3<T>::Identity(),
                                    Mat3<T>::Identity()};
  CableVector<T> lengths[kModuleCount];
  T theta_os2 = T(0);       // in [0, 2 pi) when optimised
  T manipulability = T(0);  // shoulder m_J (3.42)
  bool feasible = false;
  uint32_t reasons = 0;  // IkReason bits
};

namespace internal {

// All that steps 1 and 2a fix, i.e. everything but theta_os2.
template <typename T>
struct IkFrame {
  T alpha;              // elbow angle (3.37)
  Mat3<T> r_os1;        // R_OS1 (3.40)
  Vec3<T> w;            // unit S -> W, shoulder base axes (3.41)
  Mat3<T> wrist_left;   // (B_E R_SE B_W)^T
  Mat3<T> wrist_right;  // B_S^T R_OW
};

// Of the two elbow roots, the one within the limits; else (both or
// neither) the smaller |alpha|.
template <typename T>
inline T PickElbowRoot(const JointLimits<T>& lim, const T& r0, const T& r1) {
  using std::abs;
  const auto tol = Value(RelTol<T>());
  const bool in0 = Value(r0) >= Value(lim.lower(0)) - tol &&
                   Value(r0) <= Value(lim.upper(0)) + tol;
  const bool in1 = Value(r1) >= Value(lim.lower(0)) - tol &&
                   Value(r1) <= Value(lim.upper(0)) + tol;
  if (in0 != in1) return in0 ? r0 : r1;
  return Value(abs(r0)) <= Value(abs(r1)) ? r0 : r1;
}

// Step 1 (3.37) for general mounts: with a, B the translation and rotation
// of mount[E] and c the translation of mount[W], |SW|^2 = |a + B Ry(alpha) c|^2
// reads k1 cos(alpha) + k2 sin(alpha) = k3. For the prototype (a = p_se,
// c = p_ew, both along z) its root in [0, pi] is (3.37). False if no root.
template <typename T>
inline bool SolveElbow(const ArmGeometry<T>& arm, const T& sw2, T* alpha) {
  using std::abs;
  using std::acos;
  using std::atan2;
  using std::hypot;
  const Vec3<T> a = arm.mount[kElbow].p, c = arm.mount[kWrist].p;
  const Vec3<T> u = arm.mount[kElbow].R.transpose() * a;
  const T k1 = T(2) * (u.x() * c.x() + u.z() * c.z());
  const T k2 = T(2) * (u.x() * c.z() - u.z() * c.x());
  const T k3 = sw2 - a.squaredNorm() - c.squaredNorm() - T(2) * u.y() * c.y();
  const T r = hypot(k1, k2);
  const T tol = RelTol<T>() * (a.squaredNorm() + c.squaredNorm());
  if (!(Value(r) > Value(tol))) {  // the elbow cannot change |SW|
    *alpha = T(0);
    return Value(abs(k3)) <= Value(tol);
  }
  if (!(Value(abs(k3)) <= Value(r + tol))) return false;
  const T beta = atan2(k2, k1);
  const T delta = acos(Clamp<T>(k3 / r, T(-1), T(1)));
  *alpha = PickElbowRoot(arm.module[kElbow].limits, WrapAngle<T>(beta + delta),
                         WrapAngle<T>(beta - delta));
  return true;
}

// Steps 1 and 2a. False if the wrist joint W is out of the elbow's reach
// (or at S, where S->W has no direction).
template <typename T>
inline bool SetUpIk(const ArmGeometry<T>& arm, const RigidTransform<T>& pose,
                    IkFrame<T>* f) {
  using std::sqrt;
  const RigidTransform<T> t_ow = pose * arm.tool.Inverse();  // (3.36)
  const RigidTransform<T>& ms = arm.mount[kShoulder];
  const RigidTransform<T>& me = arm.mount[kElbow];
  const Vec3<T> d = ms.R.transpose() * (t_ow.p - ms.p);  // SW, base axes
  const T sw2 = d.squaredNorm();
  const T reach = me.p.norm() + arm.mount[kWrist].p.norm();
  if (!(Value(sw2) > Value(RelTol<T>() * reach * reach))) return false;
  if (!SolveElbow(arm, sw2, &f->alpha)) return false;
  const Mat3<T> b_r = me.R * Ry<T>(f->alpha);
  // S->W in shoulder platform axes: p_se + R_SE p_ew for the prototype.
  const Vec3<T> e = me.p + b_r * arm.mount[kWrist].p;
  f->w = d / sqrt(sw2);
  f->r_os1 = SmallestRotation(e, d);
  f->wrist_left = (b_r * arm.mount[kWrist].R).transpose();
  f->wrist_right = ms.R.transpose() * t_ow.R;
  return true;
}

// R_OS = Rot(w, theta_os2) R_OS1 (3.38-3.41).
template <typename T>
inline Mat3<T> ShoulderRotation(const IkFrame<T>& f, const T& theta_os2) {
  return AngleAxis<T>(f.w, theta_os2) * f.r_os1;
}

// (3.43) through the mounts: R_EW = (B_S R_OS B_E R_SE B_W)^T R_OW.
template <typename T>
inline Mat3<T> WristRotation(const IkFrame<T>& f, const Mat3<T>& r_os) {
  return f.wrist_left * r_os.transpose() * f.wrist_right;
}

template <typename T>
inline bool ShoulderWristFeasible(const ArmGeometry<T>& arm,
                                  const IkFrame<T>& f, const Mat3<T>& r_os) {
  const ModuleGeometry<T>& gs = arm.module[kShoulder];
  const ModuleGeometry<T>& gw = arm.module[kWrist];
  const Mat3<T> r_ew = WristRotation(f, r_os);
  // Cheapest tests first.
  return WithinLimits(gs, ModuleJoints(gs, r_os)) &&
         WithinLimits(gw, ModuleJoints(gw, r_ew)) &&
         IsTensionClosed(Structure(gs, ComputeCables(gs, r_os))) &&
         IsTensionClosed(Structure(gw, ComputeCables(gw, r_ew)));
}

// The objective of step 2b: m_J at theta_os2, or -1 where infeasible.
// Feasibility is tested only if m_J is at least `rival`: below it the point
// loses the comparison it is made for whether feasible or not.
template <typename T>
inline T Objective(const ArmGeometry<T>& arm, const IkFrame<T>& f,
                   const T& theta_os2, const T& rival) {
  const Mat3<T> r_os = ShoulderRotation(f, theta_os2);
  const T m = Manipulability(arm.module[kShoulder], r_os);
  if (Value(m) < Value(rival)) return m;
  return ShoulderWristFeasible(arm, f, r_os) ? m : T(-1);
}

template <typename T>
inline T SampleAngle(int j, int n) {
  return T(2) * Pi<T>() * T(j) / T(n);
}

template <typename T>
inline int ArgMax(const T* x, int n) {
  int best = 0;
  for (int j = 1; j < n; ++j) {
    if (Value(x[j]) > Value(x[best])) best = j;
  }
  return best;
}

// Step 2b, global part: the feasible sample of largest m_J, found by testing
// feasibility in descending order of m_J, so that usually one test is made.
// Returns its index, or -1 if no sample is feasible. m[] receives m_J per
// sample (-1 once found infeasible); *best_any the index of the largest.
template <typename T>
inline int BestFeasibleSample(const ArmGeometry<T>& arm, const IkFrame<T>& f,
                              int n, T* m, int* best_any) {
  for (int j = 0; j < n; ++j) {
    m[j] = Manipulability(arm.module[kShoulder],
                          ShoulderRotation(f, SampleAngle<T>(j, n)));
  }
  *best_any = ArgMax(m, n);
  for (int tries = 0; tries < n; ++tries) {
    const int j = ArgMax(m, n);
    if (ShoulderWristFeasible(arm, f,
                              ShoulderRotation(f, SampleAngle<T>(j, n)))) {
      return j;
    }
    m[j] = T(-1);  // below every m_J: tested once only
  }
  return -1;
}

// Brent's method for a maximum (parabolic steps through the best three
// points x, w, v, else golden-section steps) within the bracket [a, b].
template <typename T>
struct BrentState {
  T a, b;     // bracket
  T x, w, v;  // best, second best, previous second best
  T fx, fw, fv;
  T d, e;  // last step and the one before
};

// The next point to evaluate, at least tol1 from x.
template <typename T>
inline T BrentNextPoint(BrentState<T>* s, const T& tol1) {
  using std::abs;
  using std::sqrt;
  const T xm = (s->a + s->b) / T(2);
  if (Value(abs(s->e)) > Value(tol1)) {
    const T r = (s->x - s->w) * (s->fx - s->fv);
    T q = (s->x - s->v) * (s->fx - s->fw);
    T p = (s->x - s->v) * q - (s->x - s->w) * r;
    q = T(2) * (q - r);
    if (Value(q) > 0) p = -p;
    q = abs(q);
    const T e_old = s->e;
    s->e = s->d;
    // Accept the parabola's vertex if inside the bracket and the step
    // shrinks to less than half the one before last.
    if (Value(abs(p)) < Value(abs(q * e_old / T(2))) &&
        Value(p) > Value(q * (s->a - s->x)) &&
        Value(p) < Value(q * (s->b - s->x))) {
      s->d = p / q;
      const T u = s->x + s->d;
      if (Value(u - s->a) < Value(T(2) * tol1) ||
          Value(s->b - u) < Value(T(2) * tol1)) {
        s->d = Value(xm) >= Value(s->x) ? tol1 : -tol1;
      }
      return Value(abs(s->d)) >= Value(tol1) ? s->x + s->d : s->x;
    }
  }
  s->e = Value(s->x) >= Value(xm) ? s->a - s->x : s->b - s->x;
  s->d = (T(3) - sqrt(T(5))) / T(2) * s->e;
  if (Value(abs(s->d)) >= Value(tol1)) return s->x + s->d;
  return s->x + (Value(s->d) >= 0 ? tol1 : -tol1);
}

template <typename T>
inline void BrentUpdate(BrentState<T>* s, const T& u, const T& fu) {
  if (Value(fu) >= Value(s->fx)) {
    (Value(u) >= Value(s->x) ? s->a : s->b) = s->x;
    s->v = s->w, s->fv = s->fw;
    s->w = s->x, s->fw = s->fx;
    s->x = u, s->fx = fu;
    return;
  }
  (Value(u) < Value(s->x) ? s->a : s->b) = u;
  if (Value(fu) >= Value(s->fw) || s->w == s->x) {
    s->v = s->w, s->fv = s->fw;
    s->w = u, s->fw = fu;
  } else if (Value(fu) >= Value(s->fv) || s->v == s->x || s->v == s->w) {
    s->v = u, s->fv = fu;
  }
}

// Step 2b, local part: the largest m_J within theta0 +- h (the neighbours of
// the best feasible sample, m_J = m0) by Brent's method. It never leaves the
// feasible set: the best point x is always a tested feasible one (theta0 at
// worst), and an infeasible point becomes a bracket end. Stops at 1e-6 rad,
// where the elbow moves by under 1 um (or at the resolution of theta_os2 if
// coarser): a maximum on a feasibility boundary needs this resolution even
// where m_J's rounding (float) blurs an interior one.
template <typename T>
inline T RefineThetaOs2(const ArmGeometry<T>& arm, const IkFrame<T>& f,
                        const T& theta0, const T& m0, const T& h) {
  using std::abs;
  constexpr int kMaxIterations = 100;
  const T eps = std::numeric_limits<T>::epsilon();
  BrentState<T> s{theta0 - h, theta0 + h, theta0, theta0, theta0,
                  m0,         m0,         m0,     T(0),   T(0)};
  for (int i = 0; i < kMaxIterations; ++i) {
    const T tol1 = T(1e-6) + T(4) * eps * abs(s.x);
    if (Value(abs(s.x - (s.a + s.b) / T(2))) <=
        Value(T(2) * tol1 - (s.b - s.a) / T(2))) {
      break;
    }
    const T u = BrentNextPoint(&s, tol1);
    // Objective tests feasibility whenever u could become the best point.
    BrentUpdate(&s, u, Objective(arm, f, u, s.fx));
  }
  return s.x;
}

template <typename T>
inline T WrapTwoPi(const T& x) {
  const T two_pi = T(2) * Pi<T>();
  if (Value(x) < 0) return x + two_pi;
  return Value(x) >= Value(two_pi) ? x - two_pi : x;
}

// Step 2b: theta_os2 maximising m_J over the feasible set; with no feasible
// sample, the m_J-max sample.
template <typename T>
inline T OptimiseThetaOs2(const ArmGeometry<T>& arm, const IkFrame<T>& f,
                          int samples) {
  const int n =
      samples < 1 ? 1 : (samples > kMaxIkSamples ? kMaxIkSamples : samples);
  T m[kMaxIkSamples];
  int best_any = 0;
  const int j = BestFeasibleSample(arm, f, n, m, &best_any);
  if (j < 0) {
    // Feasible windows can be narrower than the coarse grid (about 1.5 deg
    // was seen): before calling the pose infeasible, look again at 1 deg.
    if (n < kMaxIkSamples) return OptimiseThetaOs2(arm, f, kMaxIkSamples);
    return SampleAngle<T>(best_any, n);
  }
  const T h = T(2) * Pi<T>() / T(n);
  return WrapTwoPi(RefineThetaOs2(arm, f, SampleAngle<T>(j, n), m[j], h));
}

// Step 3 and the verdicts: rotations, joints, lengths, m_J and feasibility
// of all three modules at theta_os2.
template <typename T>
inline void FinishIk(const ArmGeometry<T>& arm, const IkFrame<T>& f,
                     const T& theta_os2, ArmIkResult<T>* r) {
  constexpr uint32_t kLimits[] = {kShoulderLimits, kElbowLimits, kWristLimits};
  constexpr uint32_t kClosure[] = {kShoulderClosure, kElbowClosure,
                                   kWristClosure};
  r->status = IkStatus::kOk;
  r->theta_os2 = theta_os2;
  r->rotation[kShoulder] = ShoulderRotation(f, theta_os2);
  r->rotation[kElbow] = Ry<T>(f.alpha);
  r->rotation[kWrist] = WristRotation(f, r->rotation[kShoulder]);
  r->reasons = 0;
  JointVector<T> q[kModuleCount];
  for (int i = 0; i < kModuleCount; ++i) {
    const ModuleGeometry<T>& g = arm.module[i];
    const CableState<T> s = ComputeCables(g, r->rotation[i]);
    r->lengths[i] = s.length;
    q[i] = ModuleJoints(g, r->rotation[i]);
    if (!WithinLimits(g, q[i])) r->reasons |= kLimits[i];
    if (!IsTensionClosed(Structure(g, s))) r->reasons |= kClosure[i];
    if (i == kShoulder) r->manipulability = Manipulability(g, s);
  }
  // Element-wise copies (see ModuleJoints on GCC 12's -Warray-bounds).
  const JointVector<T>& qs = q[kShoulder];
  r->joints.shoulder = Vec3<T>(qs(0), qs(1), qs(2));
  r->joints.elbow = q[kElbow](0);
  r->joints.wrist = Vec3<T>(q[kWrist](0), q[kWrist](1), q[kWrist](2));
  r->feasible = r->reasons == 0;
}

}  // namespace internal

// The arm IK (3.36-3.43) for the tool pose T_OF in {O}. The elbow must be the
// revolute module (rotation about y). With options.optimise, theta_os2
// maximises the shoulder m_J among the feasible postures (sampled, then
// refined); if none is feasible, the m_J-max sample is returned with
// feasible = false and its reasons.
template <typename T>
inline ArmIkResult<T> SolveArmIk(const ArmGeometry<T>& arm,
                                 const RigidTransform<T>& tool_pose,
                                 const ArmIkOptions<T>& options = {}) {
  ArmIkResult<T> result;
  internal::IkFrame<T> f;
  const bool finite =
      tool_pose.R.allFinite() && tool_pose.p.allFinite() &&
      (options.optimise || std::isfinite(Value(options.theta_os2)));
  if (!finite || !internal::SetUpIk(arm, tool_pose, &f)) return result;
  const T theta = options.optimise
                      ? internal::OptimiseThetaOs2(arm, f, options.samples)
                      : options.theta_os2;
  internal::FinishIk(arm, f, theta, &result);
  return result;
}

}  // namespace cdra::core

#endif  // CDRA_CORE_ARM_IK_H_
