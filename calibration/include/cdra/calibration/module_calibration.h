// Module self-calibration from cable lengths alone (thesis §6.3), our
// default method (docs/calibration.md): a nonlinear least-squares fit of
// model (1) of cable_length_residual.h to every measured length, in Ceres.
//
// Unknowns: every base point (one per cable: the built 6-3 modules wind each
// cable through its own base point, §6.3.1(b)); every platform point, one
// block for the cables clamped to one physical point (those whose nominal
// platform points coincide, §5.2.1(c)); a length offset per cable; a drum
// scale per cable if asked; and each pose's orientation, on a rotation
// manifold (a unit quaternion; the elbow's alpha). The home pose defines the
// frames: R = I there, and there the controller reports the nominal home
// lengths (homing sets them, docs/homing.md), so the home is always a
// measurement (the first row when the caller says it is the home, else one
// added from the home lengths). The gauge (module_gauge.h) is fixed by
// residuals. Revolute modules are planar: their points' y stays nominal.
#ifndef CDRA_CALIBRATION_MODULE_CALIBRATION_H_
#define CDRA_CALIBRATION_MODULE_CALIBRATION_H_

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "cdra/calibration/cable_length_residual.h"
#include "cdra/calibration/identifiability.h"
#include "cdra/calibration/module_gauge.h"
#include "cdra/core/module.h"
#include "cdra/core/module_fk.h"
#include "cdra/core/types.h"

namespace cdra::calibration {

// A distance between the platform points of two cables, measured on the
// part (§6.3.2); cables 0-based.
struct PlatformDistance {
  int cable_a = 0;
  int cable_b = 1;
  double distance_mm = 0.0;
  double sigma_mm = 0.01;
};

struct ModuleCalibrationOptions {
  bool estimate_drum_scale = false;
  // Huber loss on the length residuals with this scale, mm; 0: none.
  double robust_loss_mm = 0.0;
  std::vector<PlatformDistance> platform_distances;
  int max_iterations = 100;
};

struct ModuleCalibrationResult {
  core::ModuleGeometry<double> geometry;      // calibrated points, per cable
  Eigen::VectorXd length_offsets;             // c_i, mm
  Eigen::VectorXd drum_scales;                // g_i (1 unless estimated)
  std::vector<core::Mat3<double>> rotations;  // one per measured row
  // The estimated parameters, in order: base points (x, y, z; the elbow's
  // x, z), platform blocks, offsets, drum scales; their one-sigma values
  // (the Ceres covariance scaled by the residuals' a-posteriori standard
  // deviation; NaN when there are no spare measurements).
  std::vector<std::string> names;
  Eigen::VectorXd values;
  Eigen::VectorXd sigma;
  Eigen::MatrixXd covariance;  // unscaled (J^T J)^-1 of those, mm^2
  double residual_sigma_mm = 0.0;
  Identifiability identifiability;  // of those, the poses eliminated
  double rms_residual_mm = 0.0;
  double initial_rms_residual_mm = 0.0;
  int iterations = 0;
  bool converged = false;
  std::string message;  // Ceres' one-line report
};

namespace internal {

// The cables grouped by shared physical platform point: block[i] is the
// block of cable i, blocks numbered in order of first use.
inline std::vector<int> PlatformBlocks(const core::ModuleGeometry<double>& g,
                                       int* count) {
  std::vector<int> block(g.cables(), -1);
  *count = 0;
  for (int i = 0; i < g.cables(); ++i) {
    for (int j = 0; j < i && block[i] < 0; ++j) {
      if ((g.platform.col(i) - g.platform.col(j)).norm() < 1e-6) {
        block[i] = block[j];
      }
    }
    if (block[i] < 0) block[i] = (*count)++;
  }
  return block;
}

}  // namespace internal

// The fit. `nominal` is the geometry the controller holds, `home_lengths`
// its home lengths (0x2016), `rows` the reported lengths per pose, the first
// of them the home pose itself when `first_is_home`.
class ModuleCalibration {
 public:
  ModuleCalibration(const core::ModuleGeometry<double>& nominal,
                    const core::CableVector<double>& home_lengths,
                    const std::vector<core::CableVector<double>>& rows,
                    bool first_is_home, const ModuleCalibrationOptions& options)
      : nominal_(nominal), options_(options), first_is_home_(first_is_home) {
    const int m = nominal.cables();
    spherical_ = nominal.type == core::JointType::kSpherical;
    block_of_cable_ = internal::PlatformBlocks(nominal, &platform_blocks_);
    if (!first_is_home) rows_.push_back(home_lengths);
    for (const auto& r : rows) rows_.push_back(r);
    base_.resize(m);
    for (int i = 0; i < m; ++i) base_[i] = nominal.base.col(i);
    platform_.resize(platform_blocks_);
    for (int i = 0; i < m; ++i) {
      platform_[block_of_cable_[i]] = nominal.platform.col(i);
    }
    offset_.assign(m, 0.0);
    scale_.assign(m, 1.0);
    // Each pose starts at the forward kinematics of the nominal geometry on
    // its lengths (§3.2.1, §3.3.1); the home at R = I.
    pose_.assign(rows_.size(), spherical_ ? Eigen::Vector4d(1, 0, 0, 0)
                                          : Eigen::Vector4d::Zero());
    RestartPoses();
  }

