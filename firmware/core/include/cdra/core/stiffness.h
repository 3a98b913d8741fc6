// Stiffness of a module (§4.4): the cables as linear springs of stiffness
// k_i = k' / l_i (4.11, tension term neglected) give the Cartesian stiffness
// K = k' A L^-1 A^T (4.12-4.14), and its Stiffness Condition Index
// SCI = sigma_min / sigma_max (§4.6.2); with the tension term kept,
// k_i = (k' + t_i) / l_i, and K's smallest eigenvalue.
#ifndef CDRA_CORE_STIFFNESS_H_
#define CDRA_CORE_STIFFNESS_H_

#include <Eigen/Eigenvalues>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module.h"
#include "cdra/core/scalar.h"
#include "cdra/core/types.h"

namespace cdra::core {

// K: 1 x 1 (k_theta_yy, 4.13) or 3 x 3 (4.14).
template <typename T>
using StiffnessMatrix =
    Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;

// K with the tension term of (4.11) kept: k_i = (k' + t_i) / l_i, so that
// K = A diag((k' + t_i) / l_i) A^T grows with the tensions (a stiffness
// target, stiff_tensions.h). Tensions below zero count as zero (a slack
// cable is no stiffer than an unloaded one).
template <typename T>
inline StiffnessMatrix<T> Stiffness(const StructureMatrix<T>& A,
                                    const CableVector<T>& lengths,
                                    const T& k_prime,
                                    const CableVector<T>& tensions) {
  CableVector<T> k(A.cols());
  for (int i = 0; i < A.cols(); ++i) {
    const T t = tensions(i) > T(0) ? tensions(i) : T(0);
    k(i) = (k_prime + t) / lengths(i);
  }
  // Lazy product: with up to kMaxCables = 8 terms Eigen's blocked GEMM
  // path (which links malloc) would be taken otherwise.
  const StructureMatrix<T> a_k = A * k.asDiagonal();
  return a_k.lazyProduct(A.transpose());
}

// K = k' A L^-1 A^T (4.12), L^-1 = diag(1 / l_i): the tension term
// neglected, as (4.11) does.
template <typename T>
inline StiffnessMatrix<T> Stiffness(const StructureMatrix<T>& A,
                                    const CableVector<T>& lengths,
                                    const T& k_prime) {
  return Stiffness(A, lengths, k_prime, CableVector<T>::Zero(A.cols()).eval());
}

// K at the cable state s of module g.
template <typename T>
inline StiffnessMatrix<T> Stiffness(const ModuleGeometry<T>& g,
                                    const CableState<T>& s, const T& k_prime) {
  return Stiffness(Structure(g, s), s.length, k_prime);
}

namespace internal {

// The eigenvalues of a 3 x 3 K, ascending, by a symmetric eigen-solver on
// the plain values (the verdicts below are not differentiated).
template <typename T>
Eigen::Matrix<typename ScalarTraits<T>::Real, 3, 1> PlainEigenvalues(
    const StiffnessMatrix<T>& K) {
  using Mat = Eigen::Matrix<typename ScalarTraits<T>::Real, 3, 3>;
  Mat k;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) k(i, j) = Value(K(i, j));
  }
  return Eigen::SelfAdjointEigenSolver<Mat>(k, Eigen::EigenvaluesOnly)
      .eigenvalues();
}

}  // namespace internal

// The smallest eigenvalue of K (N mm/rad): the stiffness in the module's
// softest direction. Like the SCI, a verdict on the plain values.
template <typename T>
inline typename ScalarTraits<T>::Real MinimumStiffness(
    const StiffnessMatrix<T>& K) {
  if (K.rows() == 1) return Value(K(0, 0));
  return internal::PlainEigenvalues(K)(0);
}

// SCI (§4.6.2), in [0, 1]. K is symmetric positive semi-definite, so its
// singular values are the absolute values of its eigenvalues; a symmetric
// eigen-solver on the plain values gives them (SCI is a verdict-like
// measure, not differentiated). A 1 x 1 K has SCI 1, or 0 if K = 0.
template <typename T>
inline typename ScalarTraits<T>::Real StiffnessConditionIndex(
    const StiffnessMatrix<T>& K) {
  using Real = typename ScalarTraits<T>::Real;
  if (K.rows() == 1) return Value(K(0, 0)) != Real(0) ? Real(1) : Real(0);
  const Eigen::Matrix<Real, 3, 1> s = internal::PlainEigenvalues(K).cwiseAbs();
  const Real hi = s.maxCoeff();
  return hi > Real(0) ? s.minCoeff() / hi : Real(0);
}

}  // namespace cdra::core

#endif  // CDRA_CORE_STIFFNESS_H_
