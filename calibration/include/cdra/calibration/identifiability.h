// Which parameters a calibration's measurements determine: the singular
// values of the identification Jacobian, its rank and the directions it
// cannot see (the gauge, docs/calibration.md, and any the poses leave weak).
//
// The per-pose unknowns (orientations) are eliminated first: the Jacobian
// of the global parameters is projected onto the orthogonal complement of
// the pose columns, J~ = (I - J_r J_r^+) J_g, so its singular values say
// what the lengths tell about the geometry once every pose is fitted (the
// Schur complement J~^T J~ is the geometry's information).
#ifndef CDRA_CALIBRATION_IDENTIFIABILITY_H_
#define CDRA_CALIBRATION_IDENTIFIABILITY_H_

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <vector>

namespace cdra::calibration {

// Singular values below this fraction of the largest count as zero.
inline constexpr double kRankTolerance = 1e-8;

struct Identifiability {
  Eigen::VectorXd singular_values;  // of J~, descending
  int rank = 0;                     // of J~
  int parameters = 0;               // columns of J~
  Eigen::MatrixXd null_directions;  // unit columns spanning J~'s null space
  int full_rank = 0;                // rank of [J_g J_r]: all unknowns
  std::vector<double> residuals;    // the data residuals, mm
};

namespace internal {

inline Eigen::MatrixXd Dense(const ceres::CRSMatrix& crs) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) {
      d(r, crs.cols[k]) = crs.values[k];
    }
  }
  return d;
}

inline int Rank(const Eigen::VectorXd& s) {
  if (s.size() == 0 || s(0) == 0.0) return 0;
  int r = 0;
  while (r < s.size() && s(r) > kRankTolerance * s(0)) ++r;
  return r;
}

// The identifiability of `global` from the residual blocks `data` of
// `problem`, with the non-constant blocks `eliminated` (poses) eliminated.
// Jacobians in the blocks' tangent spaces, loss functions not applied.
inline Identifiability ReducedIdentifiability(
    ceres::Problem* problem, const std::vector<ceres::ResidualBlockId>& data,
    const std::vector<double*>& global,
    const std::vector<double*>& eliminated) {
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = global;
  eval.parameter_blocks.insert(eval.parameter_blocks.end(), eliminated.begin(),
                               eliminated.end());
  eval.residual_blocks = data;
  eval.apply_loss_function = false;
  double cost = 0.0;
  Identifiability out;
  ceres::CRSMatrix crs;
  problem->Evaluate(eval, &cost, &out.residuals, nullptr, &crs);
  const Eigen::MatrixXd j = Dense(crs);
  int p = 0;
  for (double* b : global) p += problem->ParameterBlockTangentSize(b);
  out.parameters = p;
  const Eigen::MatrixXd jg = j.leftCols(p);
  const Eigen::MatrixXd jr = j.rightCols(j.cols() - p);
  Eigen::MatrixXd reduced = jg;
  int pose_rank = 0;
  if (jr.cols() > 0) {
    Eigen::JacobiSVD<Eigen::MatrixXd> svd_r(jr, Eigen::ComputeThinU);
    pose_rank = Rank(svd_r.singularValues());
    const Eigen::MatrixXd u = svd_r.matrixU().leftCols(pose_rank);
    reduced = jg - u * (u.transpose() * jg);
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(reduced, Eigen::ComputeFullV);
  out.singular_values = svd.singularValues();
  out.rank = Rank(out.singular_values);
  out.null_directions = svd.matrixV().rightCols(p - out.rank);
  out.full_rank = pose_rank + out.rank;
  return out;
}

}  // namespace internal
}  // namespace cdra::calibration

#endif  // CDRA_CALIBRATION_IDENTIFIABILITY_H_