  ModuleCalibrationResult Solve();

 private:
  // Every pose from the forward kinematics of the current geometry on its
  // lengths corrected by the current offsets and drum scales.
  void RestartPoses();
  struct State {
    std::vector<Eigen::Vector3d> base, platform;
    std::vector<double> offset, scale;
    std::vector<Eigen::Vector4d> pose;
  };
  State Snapshot() const { return {base_, platform_, offset_, scale_, pose_}; }
  void Restore(const State& s) {
    base_ = s.base;  // same sizes: the blocks' addresses stay
    platform_ = s.platform;
    offset_ = s.offset;
    scale_ = s.scale;
    pose_ = s.pose;
  }
  static constexpr int kRestarts = 3;
  // The revolute module's discrete gauge (module_gauge.h, ChooseRadii).
  void ChooseBranches() {
    core::ModuleGeometry<double> g = Geometry();
    ChooseRadii(nominal_, &g);
    for (int i = 0; i < g.cables(); ++i) {
      base_[i] = g.base.col(i);
      platform_[block_of_cable_[i]] = g.platform.col(i);
    }
  }
  void Build(ceres::Problem* problem);
  double RmsResidual() const;
  // The geometry of the current parameter blocks, per cable.
  core::ModuleGeometry<double> Geometry() const {
    core::ModuleGeometry<double> g = nominal_;
    for (int i = 0; i < g.cables(); ++i) {
      g.base.col(i) = base_[i];
      g.platform.col(i) = platform_[block_of_cable_[i]];
    }
    return g;
  }
  // The estimated global blocks, in result order, with their tangent sizes.
  std::vector<double*> GlobalBlocks();
  std::vector<std::string> GlobalNames() const;
  ModuleCalibrationResult Collect(const ceres::Solver::Summary& summary,
                                  ceres::Problem* problem);

  // A quaternion (w, x, y, z), or alpha in its first element.
  double* Pose(int k) { return pose_[k].data(); }

