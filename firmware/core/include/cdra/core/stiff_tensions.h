// The tensions for a stiffness target: the option of the hybrid law's
// optimiser that §5.3.1 names ("a means to optimize the cable tension based
// on the stiffness requirements of the tool-tip") with the stiffness of
// §4.4. With the tension term of (4.11) kept, cable i is a spring of
// k_i = (k' + t_i) / l_i, so the module's stiffness
// K(T) = A diag((k' + t_i) / l_i) A^T rises with the tensions, and the
// option asks for lambda_min(K) >= k_target (N mm/rad) in every direction.
//
// The tensions are the minimum-norm optimum (tension_distribution.h) with
// every cable at a lower level c or above, and the option finds the lowest
// c in [c0, t_max] whose optimum reaches the target: by bisection, since the
// optimum is feasible up to some level and infeasible beyond, and its
// stiffness rises with c (without a load exactly: the problem is then
// homogeneous, the optimum at c is c times the one at 1; with one nearly).
// Where even the highest feasible level falls short, that level's optimum
// is returned as the stiffest on offer, marked as missing the target.
//
// How much the tensions can give: t_i / k' is under 0.5 % for the cables
// of §5.2.1 (k' = 5e4 N, t <= 250 N), so with them the target is met or
// not by the geometry alone; a soft cable (a small k', 0x2030 sub 6) is
// where the tensions matter.
#ifndef CDRA_CORE_STIFF_TENSIONS_H_
#define CDRA_CORE_STIFF_TENSIONS_H_

#include "cdra/core/scalar.h"
#include "cdra/core/stiffness.h"
#include "cdra/core/tension_distribution.h"
#include "cdra/core/types.h"

namespace cdra::core {

template <typename T>
struct StiffTensions {
  TensionSolution<T> solution;  // the optimum at `level`
  T level = T(0);               // the lower level it was found at (N)
  // lambda_min(K) at the solution (N mm/rad); 0 when infeasible.
  typename ScalarTraits<T>::Real stiffness = 0;
  bool target_met = false;
};

namespace internal {

template <typename T>
StiffTensions<T> StiffnessAtLevel(const StructureMatrix<T>& A,
                                  const WrenchVector<T>& D,
                                  const CableVector<T>& lengths,
                                  const T& k_prime, const T& level,
                                  const T& t_max) {
  StiffTensions<T> s;
  s.level = level;
  s.solution = MinimumNormTensions(A, D, level, t_max);
  if (s.solution.status == TensionStatus::kOptimal) {
    s.stiffness =
        MinimumStiffness(Stiffness(A, lengths, k_prime, s.solution.tensions));
  }
  return s;
}

}  // namespace internal

// The optimum for the stiffness target `target` (N mm/rad; 0: none, the
// optimum at c0): `iterations` halvings of [c0, t_max] (12: within 0.06 N
// for the default range).
template <typename T>
StiffTensions<T> TensionsForStiffness(const StructureMatrix<T>& A,
                                      const WrenchVector<T>& D,
                                      const CableVector<T>& lengths,
                                      const T& k_prime, const T& c0,
                                      const T& t_max, const T& target,
                                      int iterations = 12) {
  using internal::StiffnessAtLevel;
  StiffTensions<T> best = StiffnessAtLevel(A, D, lengths, k_prime, c0, t_max);
  const bool feasible = best.solution.status == TensionStatus::kOptimal;
  best.target_met = feasible && best.stiffness >= Value(target);
  if (!feasible || best.target_met) return best;
  // Invariant: the optimum at lo is feasible and short of the target; at
  // hi it is infeasible or meets it.
  T lo = c0;
  T hi = t_max;
  StiffTensions<T> at_hi = StiffnessAtLevel(A, D, lengths, k_prime, hi, t_max);
  for (int k = 0; k < iterations; ++k) {
    const T mid = (lo + hi) / T(2);
    StiffTensions<T> s = StiffnessAtLevel(A, D, lengths, k_prime, mid, t_max);
    const bool ok = s.solution.status == TensionStatus::kOptimal;
    if (ok && s.stiffness < Value(target)) {
      lo = mid;
      best = s;
    } else {
      hi = mid;
      at_hi = s;
    }
  }
  if (at_hi.solution.status == TensionStatus::kOptimal &&
      at_hi.stiffness >= Value(target)) {
    at_hi.target_met = true;
    return at_hi;
  }
  return best;  // the stiffest feasible optimum found, short of the target
}

}  // namespace cdra::core

#endif  // CDRA_CORE_STIFF_TENSIONS_H_
