// SO(3)/so(3) and SE(3)/se(3) (§3.1.3, 3.1-3.10): hat and vee, the
// exponential and logarithm, the adjoint maps Ad (3.5) and ad (3.7) and the
// Lie bracket (3.3). Twists are ordered (v, omega) as in the thesis.
#ifndef CDRA_CORE_LIE_H_
#define CDRA_CORE_LIE_H_

#include <cmath>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/rotation.h"
#include "cdra/core/scalar.h"
#include "cdra/core/types.h"

namespace cdra::core {

template <typename T>
inline Mat3<T> HatSo3(const Vec3<T>& w) {
  return Skew(w);
}

template <typename T>
inline Vec3<T> VeeSo3(const Mat3<T>& w_hat) {
  return Vect(w_hat);
}

// (3.2): the 4x4 matrix [w^ v; 0 0] of the twist (v, w).
template <typename T>
inline Mat4<T> HatSe3(const Vec6<T>& twist) {
  Mat4<T> m = Mat4<T>::Zero();
  m.template topLeftCorner<3, 3>() = Skew<T>(twist.template tail<3>());
  m.template topRightCorner<3, 1>() = twist.template head<3>();
  return m;
}

template <typename T>
inline Vec6<T> VeeSe3(const Mat4<T>& m) {
  Vec6<T> twist;
  twist << m.template topRightCorner<3, 1>(),
      Vect<T>(m.template topLeftCorner<3, 3>());
  return twist;
}

namespace internal {

// The series coefficients of exp on so(3)/se(3) at angle^2 = t:
// a = sin/angle, b = (1 - cos)/angle^2, c = (angle - sin)/angle^3. Below
// RelTol their Taylor polynomials are exact to rounding (and stay
// differentiable for Jets at zero); b uses the half angle to avoid the
// cancellation in 1 - cos.
template <typename T>
struct ExpCoefficients {
  T a, b, c;
};

template <typename T>
inline ExpCoefficients<T> ExpCoefficientsAt(const T& t) {
  using std::sin;
  using std::sqrt;
  if (Value(t) < Value(RelTol<T>())) {
    return {T(1) - t / T(6), T(1) / T(2) - t / T(24), T(1) / T(6) - t / T(120)};
  }
  const T angle = sqrt(t);
  const T half = sin(angle / T(2)) / (angle / T(2));
  const T a = sin(angle) / angle;
  return {a, half * half / T(2), (T(1) - a) / t};
}

// log near a half turn, where sin(angle) is too small to carry the axis:
// the symmetric part of R is cos I + (1 - cos) k k^T, so its largest
// column gives k up to sign; vect(R) = sin(angle) k gives the sign.
template <typename T>
inline Vec3<T> LogSo3NearHalfTurn(const Mat3<T>& R, const Vec3<T>& v,
                                  const T& c) {
  using std::atan2;
  const Mat3<T> kk = (R + R.transpose()) / T(2) - c * Mat3<T>::Identity();
  int i = 0;
  if (Value(kk(1, 1)) > Value(kk(i, i))) i = 1;
  if (Value(kk(2, 2)) > Value(kk(i, i))) i = 2;
  Vec3<T> k = kk.col(i).normalized();
  if (Value(k.dot(v)) < 0) k = -k;
  return k * atan2(v.norm(), c);
}

}  // namespace internal

// Rodrigues' formula: exp(w^) = I + a w^ + b w^2.
template <typename T>
inline Mat3<T> ExpSo3(const Vec3<T>& w) {
  const internal::ExpCoefficients<T> k =
      internal::ExpCoefficientsAt<T>(w.squaredNorm());
  const Mat3<T> w_hat = Skew(w);
  return Mat3<T>::Identity() + k.a * w_hat + k.b * w_hat * w_hat;
}

// The rotation vector of R, angle in [0, pi].
template <typename T>
inline Vec3<T> LogSo3(const Mat3<T>& R) {
  using std::atan2;
  using std::sqrt;
  const Vec3<T> v = Vect(R);  // sin(angle) k
  const T c = (R.trace() - T(1)) / T(2);
  if (Value(c) < 0) return internal::LogSo3NearHalfTurn(R, v, c);
  const T s2 = v.squaredNorm();
  // angle / sin(angle) = 1 + angle^2 / 6 + ...; sin^2 = angle^2 there.
  if (Value(s2) < Value(RelTol<T>())) return v * (T(1) + s2 / T(6));
  const T s = sqrt(s2);
  return v * (atan2(s, c) / s);
}

// exp of the twist (v, w): (V v, exp(w^)) with V = I + b w^ + c w^2.
template <typename T>
inline RigidTransform<T> ExpSe3(const Vec6<T>& twist) {
  const Vec3<T> w = twist.template tail<3>();
  const internal::ExpCoefficients<T> k =
      internal::ExpCoefficientsAt<T>(w.squaredNorm());
  const Mat3<T> w_hat = Skew(w);
  const Mat3<T> w_hat2 = w_hat * w_hat;
  const Mat3<T> R = Mat3<T>::Identity() + k.a * w_hat + k.b * w_hat2;
  const Mat3<T> V = Mat3<T>::Identity() + k.b * w_hat + k.c * w_hat2;
  return {R, V * twist.template head<3>()};
}

// The twist (v, w) with exp = X: w = log(R), v = V^-1 p with
// V^-1 = I - w^/2 + d w^2, d = (1 - a / (2 b)) / angle^2 (-> 1/12).
template <typename T>
inline Vec6<T> LogSe3(const RigidTransform<T>& X) {
  const Vec3<T> w = LogSo3(X.R);
  const T t = w.squaredNorm();
  T d = T(1) / T(12) + t / T(720);
  if (Value(t) >= Value(RelTol<T>())) {
    const internal::ExpCoefficients<T> k = internal::ExpCoefficientsAt<T>(t);
    d = (T(1) - k.a / (T(2) * k.b)) / t;
  }
  const Mat3<T> w_hat = Skew(w);
  const Mat3<T> v_inv =
      Mat3<T>::Identity() - w_hat / T(2) + d * (w_hat * w_hat);
  Vec6<T> twist;
  twist << v_inv * X.p, w;
  return twist;
}

// Ad_X (3.5): [R p^R; 0 R], so that (Ad_X V)^ = X V^ X^-1.
template <typename T>
inline Mat6<T> Adjoint(const RigidTransform<T>& X) {
  Mat6<T> ad = Mat6<T>::Zero();
  ad.template topLeftCorner<3, 3>() = X.R;
  ad.template topRightCorner<3, 3>() = Skew(X.p) * X.R;
  ad.template bottomRightCorner<3, 3>() = X.R;
  return ad;
}

// ad_X (3.7) of the twist X = (v, w): [w^ v^; 0 w^], so ad_X V = [X, V].
template <typename T>
inline Mat6<T> TwistAdjoint(const Vec6<T>& twist) {
  const Mat3<T> w_hat = Skew<T>(twist.template tail<3>());
  Mat6<T> ad = Mat6<T>::Zero();
  ad.template topLeftCorner<3, 3>() = w_hat;
  ad.template topRightCorner<3, 3>() = Skew<T>(twist.template head<3>());
  ad.template bottomRightCorner<3, 3>() = w_hat;
  return ad;
}

// The Lie bracket (3.3): (w1 x v2 - w2 x v1, w1 x w2).
template <typename T>
inline Vec6<T> LieBracket(const Vec6<T>& x, const Vec6<T>& y) {
  const Vec3<T> v1 = x.template head<3>(), w1 = x.template tail<3>();
  const Vec3<T> v2 = y.template head<3>(), w2 = y.template tail<3>();
  Vec6<T> z;
  z << w1.cross(v2) - w2.cross(v1), w1.cross(w2);
  return z;
}

}  // namespace cdra::core

#endif  // CDRA_CORE_LIE_H_
