// Tension closure by the convex approach of §4.3.3: a pose is tension-closed
// iff no hyperplane through the origin supports all columns of A (4.3-4.5).
// For n = 1 this is a sign check (§4.3.5a); for n = 3 every plane spanned by
// two columns must have columns strictly on both sides, after the three
// degenerate-column prechecks of §4.3.3.
#ifndef CDRA_CORE_TENSION_CLOSURE_H_
#define CDRA_CORE_TENSION_CLOSURE_H_

#include "cdra/core/scalar.h"
#include "cdra/core/types.h"

namespace cdra::core {

enum class ClosureVerdict {
  kClosed,
  kTooFewCables,          // fewer than n + 1 useful columns (precheck 3)
  kRankDeficient,         // rank(A) < n (4.4, precheck 3)
  kSupportingHyperplane,  // some w_i has no two signs (§4.3.3 step 3)
};

inline const char* ToString(ClosureVerdict v) {
  switch (v) {
    case ClosureVerdict::kClosed:
      return "tension-closed";
    case ClosureVerdict::kTooFewCables:
      return "fewer than n+1 independent cable directions";
    case ClosureVerdict::kRankDeficient:
      return "structure matrix is rank deficient";
    case ClosureVerdict::kSupportingHyperplane:
      return "a supporting hyperplane exists: some wrench needs a pushing "
             "cable";
  }
  return "unknown";
}

// The dot products w = {v . a_q, q != j, k} of the induced normal
// v = a_j x a_k with the other columns, in column order (§4.3.3 step 2,
// Table 4.1). n = 3 only.
template <typename T>
inline CableVector<T> InducedDots(const StructureMatrix<T>& A, int j, int k) {
  const Vec3<T> v = Vec3<T>(A.col(j)).cross(Vec3<T>(A.col(k)));
  CableVector<T> w(A.cols() - 2);
  int n = 0;
  for (int q = 0; q < A.cols(); ++q) {
    if (q != j && q != k) w(n++) = v.dot(Vec3<T>(A.col(q)));
  }
  return w;
}

namespace internal {

// Precheck 1 and 2 of §4.3.3: drops zero columns and all but one of each set
// of parallel, same-direction columns. Antiparallel pairs are kept (they are
// the "skip" case). Returns the kept column indices in `keep`.
template <typename T>
inline int UsefulColumns(const StructureMatrix<T>& A, int keep[kMaxCables]) {
  using std::sqrt;
  const T tol = RelTol<T>();
  T scale = T(0);
  for (int i = 0; i < A.cols(); ++i) {
    const T ni = A.col(i).norm();
    if (ni > scale) scale = ni;
  }
  int count = 0;
  for (int i = 0; i < A.cols(); ++i) {
    const T ni = A.col(i).norm();
    if (!(ni > tol * scale)) continue;  // precheck 1 (also drops NaN)
    bool duplicate = false;
    for (int c = 0; c < count && !duplicate; ++c) {
      const int j = keep[c];
      const T nj = A.col(j).norm();
      const T d = A.col(i).dot(A.col(j));
      // Parallel iff |a_i||a_j| - |a_i . a_j| is (relatively) zero: works for
      // n = 1 and n = 3 alike without a cross product.
      const bool parallel = ni * nj - (d < T(0) ? -d : d) <= tol * ni * nj;
      duplicate = parallel && d > T(0);  // precheck 2
    }
    if (!duplicate) keep[count++] = i;
  }
  return count;
}

// §4.3.5(a): for n = 1 the hyperplane is a point, and the non-zero columns
// must not all have the same sign.
template <typename T>
inline ClosureVerdict SignCheck(const StructureMatrix<T>& A) {
  T scale = T(0);
  for (int i = 0; i < A.cols(); ++i) {
    const T a = A(0, i) < T(0) ? -A(0, i) : A(0, i);
    if (a > scale) scale = a;
  }
  const T zero = RelTol<T>() * scale;
  int pos = 0;
  int neg = 0;
  for (int i = 0; i < A.cols(); ++i) {
    pos += A(0, i) > zero;
    neg += A(0, i) < -zero;
  }
  if (pos + neg < 2) return ClosureVerdict::kTooFewCables;
  return pos > 0 && neg > 0 ? ClosureVerdict::kClosed
                            : ClosureVerdict::kSupportingHyperplane;
}

}  // namespace internal

template <typename T>
inline ClosureVerdict TensionClosure(const StructureMatrix<T>& A) {
  const int n = static_cast<int>(A.rows());
  if (n == 1) return internal::SignCheck(A);
  int keep[kMaxCables];
  const int count = internal::UsefulColumns(A, keep);
  if (count < n + 1) return ClosureVerdict::kTooFewCables;
  const T tol = RelTol<T>();
  bool any_plane = false;
  for (int a = 0; a < count; ++a) {
    for (int b = a + 1; b < count; ++b) {
      const Vec3<T> aj = A.col(keep[a]);
      const Vec3<T> ak = A.col(keep[b]);
      const Vec3<T> v = aj.cross(ak);
      const T vn = v.norm();
      if (!(vn > tol * aj.norm() * ak.norm())) continue;  // antiparallel: skip
      any_plane = true;
      bool pos = false;
      bool neg = false;
      for (int c = 0; c < count; ++c) {
        if (c == a || c == b) continue;
        const Vec3<T> aq = A.col(keep[c]);
        const T d = v.dot(aq);
        const T zero = tol * vn * aq.norm();
        pos = pos || d > zero;
        neg = neg || d < -zero;
      }
      // All remaining columns on the plane: they span only that plane.
      if (!pos && !neg) return ClosureVerdict::kRankDeficient;
      if (!(pos && neg)) return ClosureVerdict::kSupportingHyperplane;
    }
  }
  // Every column parallel to one line: rank 1.
  return any_plane ? ClosureVerdict::kClosed : ClosureVerdict::kRankDeficient;
}

template <typename T>
inline bool IsTensionClosed(const StructureMatrix<T>& A) {
  return TensionClosure(A) == ClosureVerdict::kClosed;
}

}  // namespace cdra::core

#endif  // CDRA_CORE_TENSION_CLOSURE_H_