  core::ModuleGeometry<double> nominal_;
  ModuleCalibrationOptions options_;
  bool first_is_home_;
  bool spherical_ = true;
  std::vector<int> block_of_cable_;
  int platform_blocks_ = 0;
  std::vector<core::CableVector<double>> rows_;  // the home first
  std::vector<Eigen::Vector3d> base_;
  std::vector<Eigen::Vector3d> platform_;
  std::vector<double> offset_;
  std::vector<double> scale_;
  std::vector<Eigen::Vector4d> pose_;  // quaternion (w, x, y, z), or alpha
  std::vector<ceres::ResidualBlockId> data_;
  double initial_rms_ = 0.0;
};

inline void ModuleCalibration::RestartPoses() {
  const core::ModuleGeometry<double> g = Geometry();
  const int m = g.cables();
  for (size_t k = 1; k < rows_.size(); ++k) {
    core::CableVector<double> d(m);
    for (int i = 0; i < m; ++i) d(i) = (rows_[k](i) - offset_[i]) / scale_[i];
    const core::ModuleFkResult<double> fk = core::SolveModuleFk(
        g, d, core::Mat3<double>(core::Mat3<double>::Identity()));
    if (fk.status != core::FkStatus::kOk) continue;
    if (spherical_) {
      ceres::RotationMatrixToQuaternion(fk.rotation.data(), pose_[k].data());
    } else {
      pose_[k](0) = std::atan2(fk.rotation(0, 2), fk.rotation(0, 0));
    }
  }
}

inline void ModuleCalibration::Build(ceres::Problem* problem) {
  const int m = nominal_.cables();
  data_.clear();
  ceres::LossFunction* loss = nullptr;
  for (size_t k = 0; k < rows_.size(); ++k) {
    for (int i = 0; i < m; ++i) {
      if (options_.robust_loss_mm > 0) {
        loss = new ceres::HuberLoss(options_.robust_loss_mm);
      }
      ceres::CostFunction* cost;
      if (spherical_) {
        cost = new ceres::AutoDiffCostFunction<SphericalCableLength, 1, 4, 3, 3,
                                               1, 1>(
            new SphericalCableLength{rows_[k](i)});
      } else {
        cost = new ceres::AutoDiffCostFunction<RevoluteCableLength, 1, 1, 3, 3,
                                               1, 1>(
            new RevoluteCableLength{rows_[k](i)});
      }
      data_.push_back(problem->AddResidualBlock(
          cost, loss, Pose(k), base_[i].data(),
          platform_[block_of_cable_[i]].data(), &offset_[i], &scale_[i]));
    }
  }
  problem->SetParameterBlockConstant(Pose(0));  // the home: R = I
  for (size_t k = 1; k < rows_.size(); ++k) {
    if (spherical_) {
      problem->SetManifold(Pose(k), new ceres::QuaternionManifold);
    }
  }
  if (!spherical_) {  // planar: y held
    for (auto& b : base_) {
      problem->SetManifold(b.data(), new ceres::SubsetManifold(3, {1}));
    }
    for (auto& p : platform_) {
      problem->SetManifold(p.data(), new ceres::SubsetManifold(3, {1}));
    }
  }
  for (int i = 0; i < m; ++i) {
    if (!options_.estimate_drum_scale) {
      problem->SetParameterBlockConstant(&scale_[i]);
    }
  }
  // The gauge (module_gauge.h).
  if (spherical_) {
    auto* gauge = new SphericalRotationGauge;
    std::vector<double*> blocks;
    for (int i = 0; i < m; ++i) {
      gauge->nominal.push_back(nominal_.base.col(i));
      blocks.push_back(base_[i].data());
    }
    auto* cost =
        new ceres::DynamicAutoDiffCostFunction<SphericalRotationGauge>(gauge);
    for (int i = 0; i < m; ++i) cost->AddParameterBlock(3);
    cost->SetNumResiduals(3);
    problem->AddResidualBlock(cost, nullptr, blocks);
  } else {
    for (int i = 0; i < m; ++i) {
      problem->AddResidualBlock(
          new ceres::AutoDiffCostFunction<RevoluteRotationGauge, 1, 3>(
              new RevoluteRotationGauge{nominal_.base.col(i)}),
          nullptr, base_[i].data());
    }
  }
  if (options_.estimate_drum_scale && options_.platform_distances.empty()) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<DrumScaleGauge>(
        new DrumScaleGauge{m});
    std::vector<double*> blocks;
    for (int i = 0; i < m; ++i) {
      cost->AddParameterBlock(1);
      blocks.push_back(&scale_[i]);
    }
    cost->SetNumResiduals(1);
    problem->AddResidualBlock(cost, nullptr, blocks);
  }
  for (const PlatformDistance& d : options_.platform_distances) {
    problem->AddResidualBlock(
        new ceres::AutoDiffCostFunction<PlatformDistancePrior, 1, 3, 3>(
            new PlatformDistancePrior{d.distance_mm, d.sigma_mm}),
        nullptr, platform_[block_of_cable_[d.cable_a]].data(),
        platform_[block_of_cable_[d.cable_b]].data());
  }
}

