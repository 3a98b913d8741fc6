// The null-space approach to cable tensions (§4.3.4): every tension that
// balances W is T = A# W + (I - A# A) Z (4.6), the homogeneous part spanned
// by the null vectors of A (4.7-4.8). A pose is tension-closed when some
// combination of null vectors is positive (§4.3.4 cases 1 and 2).
#ifndef CDRA_CORE_NULL_SPACE_H_
#define CDRA_CORE_NULL_SPACE_H_

#include <Eigen/Cholesky>

#include "cdra/core/scalar.h"
#include "cdra/core/types.h"

namespace cdra::core {

// The wrench of a module: M_y (n = 1) or (M_x, M_y, M_z) (n = 3), (4.1).
template <typename T>
using WrenchVector = JointVector<T>;

// A# = A^T (A A^T)^-1 (4.6), the minimum-norm right inverse; it needs
// rank(A) = n (4.4). m x n. The n x n inverse is solved one unit column at a
// time and every product is lazy (coefficient-wise): with up to kMaxCables
// = 8 columns Eigen's blocked matrix paths would link malloc.
template <typename T>
inline CableJacobian<T> PseudoInverse(const StructureMatrix<T>& A) {
  using Square =
      Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;
  using Column = Eigen::Matrix<T, Eigen::Dynamic, 1, Eigen::ColMajor, 3, 1>;
  const int n = static_cast<int>(A.rows());
  const Square aat = A.lazyProduct(A.transpose());
  const Eigen::LDLT<Square> ldlt(aat);
  Square inverse(n, n);
  for (int k = 0; k < n; ++k) {
    Column e = Column::Zero(n);
    e(k) = T(1);
    const Column x = ldlt.solve(e);  // into a vector: a Block would allocate
    inverse.col(k) = x;
  }
  return A.transpose().lazyProduct(inverse);
}

// The particular solution A# W of (4.6): the least-norm tensions that
// balance W, some possibly negative.
template <typename T>
inline CableVector<T> ParticularTension(const StructureMatrix<T>& A,
                                        const WrenchVector<T>& W) {
  return PseudoInverse(A).lazyProduct(W);
}

// The homogeneous solution (I - A# A) Z of (4.6): Z projected onto the null
// space of A, tensions that add no wrench.
template <typename T>
inline CableVector<T> HomogeneousTension(const StructureMatrix<T>& A,
                                         const CableVector<T>& Z) {
  const WrenchVector<T> az = A.lazyProduct(Z);
  const CableVector<T> back = PseudoInverse(A).lazyProduct(az);
  return Z - back;
}

namespace internal {

// Gauss-Jordan elimination with partial pivoting to the reduced row-echelon
// form, in place. Columns whose largest remaining entry is below RelTol of
// A's largest entry are free. Returns the rank; pivot_col[r] is the pivot
// column of row r.
template <typename T>
inline int ReduceRowEchelon(StructureMatrix<T>* a, int pivot_col[3]) {
  using std::abs;
  StructureMatrix<T>& m = *a;
  const T tol = RelTol<T>() * m.cwiseAbs().maxCoeff();
  int rank = 0;
  for (int c = 0; c < m.cols() && rank < m.rows(); ++c) {
    int best = rank;
    for (int r = rank + 1; r < m.rows(); ++r) {
      if (Value(abs(m(r, c))) > Value(abs(m(best, c)))) best = r;
    }
    if (!(Value(abs(m(best, c))) > Value(tol))) continue;  // free column
    m.row(best).swap(m.row(rank));
    const T pivot = m(rank, c);
    m.row(rank) /= pivot;
    for (int r = 0; r < m.rows(); ++r) {
      const T f = m(r, c);
      if (r != rank) m.row(r) -= f * m.row(rank);
    }
    pivot_col[rank++] = c;
  }
  return rank;
}

}  // namespace internal

// A basis of the null space of A, m x (m - rank A) (m x (m - n) at a
// non-singular pose), in the convention of the thesis' printed vectors
// (§4.3.5: "the row-reduced echelon form"): one vector per free column of
// the RREF, with that free variable = 1 and the pivot variables solved for,
// normalised to unit length. So §4.3.5(a) pose I gives {0.707, 0.707} and
// Table 4.1 pose I {0.5, 0.5, 0.5, 0.5}.
template <typename T>
inline NullSpaceBasis<T> NullSpace(const StructureMatrix<T>& A) {
  StructureMatrix<T> rref = A;
  int pivot_col[3];
  const int rank = internal::ReduceRowEchelon(&rref, pivot_col);
  const int m = static_cast<int>(A.cols());
  NullSpaceBasis<T> basis = NullSpaceBasis<T>::Zero(m, m - rank);
  int k = 0;
  int next_pivot = 0;
  for (int c = 0; c < m; ++c) {
    if (next_pivot < rank && pivot_col[next_pivot] == c) {
      ++next_pivot;
      continue;
    }
    basis(c, k) = T(1);
    for (int r = 0; r < rank; ++r) basis(pivot_col[r], k) = -rref(r, c);
    basis.col(k).normalize();
    ++k;
  }
  return basis;
}

}  // namespace cdra::core

#endif  // CDRA_CORE_NULL_SPACE_H_
