// The optimal cable tensions of the hybrid position-force law (§5.3.1): of
// all tensions T = A# D + N lambda that balance the wrench D (5.1, 4.6-4.8),
// the one closest to a target c (c = 0: the minimum-norm tensions the thesis
// asks for after (5.2); c = a level: the user-set lower level of §4.4) with
// every cable within [t_min, t_max]:
//
//   minimise 1/2 |T - c|^2  subject to  A T = D,  t_min <= T_i <= t_max.
//
// In lambda (r = m - n unknowns, at most 3 on a 6-cable 3-DOF module) this is
// a strictly convex QP with box rows. Solved exactly, not by rounds of a
// heuristic: a strictly convex QP in r unknowns has its optimum at a KKT
// point whose active rows can be taken linearly independent, so at most r
// (Caratheodory on the multipliers). An active set is the optimum when its
// KKT system gives a primal-feasible point, on the bounds it names, with
// multipliers of the right sign (unique: the objective is strictly convex in
// lambda); that check is the certificate, returned with the solution. The
// active set is found by, in order: the caller's warm start (the last step's
// set along a path), the dual active-set method of Goldfarb and Idnani (a
// few Givens updates of an r x r factorisation; its own KKT point is checked
// the same way), and, should that give up or its point fail the check,
// every assignment of at most r cables to a bound, fewest first (with m = 6,
// r = 3: 1 + 12 + 60 + 160 = 233 of them).
//
// Everything works on one factorisation per call: a Householder QR of A^T
// gives both A# D and an orthonormal null basis Z (A Z = 0, Z^T Z = I), in
// which the objective is 1/2 |lambda - lambda_0|^2: every KKT system is then
// a projection, solved by Gram-Schmidt on at most r rows of Z. Plain arrays
// of fixed capacity, no Eigen temporaries: a call is a few hundred flops.
#ifndef CDRA_CORE_TENSION_DISTRIBUTION_H_
#define CDRA_CORE_TENSION_DISTRIBUTION_H_

#include <cmath>

#include "cdra/core/null_space.h"
#include "cdra/core/scalar.h"
#include "cdra/core/types.h"

