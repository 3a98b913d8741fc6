// Which n of a module's m cables the hybrid position-force law (§5.3.1)
// keeps under position control; the other m - n are under tension control.
//
// (5.2) gives the position cables' tensions from the force cables' through
// N_force^-1, so the choice must keep N_force (the force cables' rows of the
// null-space basis N, (5.1)) well conditioned: the thesis warns that a bad
// choice makes it singular. Its conditioning is measured here independent of
// the basis: with N orthonormal (N^T N = I, so that N N^T = I - A# A), the
// smallest singular value s of N_force is in [0, 1], 0 where (5.2) has no
// solution and 1 where the force cables alone span the whole null space. As
// N_force^T N_force = I - N_pos^T N_pos, s^2 = 1 - (largest eigenvalue of
// the position rows' block of N N^T) = the smallest eigenvalue of the
// position block of A# A = A_pos^T (A A^T)^-1 A_pos, an n x n matrix (n <= 3)
// of the position cables' columns A_pos of A. It is also the smallest
// singular value of (A A^T)^-1/2 A_pos: the n position cables must span the
// module's wrench space (and its motion space, J = -A^T, (4.2)) on their own,
// which is what fixing the pose by n lengths needs.
//
// The choice maximises s over the C(m, n) subsets (20 on a 6-cable 3-DOF
// module). As the pose moves, two subsets can swap places many times; a
// switch restarts the loops of the cables that change kind, so the current
// choice is kept while its s is at least kPositionCableHysteresis of the
// best one's.
#ifndef CDRA_CORE_POSITION_CABLES_H_
#define CDRA_CORE_POSITION_CABLES_H_

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cstdint>

#include "cdra/core/scalar.h"
#include "cdra/core/types.h"

namespace cdra::core {

// Keep the current choice while its conditioning is at least this fraction
// of the best subset's.
inline constexpr double kPositionCableHysteresis = 0.8;

// Bit i set: cable i is under position control.
using CableMask = uint8_t;
static_assert(kMaxCables <= 8, "a CableMask holds one bit per cable");

inline int CountCables(CableMask mask) {
  int count = 0;
  for (; mask != 0; mask &= static_cast<CableMask>(mask - 1)) ++count;
  return count;
}

// Every one of m cables.
inline CableMask AllCables(int m) {
  return static_cast<CableMask>((1u << m) - 1u);
}

// s above for the position cables `mask` (n of A's m columns), or 0 when A
// has rank < n. A is n x m.
template <typename T>
T PositionConditioning(const StructureMatrix<T>& A, CableMask mask) {
  using Square =
      Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(A.cols());
  if (CountCables(mask) != n) return T(0);
  Square a_pos(n, n);
  for (int i = 0, j = 0; i < m; ++i) {
    if (mask & (1u << i)) a_pos.col(j++) = A.col(i);
  }
  const Square aat = A.lazyProduct(A.transpose());
  const Eigen::LDLT<Square> ldlt(aat);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > T(0))) {
    return T(0);
  }
  Square solved(n, n);
  for (int k = 0; k < n; ++k) {
    const JointVector<T> column = a_pos.col(k);
    const JointVector<T> x = ldlt.solve(column);
    solved.col(k) = x;
  }
  const Square gram = a_pos.transpose().lazyProduct(solved);
  const Eigen::SelfAdjointEigenSolver<Square> eig(gram, Eigen::EigenvaluesOnly);
  const T smallest = eig.eigenvalues()(0);
  using std::sqrt;
  return smallest > T(0) ? sqrt(smallest) : T(0);
}