inline double ModuleCalibration::RmsResidual() const {
  // The cost functors themselves, in double: one model (1).
  const int m = nominal_.cables();
  double sum = 0.0;
  for (size_t k = 0; k < rows_.size(); ++k) {
    for (int i = 0; i < m; ++i) {
      const double* b = base_[i].data();
      const double* p = platform_[block_of_cable_[i]].data();
      double e = 0.0;
      if (spherical_) {
        SphericalCableLength{rows_[k](i)}(pose_[k].data(), b, p, &offset_[i],
                                          &scale_[i], &e);
      } else {
        RevoluteCableLength{rows_[k](i)}(pose_[k].data(), b, p, &offset_[i],
                                         &scale_[i], &e);
      }
      sum += e * e;
    }
  }
  return std::sqrt(sum / static_cast<double>(rows_.size() * m));
}

inline std::vector<double*> ModuleCalibration::GlobalBlocks() {
  std::vector<double*> blocks;
  for (auto& b : base_) blocks.push_back(b.data());
  for (auto& p : platform_) blocks.push_back(p.data());
  for (double& c : offset_) blocks.push_back(&c);
  if (options_.estimate_drum_scale) {
    for (double& g : scale_) blocks.push_back(&g);
  }
  return blocks;
}

inline std::vector<std::string> ModuleCalibration::GlobalNames() const {
  const char* axes = spherical_ ? "xyz" : "xz";
  const int n = spherical_ ? 3 : 2;
  std::vector<std::string> names;
  auto point = [&](const std::string& prefix) {
    for (int a = 0; a < n; ++a) names.push_back(prefix + "." + axes[a]);
  };
  const int m = nominal_.cables();
  for (int i = 0; i < m; ++i) point("b" + std::to_string(i + 1));
  for (int blk = 0; blk < platform_blocks_; ++blk) {
    std::string cables;
    for (int i = 0; i < m; ++i) {
      if (block_of_cable_[i] == blk) {
        cables += (cables.empty() ? "" : ",") + std::to_string(i + 1);
      }
    }
    point("p" + cables);
  }
  for (int i = 0; i < m; ++i) names.push_back("c" + std::to_string(i + 1));
  if (options_.estimate_drum_scale) {
    for (int i = 0; i < m; ++i) names.push_back("g" + std::to_string(i + 1));
  }
  return names;
}

inline ModuleCalibrationResult ModuleCalibration::Solve() {
  ceres::Problem problem;
  Build(&problem);
  initial_rms_ = RmsResidual();
  ceres::Solver::Options opts;
  opts.linear_solver_type = ceres::DENSE_SCHUR;
  opts.max_num_iterations = options_.max_iterations;
  opts.function_tolerance = 1e-16;
  opts.gradient_tolerance = 1e-16;
  opts.parameter_tolerance = 1e-14;
  opts.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(opts, &problem, &summary);
  int iterations = static_cast<int>(summary.iterations.size()) - 1;
  // A pose that started on the wrong branch of the nominal forward
  // kinematics can hold the fit in a local minimum: start every pose again
  // from the forward kinematics of the geometry fitted so far, and keep the
  // new fit while it lowers the residual.
  for (int round = 0; round < kRestarts; ++round) {
    const double rms = RmsResidual();
    if (rms < 1e-9) break;
    const auto saved = Snapshot();
    RestartPoses();
    ceres::Solver::Summary again;
    ceres::Solve(opts, &problem, &again);
    iterations += static_cast<int>(again.iterations.size()) - 1;
    if (RmsResidual() >= rms * (1 - 1e-6)) {
      Restore(saved);
      break;
    }
    summary = again;
  }
  if (!spherical_) ChooseBranches();
  ModuleCalibrationResult out = Collect(summary, &problem);
  out.iterations = iterations;
  return out;
}