namespace cdra::core {

enum class TensionStatus {
  kOptimal,     // the certificate below holds
  kInfeasible,  // no tensions within [t_min, t_max] balance D at this pose
  kSingular,    // rank A < n: the pose is singular, no law applies
};

// Which bound a cable's tension sits on at the optimum.
enum class TensionBound : signed char { kLower = -1, kFree = 0, kUpper = 1 };

template <typename T>
struct TensionSolution {
  TensionStatus status = TensionStatus::kInfeasible;
  CableVector<T> tensions;  // N, m x 1 (valid when kOptimal)
  TensionBound bound[kMaxCables] = {};
  // KKT multipliers nu_i (N): (T - c) = A^T mu + sum_i nu_i e_i, nu_i >= 0
  // on a lower bound, <= 0 on an upper one, 0 for a free cable.
  CableVector<T> multipliers;
  int active = 0;  // cables on a bound
  // The certificate: the largest bound violation of any cable or distance of
  // a bound cable from its bound (N), and the largest multiplier of the wrong
  // sign, both <= the tolerance used (as is the stationarity residual).
  T max_violation = T(0);
  T max_wrong_sign = T(0);
};

namespace internal {

// The problem of one call in lambda: T = T_p + Z lambda with T_p = A# D (the
// particular solution of 4.6) and Z an orthonormal null basis of A (the
// homogeneous part of 4.8, 5.1), so that |T - c|^2 = |lambda - lambda_0|^2 +
// const with lambda_0 = Z^T (c - T_p). Cable i's bounds are the rows
// t_min <= T_p,i + z_i lambda <= t_max, z_i its row of Z.
template <typename T>
struct TensionProblem {
  int m = 0;
  int r = 0;
  T z[kMaxCables][kMaxCables];  // z[i][k]: row i of Z, m x r
  T tp[kMaxCables];             // T_p, m
  T lambda0[kMaxCables];        // lambda_0, r
  T t_min = T(0);
  T t_max = T(0);
  T tol = T(0);  // on bounds and multipliers (N)
};

// Fills `p` for the wrench D at the pose of A; false when rank A < n.
// Householder QR with column pivoting of A^T: A^T P = Q R, Q = [Q_1 Q_2]
// with Q_1 m x n. Then A# D = Q_1 R^-T P^T D (A A^T = P R^T R P^T) and
// Z = Q_2. Rank A < n when a remaining column's norm is below RelTol of A's
// largest row (NullSpace's row echelon form tests its pivots likewise).
//
// Here and below, kM and kR (kN) > 0 fix m and r (n) at compile time, for the
// prototype's modules (OptimalTensions picks them): the loops unroll, which
// halves the instructions of a call; 0 takes them from the input.
template <int kM = 0, int kN = 0, typename T>
bool MakeTensionProblem(const StructureMatrix<T>& A, const WrenchVector<T>& D,
                        T t_min, T t_max, const CableVector<T>& c,
                        TensionProblem<T>* p) {
  using std::abs;
  using std::sqrt;
  const int n = kN > 0 ? kN : static_cast<int>(A.rows());
  const int m = kM > 0 ? kM : static_cast<int>(A.cols());
  // h[k]: column k of A^T, becoming R above the diagonal and the Householder
  // vector of step k from the diagonal down.
  T h[3][kMaxCables];
  T diag[3];
  T beta[3];
  int perm[3];
  T largest = T(0);
  for (int k = 0; k < n; ++k) {
    perm[k] = k;
    T sum = T(0);
    for (int i = 0; i < m; ++i) {
      h[k][i] = A(k, i);
      sum += h[k][i] * h[k][i];
    }
    if (Value(sum) > Value(largest)) largest = sum;
  }
  const T rank_tol = RelTol<T>() * RelTol<T>() * largest;
  for (int k = 0; k < n; ++k) {
    int best = k;
    T best_norm2 = T(-1);
    for (int j = k; j < n; ++j) {
      T sum = T(0);
      for (int i = k; i < m; ++i) sum += h[j][i] * h[j][i];
      if (Value(sum) > Value(best_norm2)) best_norm2 = sum, best = j;
    }
    if (!(Value(best_norm2) > Value(rank_tol))) return false;
    if (best != k) {
      for (int i = 0; i < m; ++i) {
        const T t = h[k][i];
        h[k][i] = h[best][i];
        h[best][i] = t;
      }
      const int t = perm[k];
      perm[k] = perm[best];
      perm[best] = t;
    }
    // v = x - alpha e_k with alpha of the sign opposite to x_k (no
    // cancellation); H = I - beta v v^T, v^T v = 2 |x| (|x| + |x_k|).
    const T norm = sqrt(best_norm2);
    const T alpha = Value(h[k][k]) < T(0) ? norm : -norm;
    beta[k] = T(1) / (norm * (norm + abs(h[k][k])));
    h[k][k] -= alpha;
    diag[k] = alpha;
    for (int j = k + 1; j < n; ++j) {
      T dot = T(0);
      for (int i = k; i < m; ++i) dot += h[k][i] * h[j][i];
      dot *= beta[k];
      for (int i = k; i < m; ++i) h[j][i] -= dot * h[k][i];
    }
  }
  // X = Q [y, e_n, ..., e_{m-1}] with R^T y = P^T D (R_jk = h[k][j] for
  // j < k): its first column is T_p, the others Z. Q = H_0 ... H_{n-1}, one
  // reflection at a time on all r + 1 columns together (independent sums).
  const int r = m - n;
  T x[kMaxCables][kMaxCables + 1];  // x[i][col]
  for (int i = 0; i < m; ++i) {
    for (int col = 0; col <= r; ++col) x[i][col] = T(0);
  }
  for (int k = 0; k < n; ++k) {
    T sum = D(perm[k]);
    for (int j = 0; j < k; ++j) sum -= h[k][j] * x[j][0];
    x[k][0] = sum / diag[k];
  }
  for (int q = 0; q < r; ++q) x[n + q][q + 1] = T(1);
  for (int k = n - 1; k >= 0; --k) {
    T dot[kMaxCables + 1];
    for (int col = 0; col <= r; ++col) dot[col] = T(0);
    for (int i = k; i < m; ++i) {
      for (int col = 0; col <= r; ++col) dot[col] += h[k][i] * x[i][col];
    }
    for (int col = 0; col <= r; ++col) dot[col] *= beta[k];
    for (int i = k; i < m; ++i) {
      for (int col = 0; col <= r; ++col) x[i][col] -= dot[col] * h[k][i];
    }
  }
  p->m = m;
  p->r = r;
  for (int q = 0; q < r; ++q) p->lambda0[q] = T(0);
  for (int i = 0; i < m; ++i) {
    p->tp[i] = x[i][0];
    const T offset = c(i) - x[i][0];
    for (int q = 0; q < r; ++q) {
      p->z[i][q] = x[i][q + 1];
      p->lambda0[q] += x[i][q + 1] * offset;
    }
  }
  p->t_min = t_min;
  p->t_max = t_max;
  T tp_max = T(0);
  for (int i = 0; i < m; ++i) {
    if (Value(abs(p->tp[i])) > Value(tp_max)) tp_max = abs(p->tp[i]);
  }
  const T scale = t_max > T(1) ? t_max : T(1);
  p->tol = T(4) * RelTol<T>() * (scale + tp_max);
  return true;
}

// Advances `bound` to the next assignment with exactly `k` cables on a bound
// (base-3 counting over the m cables); false after the last.
inline bool NextAssignment(int m, int k, TensionBound* bound) {
  for (;;) {
    int i = 0;
    while (i < m && bound[i] == TensionBound::kUpper) {
      bound[i++] = TensionBound::kFree;
    }
    if (i == m) return false;
    bound[i] = bound[i] == TensionBound::kFree ? TensionBound::kLower
                                               : TensionBound::kUpper;
    int count = 0;
    for (int j = 0; j < m; ++j) count += bound[j] != TensionBound::kFree;
    if (count == k) return true;
  }
}

// A candidate optimum: lambda, the active set and the multipliers nu_i of
// the cables (as in TensionSolution: 0 on a free cable).
template <typename T>
struct KktPoint {
  T lambda[kMaxCables];
  T nu[kMaxCables];
  TensionBound bound[kMaxCables];
};

// The certificate: whether `x` is the optimum, checked, not trusted. Its
// KKT conditions in lambda: stationarity lambda - lambda_0 = sum_i nu_i z_i
// (Z^T of (T - c) = A^T mu + sum_i nu_i e_i), every cable within its bounds,
// the bound cables on them, and every nu_i of its bound's sign, all to the
// tolerance. If so, fills `s` (T = T_p + Z lambda).
template <int kM = 0, int kR = 0, typename T>
bool CheckKkt(const TensionProblem<T>& p, const KktPoint<T>& x,
              TensionSolution<T>* s) {
  using std::abs;
  const int m = kM > 0 ? kM : p.m;
  const int r = kR > 0 ? kR : p.r;
  T residual = T(0);
  for (int a = 0; a < r; ++a) {
    T sum = x.lambda[a] - p.lambda0[a];
    for (int i = 0; i < m; ++i) sum -= x.nu[i] * p.z[i][a];
    if (Value(abs(sum)) > Value(residual)) residual = abs(sum);
  }
  T violation = T(0);
  T wrong_sign = T(0);
  T t[kMaxCables];
  int active = 0;
  for (int i = 0; i < m; ++i) {
    T sum = p.tp[i];
    for (int a = 0; a < r; ++a) sum += p.z[i][a] * x.lambda[a];
    t[i] = sum;
    T off = T(0);    // outside the bounds, or off the bound it is on
    T wrong = T(0);  // nu_i of the wrong sign
    switch (x.bound[i]) {
      case TensionBound::kFree:
        off = p.t_min - t[i] > t[i] - p.t_max ? p.t_min - t[i] : t[i] - p.t_max;
        wrong = abs(x.nu[i]);
        break;
      case TensionBound::kLower:
        off = abs(t[i] - p.t_min);
        wrong = -x.nu[i];
        ++active;
        break;
      case TensionBound::kUpper:
        off = abs(t[i] - p.t_max);
        wrong = x.nu[i];
        ++active;
        break;
    }
    if (Value(off) > Value(violation)) violation = off;
    if (Value(wrong) > Value(wrong_sign)) wrong_sign = wrong;
  }
  if (!(Value(residual) <= Value(p.tol) && Value(violation) <= Value(p.tol) &&
        Value(wrong_sign) <= Value(p.tol))) {
    return false;
  }
  s->status = TensionStatus::kOptimal;
  s->tensions.resize(m);
  s->multipliers.resize(m);
  for (int i = 0; i < m; ++i) {
    s->tensions(i) = t[i];
    s->multipliers(i) = x.bound[i] == TensionBound::kFree ? T(0) : x.nu[i];
    s->bound[i] = x.bound[i];
  }
  s->active = active;
  s->max_violation = violation;
  s->max_wrong_sign = wrong_sign;
  return true;
}

// The KKT point of the active set `bound`, into `x`: the projection of
// lambda_0 onto the rows S of the bound cables, z_i lambda = b_i (b_i =
// bound - T_p,i):
//   lambda = lambda_0 + Z_S^T nu,  Z_S Z_S^T nu = b_S - Z_S lambda_0,
// solved through Z_S^T = Q R (Gram-Schmidt, reorthogonalised once: Q is
// orthonormal to rounding, so lambda = lambda_0 + Q R^-T (b_S - Z_S lambda_0)
// meets its rows to rounding however close they are to dependent). False
// when the rows are dependent to RelTol (or more than r).
template <int kM = 0, int kR = 0, typename T>
bool SolveActiveSet(const TensionProblem<T>& p, const TensionBound* bound,
                    KktPoint<T>* x) {
  using std::sqrt;
  const int m = kM > 0 ? kM : p.m;
  const int r = kR > 0 ? kR : p.r;
  int rows[kMaxCables] = {};
  int k = 0;
  for (int i = 0; i < m; ++i) {
    x->bound[i] = bound[i];
    x->nu[i] = T(0);
    if (bound[i] != TensionBound::kFree) rows[k++] = i;
  }
  if (k > r) return false;       // more than r rows of Z are dependent
  T q[kMaxCables][kMaxCables];   // q[j]: column j of Q, r x k
  T rr[kMaxCables][kMaxCables];  // rr[l][j] = R_lj, upper triangular
  T w[kMaxCables];               // R^-T (b_S - Z_S lambda_0)
  for (int j = 0; j < k; ++j) {
    const T* zj = p.z[rows[j]];
    T norm2 = T(0);
    for (int a = 0; a < r; ++a) {
      q[j][a] = zj[a];
      norm2 += zj[a] * zj[a];
    }
    for (int l = 0; l < j; ++l) rr[l][j] = T(0);
    for (int pass = 0; pass < 2; ++pass) {
      for (int l = 0; l < j; ++l) {
        T dot = T(0);
        for (int a = 0; a < r; ++a) dot += q[l][a] * q[j][a];
        rr[l][j] += dot;
        for (int a = 0; a < r; ++a) q[j][a] -= dot * q[l][a];
      }
    }
    T left2 = T(0);
    for (int a = 0; a < r; ++a) left2 += q[j][a] * q[j][a];
    if (!(Value(left2) > Value(RelTol<T>() * RelTol<T>() * norm2))) {
      return false;
    }
    const T left = sqrt(left2);
    rr[j][j] = left;
    for (int a = 0; a < r; ++a) q[j][a] /= left;
    const int i = rows[j];
    T rhs = (bound[i] == TensionBound::kLower ? p.t_min : p.t_max) - p.tp[i];
    for (int a = 0; a < r; ++a) rhs -= zj[a] * p.lambda0[a];
    for (int l = 0; l < j; ++l) rhs -= rr[l][j] * w[l];
    w[j] = rhs / left;
  }
  for (int a = 0; a < r; ++a) {
    T sum = p.lambda0[a];
    for (int j = 0; j < k; ++j) sum += q[j][a] * w[j];
    x->lambda[a] = sum;
  }
  T nu[kMaxCables] = {};  // R nu = w
  for (int j = k - 1; j >= 0; --j) {
    T sum = w[j];
    for (int l = j + 1; l < k; ++l) sum -= rr[j][l] * nu[l];
    nu[j] = sum / rr[j][j];
  }
  for (int j = 0; j < k; ++j) x->nu[rows[j]] = nu[j];
  return true;
}

// Whether the active set `bound` gives the certified optimum (its KKT point
// passes CheckKkt); if so, fills `s`.
template <int kM = 0, int kR = 0, typename T>
bool CertifyActiveSet(const TensionProblem<T>& p, const TensionBound* bound,
                      TensionSolution<T>* s) {
  KktPoint<T> x;
  return SolveActiveSet<kM, kR>(p, bound, &x) && CheckKkt<kM, kR>(p, x, s);
}

// Every assignment of at most r cables to a bound, fewest first, until one
// certifies (kOptimal in `s`); none: `s` stays kInfeasible. Exhaustive, so
// the reference the dual method is tested against, and its fallback.
template <int kM = 0, int kR = 0, typename T>
void EnumerateActiveSets(const TensionProblem<T>& p, TensionSolution<T>* s) {
  TensionBound bound[kMaxCables];
  for (int k = 0; k <= p.r && k <= p.m; ++k) {
    for (int i = 0; i < p.m; ++i) bound[i] = TensionBound::kFree;
    for (int i = 0; i < k; ++i) bound[i] = TensionBound::kLower;
    // The first assignment with k bounds is cables 0..k-1 at their lower
    // bound; NextAssignment walks the rest.
    bool more = true;
    while (more) {
      if (CertifyActiveSet<kM, kR>(p, bound, s)) return;
      more = k > 0 && NextAssignment(p.m, k, bound);
    }
  }
}

// Row j of the dual method: j < m is cable j's lower bound (a = z_j, b =
// t_min - T_p,j), m + j its upper bound (a = -z_j, b = T_p,j - t_max), met
// when a lambda >= b.
template <typename T>
T RowB(const TensionProblem<T>& p, int j) {
  return j < p.m ? p.t_min - p.tp[j] : p.tp[j - p.m] - p.t_max;
}
template <typename T>
T RowA(const TensionProblem<T>& p, int j, int a) {
  return j < p.m ? p.z[j][a] : -p.z[j - p.m][a];
}

// Whether the rows `rows` with the weights `y` (>= 0) prove that no lambda
// meets every row to within the tolerance (Farkas): for lambda meeting them,
// 0 <= sum_j y_j (a_j lambda - b_j + tol) = rho lambda - margin + tol sum y
// with rho = sum_j y_j a_j and margin = sum_j y_j b_j. A lambda of tensions
// within the bounds has |lambda| = |T - T_p| <= |T| <= sqrt(m) max |t| (T_p
// is orthogonal to Z), so rho lambda <= |rho|_1 m max |t|; a margin above
// that plus tol sum y leaves no such lambda. So rho need not vanish, only be
// small against the margin: checked, not trusted.
template <typename T>
bool FarkasCertifies(const TensionProblem<T>& p, const int* rows, const T* y,
                     int count) {
  using std::abs;
  T margin = T(0);
  T weight = T(0);
  T rho1 = T(0);
  for (int j = 0; j < count; ++j) {
    if (Value(y[j]) < T(0)) return false;
    margin += y[j] * RowB(p, rows[j]);
    weight += y[j];
  }
  for (int a = 0; a < p.r; ++a) {
    T sum = T(0);
    for (int j = 0; j < count; ++j) sum += y[j] * RowA(p, rows[j], a);
    rho1 += abs(sum);
  }
  const T t_abs = abs(p.t_min) > abs(p.t_max) ? abs(p.t_min) : abs(p.t_max);
  return Value(margin) > Value(p.tol * weight + rho1 * T(p.m) * t_abs);
}

// The dual active-set method of Goldfarb and Idnani (1983), the one quadprog
// uses, on the lambda form, where the Hessian is I: minimise
// 1/2 |lambda - lambda_0|^2 subject to the 2m rows a_j lambda >= b_j. It
// starts at the unconstrained minimum lambda_0 and adds the most violated
// row, keeping the multipliers u of the active rows non-negative (dropping
// a row whose multiplier would go negative), until no row is violated by
// more than the tolerance. It keeps J^T C = [R; 0] with J r x r orthogonal
// and C the active rows as columns, updated by Givens rotations as rows
// come and go: the step of lambda is the part of a_p in J's last r - q
// columns, that of u is R^-1 times the rest. Its answer is a KKT point
// (lambda - lambda_0 = C u: nu_i = u_j on cable i's lower bound, -u_j on its
// upper one), which the caller checks (CheckKkt) like any other. Returns
// kOptimal with `x` set; kInfeasible when the entering row cannot be met with
// the active ones and FarkasCertifies says so (a_p = sum_j v_j a_j with every
// v_j <= 0, so y = (1, -v)); or kSingular when it gives up (an iteration cap,
// or a certificate too weak to check): the caller then enumerates.
template <int kM = 0, int kR = 0, typename T>
TensionStatus DualActiveSet(const TensionProblem<T>& p, KktPoint<T>* x) {
  using std::sqrt;
  const int m = kM > 0 ? kM : p.m;
  const int r = kR > 0 ? kR : p.r;
  T lambda[kMaxCables];
  T j_mat[kMaxCables][kMaxCables];  // j_mat[col][a]: column col of J
  T rr[kMaxCables][kMaxCables];     // rr[col][l] = R_l,col
  for (int a = 0; a < r; ++a) {
    lambda[a] = p.lambda0[a];
    for (int b = 0; b < r; ++b) j_mat[a][b] = T(a == b);
  }
  int active[kMaxCables];
  T u[kMaxCables];
  int q = 0;
  // The Givens rotation of entries i0 < i1 that zeroes v[i1] into v[i0],
  // applied along to J's columns i0, i1 (J^T C stays [R; 0]) and to rows
  // i0, i1 of R's columns first..last-1.
  auto rotate = [&](T* v, int i0, int i1, int first, int last) {
    const T h = sqrt(v[i0] * v[i0] + v[i1] * v[i1]);
    if (!(Value(h) > T(0))) return;
    const T cs = v[i0] / h;
    const T sn = v[i1] / h;
    v[i0] = h;
    v[i1] = T(0);
    for (int a = 0; a < r; ++a) {
      const T x0 = j_mat[i0][a];
      const T x1 = j_mat[i1][a];
      j_mat[i0][a] = cs * x0 + sn * x1;
      j_mat[i1][a] = -sn * x0 + cs * x1;
    }
    for (int col = first; col < last; ++col) {
      const T x0 = rr[col][i0];
      const T x1 = rr[col][i1];
      rr[col][i0] = cs * x0 + sn * x1;
      rr[col][i1] = -sn * x0 + cs * x1;
    }
  };
  T t[kMaxCables];  // T_p + Z lambda
  int steps = 0;
  for (;;) {
    // The most violated row.
    for (int i = 0; i < m; ++i) {
      T sum = p.tp[i];
      for (int a = 0; a < r; ++a) sum += p.z[i][a] * lambda[a];
      t[i] = sum;
    }
    int pr = -1;
    T worst = -p.tol;
    for (int i = 0; i < m; ++i) {
      const T below = t[i] - p.t_min;
      const T above = p.t_max - t[i];
      if (Value(below) < Value(worst)) worst = below, pr = i;
      if (Value(above) < Value(worst)) worst = above, pr = m + i;
    }
    if (pr < 0) {
      for (int a = 0; a < r; ++a) x->lambda[a] = lambda[a];
      for (int i = 0; i < m; ++i) {
        x->bound[i] = TensionBound::kFree;
        x->nu[i] = T(0);
      }
      for (int j = 0; j < q; ++j) {
        const bool lower = active[j] < m;
        const int i = lower ? active[j] : active[j] - m;
        x->bound[i] = lower ? TensionBound::kLower : TensionBound::kUpper;
        x->nu[i] += lower ? u[j] : -u[j];
      }
      return TensionStatus::kOptimal;
    }
    T slack = worst;  // a_p lambda - b_p < 0
    T ap[kMaxCables];
    T ap2 = T(0);
    for (int a = 0; a < r; ++a) {
      ap[a] = pr < m ? p.z[pr][a] : -p.z[pr - m][a];
      ap2 += ap[a] * ap[a];
    }
    T up = T(0);  // the multiplier of row p as it enters
    for (;;) {
      if (++steps > 8 * kMaxCables) return TensionStatus::kSingular;
      T d[kMaxCables];  // J^T a_p
      for (int col = 0; col < r; ++col) {
        T sum = T(0);
        for (int a = 0; a < r; ++a) sum += j_mat[col][a] * ap[a];
        d[col] = sum;
      }
      T v[kMaxCables];  // R^-1 d_1: a_p = C v + z
      for (int l = q - 1; l >= 0; --l) {
        T sum = d[l];
        for (int col = l + 1; col < q; ++col) sum -= rr[col][l] * v[col];
        v[l] = sum / rr[l][l];
      }
      T dz = T(0);  // |z|^2 = a_p z, z = J_2 d_2
      for (int col = q; col < r; ++col) dz += d[col] * d[col];
      // z = 0 (a_p in the span of the active rows): always so with r of
      // them, else when |z|^2 = a_p z is below 10 RelTol |a_p|^2 (a step
      // -slack / |z|^2 along a z that small would be mostly rounding).
      const bool primal = q < r && Value(dz) > Value(T(10) * RelTol<T>() * ap2);
      // The partial step: the first active multiplier to reach zero.
      int blocking = -1;
      T t1 = T(0);
      for (int j = 0; j < q; ++j) {
        if (!(Value(v[j]) > T(0))) continue;
        const T step = u[j] / v[j];
        if (blocking < 0 || Value(step) < Value(t1)) t1 = step, blocking = j;
      }
      if (!primal && blocking < 0) {
        int rows[kMaxCables + 1];
        T y[kMaxCables + 1];
        rows[0] = pr;
        y[0] = T(1);
        for (int j = 0; j < q; ++j) rows[j + 1] = active[j], y[j + 1] = -v[j];
        return FarkasCertifies(p, rows, y, q + 1) ? TensionStatus::kInfeasible
                                                  : TensionStatus::kSingular;
      }
      const T t2 = primal ? -slack / dz : T(0);
      const bool full = primal && (blocking < 0 || Value(t2) <= Value(t1));
      const T step = full ? t2 : t1;
      if (primal) {
        // lambda += step z; the slack of row p grows by step |z|^2.
        for (int a = 0; a < r; ++a) {
          T za = T(0);
          for (int col = q; col < r; ++col) za += j_mat[col][a] * d[col];
          lambda[a] += step * za;
        }
        slack += step * dz;
      }
      for (int j = 0; j < q; ++j) u[j] -= step * v[j];
      up += step;
      if (full) {
        // Rotate d's tail into d[q], J along: R gains the column d[0..q].
        for (int col = q + 1; col < r; ++col) rotate(d, q, col, 0, 0);
        for (int l = 0; l <= q; ++l) rr[q][l] = d[l];
        active[q] = pr;
        u[q++] = up;
        break;
      }
      // Drop the blocking row: R loses that column and is upper Hessenberg
      // from there; Givens rotations restore it, J along.
      for (int col = blocking; col + 1 < q; ++col) {
        for (int l = 0; l < q; ++l) rr[col][l] = rr[col + 1][l];
        active[col] = active[col + 1];
        u[col] = u[col + 1];
      }
      --q;
      for (int col = blocking; col < q; ++col) {
        rotate(rr[col], col, col + 1, col + 1, q);
      }
    }
  }
}

// OptimalTensions (below) at compile-time sizes kM, kN (0: run time).
template <int kM, int kN, typename T>
TensionSolution<T> SolveTensions(const StructureMatrix<T>& A,
                                 const WrenchVector<T>& D, T t_min, T t_max,
                                 const CableVector<T>& target,
                                 const TensionBound* warm_start) {
  constexpr int kR = kM > 0 ? kM - kN : 0;
  TensionSolution<T> s;
  const int m = static_cast<int>(A.cols());
  s.tensions = CableVector<T>::Zero(m);
  s.multipliers = CableVector<T>::Zero(m);
  TensionProblem<T> p;
  if (!MakeTensionProblem<kM, kN>(A, D, t_min, t_max, target, &p)) {
    s.status = TensionStatus::kSingular;
    return s;
  }
  if (warm_start != nullptr && CertifyActiveSet<kM, kR>(p, warm_start, &s)) {
    return s;
  }
  KktPoint<T> x;
  const TensionStatus dual = DualActiveSet<kM, kR>(p, &x);
  if (dual == TensionStatus::kInfeasible) {
    s.status = TensionStatus::kInfeasible;
    return s;
  }
  if (dual == TensionStatus::kOptimal && CheckKkt<kM, kR>(p, x, &s)) return s;
  // The dual method gave up, or its point did not check (rounding).
  EnumerateActiveSets<kM, kR>(p, &s);
  return s;
}

}  // namespace internal

// The optimal tensions for the wrench D at the pose of A (see the top of this
// file). `target` is c, m x 1. `warm_start`, when given, is an active set to
// try first (m entries: the `bound` of the previous solution along a path,
// whose optimum moves little from step to step); the answer is the same
// with or without it, only found sooner. The prototype's modules (6 cables
// on 3 DOF, 2 on 1) run at compile-time sizes, any other at run-time ones.
template <typename T>
TensionSolution<T> OptimalTensions(const StructureMatrix<T>& A,
                                   const WrenchVector<T>& D, T t_min, T t_max,
                                   const CableVector<T>& target,
                                   const TensionBound* warm_start = nullptr) {
  if (A.rows() == 3 && A.cols() == 6) {
    return internal::SolveTensions<6, 3>(A, D, t_min, t_max, target,
                                         warm_start);
  }
  if (A.rows() == 1 && A.cols() == 2) {
    return internal::SolveTensions<2, 1>(A, D, t_min, t_max, target,
                                         warm_start);
  }
  return internal::SolveTensions<0, 0>(A, D, t_min, t_max, target, warm_start);
}

// The minimum-norm tensions of §5.3.1 (c = 0).
template <typename T>
TensionSolution<T> MinimumNormTensions(
    const StructureMatrix<T>& A, const WrenchVector<T>& D, T t_min, T t_max,
    const TensionBound* warm_start = nullptr) {
  return OptimalTensions(A, D, t_min, t_max,
                         CableVector<T>::Zero(A.cols()).eval(), warm_start);
}

}  // namespace cdra::core

#endif  // CDRA_CORE_TENSION_DISTRIBUTION_H_