// The cable rates a rigid platform's motion gives every cable, from the
// measured rates of the position cables `mask` alone: with l_dot = J omega
// and J = -A^T (4.2), the position rows give omega = J_pos^-1 l_dot_pos, so
// l_dot = A^T A_pos^-T l_dot_pos (the position cables' own rates come back
// unchanged). For the force cables this is -(N_pos N_force^-1)^T l_dot_pos:
// the kinematic dual of the static map (5.2). All zeros when A_pos is
// singular (conditioning 0: the choice fixes no pose).
template <typename T>
CableVector<T> ImpliedCableRates(const StructureMatrix<T>& A, CableMask mask,
                                 const CableVector<T>& rate) {
  using Square =
      Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor, 3, 3>;
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(A.cols());
  CableVector<T> implied = CableVector<T>::Zero(m);
  if (CountCables(mask) != n) return implied;
  Square a_pos_t(n, n);
  JointVector<T> rate_pos(n);
  for (int i = 0, j = 0; i < m; ++i) {
    if (mask & (1u << i)) {
      a_pos_t.row(j) = A.col(i).transpose();
      rate_pos(j++) = rate(i);
    }
  }
  const Eigen::FullPivLU<Square> lu(a_pos_t);
  if (!lu.isInvertible()) return implied;
  const JointVector<T> x = lu.solve(rate_pos);
  implied = A.transpose() * x;
  return implied;
}

// The force cables' share of a moment the position cables `mask` could not
// exert (their commands clipped at a tension bound): the minimum-norm
// least-squares delta over the force cables with A_force delta = W, zeros on
// the position cables. With m - n = n force cables (the 6-on-3 and 2-on-1
// modules) A_force is square and, for a choice with N_force well
// conditioned, invertible: the force cables exert W exactly. All zeros when
// A_force has no rank.
template <typename T>
CableVector<T> ForceCableShares(const StructureMatrix<T>& A, CableMask mask,
                                const JointVector<T>& w) {
  using Block = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic,
                              Eigen::ColMajor, 3, kMaxCables>;
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(A.cols());
  CableVector<T> share = CableVector<T>::Zero(m);
  const int k = m - CountCables(mask);
  if (k <= 0) return share;
  Block a_force(n, k);
  for (int i = 0, j = 0; i < m; ++i) {
    if (!(mask & (1u << i))) a_force.col(j++) = A.col(i);
  }
  const Eigen::JacobiSVD<Block, Eigen::FullPivHouseholderQRPreconditioner> svd(
      a_force, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.rank() == 0) return share;
  const CableVector<T> x = svd.solve(w);
  for (int i = 0, j = 0; i < m; ++i) {
    if (!(mask & (1u << i))) share(i) = x(j++);
  }
  return share;
}

struct PositionCableChoice {
  CableMask mask = 0;  // the position cables
  double conditioning = 0.0;
};

// The best conditioned choice at A (ties to the lowest mask).
template <typename T>
PositionCableChoice BestPositionCables(const StructureMatrix<T>& A) {
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(A.cols());
  PositionCableChoice best;
  for (unsigned mask = 1; mask < (1u << m); ++mask) {
    const CableMask subset = static_cast<CableMask>(mask);
    if (CountCables(subset) != n) continue;
    const double s =
        static_cast<double>(Value(PositionConditioning(A, subset)));
    if (s > best.conditioning) best = {subset, s};
  }
  return best;
}

// The choice, kept from call to call with hysteresis.
class PositionCableSelector {
 public:
  // Forgets the current choice (a new module or mode): the next Update takes
  // the best.
  void Reset() { current_ = PositionCableChoice{}; }

  // The choice at A: the current one while its conditioning is at least
  // kPositionCableHysteresis of the best's, else the best.
  template <typename T>
  const PositionCableChoice& Update(const StructureMatrix<T>& A) {
    const PositionCableChoice best = BestPositionCables(A);
    const double kept =
        current_.mask == 0 ? 0.0
                           : static_cast<double>(
                                 Value(PositionConditioning(A, current_.mask)));
    if (current_.mask != 0 && kept > 0.0 &&
        kept >= kPositionCableHysteresis * best.conditioning) {
      current_.conditioning = kept;
    } else {
      current_ = best;
    }
    return current_;
  }
  const PositionCableChoice& current() const { return current_; }

 private:
  PositionCableChoice current_;
};

}  // namespace cdra::core

#endif  // CDRA_CORE_POSITION_CABLES_H_