inline ModuleCalibrationResult ModuleCalibration::Collect(
    const ceres::Solver::Summary& summary, ceres::Problem* problem) {
  const int m = nominal_.cables();
  ModuleCalibrationResult out;
  out.geometry = Geometry();
  out.length_offsets = Eigen::Map<const Eigen::VectorXd>(offset_.data(), m);
  out.drum_scales = Eigen::Map<const Eigen::VectorXd>(scale_.data(), m);
  for (size_t k = first_is_home_ ? 0 : 1; k < rows_.size(); ++k) {
    out.rotations.push_back(spherical_ ? QuaternionRotation(pose_[k].data())
                                       : core::Ry<double>(pose_[k](0)));
  }
  out.names = GlobalNames();
  out.rms_residual_mm = RmsResidual();
  out.initial_rms_residual_mm = initial_rms_;
  out.iterations = static_cast<int>(summary.iterations.size()) - 1;
  out.converged = summary.termination_type == ceres::CONVERGENCE;
  out.message = summary.BriefReport();

  const std::vector<double*> global = GlobalBlocks();
  std::vector<double*> poses;
  for (size_t k = 1; k < rows_.size(); ++k) poses.push_back(Pose(k));
  out.identifiability =
      internal::ReducedIdentifiability(problem, data_, global, poses);
  const int p = static_cast<int>(out.names.size());
  out.values.resize(p);
  int col = 0;
  for (double* b : global) {
    const int size = problem->ParameterBlockSize(b);
    for (int a = 0; a < size; ++a) {
      if (!spherical_ && size == 3 && a == 1) continue;  // y held
      out.values(col++) = b[a];
    }
  }
  // Covariance of the estimated blocks (tangent space: the elbow's y left
  // out), DENSE_SVD so that a weak direction the gauge does not fix shows
  // up as a large sigma rather than a failure.
  ceres::Covariance::Options copts;
  copts.algorithm_type = ceres::DENSE_SVD;
  copts.null_space_rank = -1;
  ceres::Covariance covariance(copts);
  std::vector<std::pair<const double*, const double*>> pairs;
  for (size_t a = 0; a < global.size(); ++a) {
    for (size_t b = a; b < global.size(); ++b) {
      pairs.emplace_back(global[a], global[b]);
    }
  }
  out.covariance =
      Eigen::MatrixXd::Constant(p, p, std::numeric_limits<double>::quiet_NaN());
  out.sigma =
      Eigen::VectorXd::Constant(p, std::numeric_limits<double>::quiet_NaN());
  const int n_data = static_cast<int>(rows_.size()) * m;
  const int dof = n_data - out.identifiability.full_rank;
  if (covariance.Compute(pairs, problem)) {
    std::vector<const double*> blocks(global.begin(), global.end());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(p,
                                                                             p);
    covariance.GetCovarianceMatrixInTangentSpace(blocks, c.data());
    out.covariance = c;
    if (dof > 0) {
      double ss = 0.0;
      for (const double r : out.identifiability.residuals) ss += r * r;
      out.residual_sigma_mm = std::sqrt(ss / dof);
      out.sigma = out.residual_sigma_mm * c.diagonal().cwiseSqrt();
    }
  }
  return out;
}

// One call: the fit of `rows` to the model of `nominal`.
inline ModuleCalibrationResult CalibrateModule(
    const core::ModuleGeometry<double>& nominal,
    const core::CableVector<double>& home_lengths,
    const std::vector<core::CableVector<double>>& rows, bool first_is_home,
    const ModuleCalibrationOptions& options = {}) {
  return ModuleCalibration(nominal, home_lengths, rows, first_is_home, options)
      .Solve();
}

}  // namespace cdra::calibration

#endif  // CDRA_CALIBRATION_MODULE_CALIBRATION_H_
