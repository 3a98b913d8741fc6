// Closed-form forward kinematics of a spherical module whose cables share
// platform points pairwise (§3.3.1a, 3.24-3.30): the 3-3 design and the
// built 6-3 design with separated base points (§6.3.1b, Fig. 6.2).
//
// A platform point P shared by cables a and b is the apex of the tetrahedron
// (O, B_a, B_b, P) with known edges |P| = |p^P|, l_a and l_b (3.24-3.26): at
// most two points, mirror images in the plane (O, B_a, B_b). Two such points
// fix R (3.27-3.30), so up to four candidates per pair of points, told apart
// by the remaining cable lengths and tension closure (CandidatePicker,
// fk_result.h).
#ifndef CDRA_CORE_FK_TETRAHEDRON_H_
#define CDRA_CORE_FK_TETRAHEDRON_H_

#include "cdra/core/fk_result.h"
#include "cdra/core/module.h"
#include "cdra/core/scalar.h"
#include "cdra/core/types.h"

namespace cdra::core {

// The platform points the closed form can use: each shared by two cables
// (a, b) whose base points are not in line with O.
struct TetrahedronPlan {
  int points = 0;
  int cable_a[kMaxCables / 2];
  int cable_b[kMaxCables / 2];
};

namespace internal {

// Cable i's platform point group: the first cable j <= i whose platform
// point coincides with p_i (to within rounding of the module's size).
template <typename T>
inline int PlatformGroup(const ModuleGeometry<T>& g, int i, const T& tol) {
  for (int j = 0; j < i; ++j) {
    if (Value((g.platform.col(i) - g.platform.col(j)).norm()) <= Value(tol)) {
      return j;
    }
  }
  return i;
}

// Among the cables of group `leader`, the pair whose base points span the
// largest triangle with O (best-conditioned trilateration). Returns false
// if the group has no pair with base points out of line with O.
template <typename T>
inline bool BestCablePair(const ModuleGeometry<T>& g, int leader, const T& tol,
                          int* a, int* b) {
  T best = RelTol<T>();
  bool found = false;
  for (int i = leader; i < g.cables(); ++i) {
    if (PlatformGroup(g, i, tol) != leader) continue;
    for (int j = i + 1; j < g.cables(); ++j) {
      if (PlatformGroup(g, j, tol) != leader) continue;
      const Vec3<T> bi = g.base.col(i);
      const Vec3<T> bj = g.base.col(j);
      const T s = bi.cross(bj).norm() / (bi.norm() * bj.norm());
      if (Value(s) > Value(best)) {
        best = s;
        *a = i;
        *b = j;
        found = true;
      }
    }
  }
  return found;
}

// Whether two platform points have non-parallel directions, so that they
// fix R (3.30).
template <typename T>
inline bool NotParallel(const Vec3<T>& u, const Vec3<T>& v) {
  return Value(u.normalized().cross(v.normalized()).norm()) >
         Value(RelTol<T>());
}

}  // namespace internal

// Finds the usable shared platform points (at most m / 2; coincidence is
// tolerance-based, so points read from a file with rounding still group).
// True if two of them are not parallel, i.e. the closed form applies.
template <typename T>
inline bool PlanTetrahedronFk(const ModuleGeometry<T>& g,
                              TetrahedronPlan* plan) {
  if (g.type != JointType::kSpherical) return false;
  const T tol = RelTol<T>() * (g.platform.cwiseAbs().maxCoeff() + T(1));
  plan->points = 0;
  for (int i = 0; i < g.cables(); ++i) {
    if (internal::PlatformGroup(g, i, tol) != i) continue;
    if (Value(g.platform.col(i).norm()) <= Value(tol)) continue;
    int& k = plan->points;
    if (internal::BestCablePair(g, i, tol, &plan->cable_a[k],
                                &plan->cable_b[k])) {
      ++k;
    }
  }
  for (int u = 0; u < plan->points; ++u) {
    for (int v = u + 1; v < plan->points; ++v) {
      if (internal::NotParallel<T>(g.platform.col(plan->cable_a[u]),
                                   g.platform.col(plan->cable_a[v]))) {
        return true;
      }
    }
  }
  return false;
}

template <typename T>
inline bool SupportsTetrahedronFk(const ModuleGeometry<T>& g) {
  TetrahedronPlan plan;
  return PlanTetrahedronFk(g, &plan);
}

// The apex P of the tetrahedron (O, B_a, B_b, P) with |P| = r, |P - b_a| =
// l_a, |P - b_b| = l_b (3.24-3.26). Subtracting the first sphere from the
// others gives b_a . P = d_a and b_b . P = d_b, so P = x +- h n with x in
// the plane of b_a and b_b and n its normal. Returns the number of points:
// 0 if the lengths violate the tetrahedron's triangle inequalities (beyond
// rounding), 1 for a flat tetrahedron, else 2.
template <typename T>
inline int Trilaterate(const Vec3<T>& ba, const Vec3<T>& bb, const T& r,
                       const T& la, const T& lb, Vec3<T> apex[2]) {
  using std::sqrt;
  const T da = (r * r + ba.squaredNorm() - la * la) / T(2);
  const T db = (r * r + bb.squaredNorm() - lb * lb) / T(2);
  const T gaa = ba.squaredNorm();
  const T gab = ba.dot(bb);
  const T gbb = bb.squaredNorm();
  const T det = gaa * gbb - gab * gab;  // |b_a x b_b|^2 > 0 (plan)
  const Vec3<T> x =
      ((gbb * da - gab * db) * ba + (gaa * db - gab * da) * bb) / det;
  const T h2 = r * r - x.squaredNorm();
  if (Value(h2) < -Value(RelTol<T>() * r * r)) return 0;
  const Vec3<T> n = ba.cross(bb) / sqrt(det);
  if (!(Value(h2) > 0)) {
    apex[0] = x;
    return 1;
  }
  const T h = sqrt(h2);
  apex[0] = x + h * n;
  apex[1] = x - h * n;
  return 2;
}

// R from two points (3.30), orthonormalised: R maps the orthonormal frame
// built from the unit vectors (u + v, u - v, their cross product) of the
// platform points onto the same frame of the measured points. (u + v) and
// (u - v) are orthogonal for any unit u, v, so R is a proper rotation even
// when noisy lengths change the angle between the points, and the error is
// shared by both points instead of loaded onto one.
template <typename T>
inline Mat3<T> SymmetricFrame(const Vec3<T>& p1, const Vec3<T>& p2) {
  const Vec3<T> u = p1.normalized();
  const Vec3<T> v = p2.normalized();
  Mat3<T> f;
  f.col(0) = (u + v).normalized();
  f.col(1) = (u - v).normalized();
  f.col(2) = f.col(0).cross(f.col(1));
  return f;
}

template <typename T>
inline Mat3<T> RotationFromTwoPoints(const Vec3<T>& P1, const Vec3<T>& P2,
                                     const Vec3<T>& p1, const Vec3<T>& p2) {
  return SymmetricFrame(P1, P2) * SymmetricFrame(p1, p2).transpose();
}

// The tetrahedron FK (3.24-3.30) with the candidate choice of fk_result.h.
// Every usable shared point is trilaterated and every non-parallel pair of
// them gives up to four candidates (3.30): the thesis uses one pair, but
// near a pose where a point lies in the plane of its two base points with
// O, its two apexes merge and length noise can leave it with none (or a
// poor one), while another pair is well conditioned; the residual over all
// cables picks the best. `plan` must come from PlanTetrahedronFk(g) (a
// controller plans once at start-up). kNoSolution if fewer than two points
// have an apex (inconsistent lengths).
template <typename T>
inline ModuleFkResult<T> SolveTetrahedronFk(const ModuleGeometry<T>& g,
                                            const TetrahedronPlan& plan,
                                            const CableVector<T>& lengths) {
  if (!ValidFkInput(g, lengths)) return FailedFk<T>(FkStatus::kBadInput);
  Vec3<T> apex[kMaxCables / 2][2];
  int count[kMaxCables / 2];
  for (int k = 0; k < plan.points; ++k) {
    const int a = plan.cable_a[k];
    const int b = plan.cable_b[k];
    count[k] =
        Trilaterate<T>(g.base.col(a), g.base.col(b), g.platform.col(a).norm(),
                       lengths(a), lengths(b), apex[k]);
  }
  CandidatePicker<T> picker(g, lengths);
  for (int u = 0; u < plan.points; ++u) {
    for (int v = u + 1; v < plan.points; ++v) {
      const Vec3<T> pu = g.platform.col(plan.cable_a[u]);
      const Vec3<T> pv = g.platform.col(plan.cable_a[v]);
      if (!internal::NotParallel(pu, pv)) continue;
      for (int i = 0; i < count[u]; ++i) {
        for (int j = 0; j < count[v]; ++j) {
          picker.Offer(RotationFromTwoPoints(apex[u][i], apex[v][j], pu, pv));
        }
      }
    }
  }
  return picker.Result();
}

// The same, planning first: kBadInput if the module has no plan.
template <typename T>
inline ModuleFkResult<T> SolveTetrahedronFk(const ModuleGeometry<T>& g,
                                            const CableVector<T>& lengths) {
  TetrahedronPlan plan;
  if (!PlanTetrahedronFk(g, &plan)) return FailedFk<T>(FkStatus::kBadInput);
  return SolveTetrahedronFk(g, plan, lengths);
}

}  // namespace cdra::core

#endif  // CDRA_CORE_FK_TETRAHEDRON_H_
