// The gauge of module self-calibration: the changes of the parameters that
// leave every cable length of model (1) (cable_length_residual.h) as it is,
// so that no measurement of lengths can tell them apart, and the choice that
// fixes them (docs/calibration.md, "Gauge").
//
// - A spherical module, its frames defined by the home pose (R = I there):
//   turning every base and platform point by one rotation Q, and every pose
//   R_k to Q R_k Q^T, keeps R = I at home and every length. Three
//   directions. Fixed by the rotation that puts the base points closest to
//   their nominal positions n_j (Kabsch): sum_j b_j x n_j = 0.
// - The revolute module: rotations about y commute with Ry(alpha), so each
//   cable's pair (b_i, p_i) may turn about y on its own. One direction per
//   cable. Fixed by putting each base point on its nominal ray:
//   (b_i x n_i)_y = 0.
//   And a discrete one: |R p - b|^2 = |p|^2 + |b|^2 - 2 |p||b| cos(alpha +
//   angle(p) - angle(b)) is symmetric in |b| and |p|, so exchanging the two
//   radii (each point keeping its angle) keeps every length, and every
//   moment (|p x b| too is symmetric). Of the two, the one closer to the
//   nominal points is chosen.
// - With per-cable drum scales estimated: scaling every g_i by s and the
//   points by 1/s keeps every length. One direction, fixed by the platform
//   distances when they are given, else by a mean drum scale of 1.
//
// The gauge conditions enter the problem as residuals. They cost the data
// nothing (a gauge move changes no length), so the fit is the same and the
// conditions hold at its minimum; they make the problem full rank for the
// covariance.
#ifndef CDRA_CALIBRATION_MODULE_GAUGE_H_
#define CDRA_CALIBRATION_MODULE_GAUGE_H_

#include <Eigen/SVD>
#include <cmath>
#include <vector>

#include "cdra/core/module.h"
#include "cdra/core/rotation.h"
#include "cdra/core/types.h"

namespace cdra::calibration {

// Weight of the gauge residuals: large against the data (mm) so that the
// covariance's share in the gauge directions is negligible (~1e-6 mm).
inline constexpr double kGaugeWeight = 100.0;

// w sum_j b_j x n_j over every base point block (spherical modules).
struct SphericalRotationGauge {
  std::vector<core::Vec3<double>> nominal;  // n_j

  template <typename T>
  bool operator()(T const* const* b, T* residual) const {
    core::Vec3<T> sum = core::Vec3<T>::Zero();
    for (size_t j = 0; j < nominal.size(); ++j) {
      sum += Eigen::Map<const core::Vec3<T>>(b[j]).cross(
          nominal[j].template cast<T>());
    }
    for (int k = 0; k < 3; ++k) residual[k] = T(kGaugeWeight) * sum(k);
    return true;
  }
};

// w (b_i x n_i)_y for one cable of the revolute module.
struct RevoluteRotationGauge {
  core::Vec3<double> nominal;  // n_i

  template <typename T>
  bool operator()(const T* b, T* residual) const {
    residual[0] =
        T(kGaugeWeight) * (b[2] * T(nominal.x()) - b[0] * T(nominal.z()));
    return true;
  }
};

// w sum_i (g_i - 1) over every drum scale block.
struct DrumScaleGauge {
  int cables;

  template <typename T>
  bool operator()(T const* const* g, T* residual) const {
    T sum = T(0);
    for (int i = 0; i < cables; ++i) sum += g[i][0] - T(1);
    residual[0] = T(kGaugeWeight) * sum;
    return true;
  }
};

// The representative of `g` in the gauge above, relative to `nominal`: what
// a calibration of a module built as `g` converges to, so the two can be
// compared point by point (the Monte Carlo tests, the HIL acceptance).
// The revolute cable i of `g` with its radii exchanged (above).
inline void ExchangeRadii(core::ModuleGeometry<double>* g, int i) {
  const double rb = g->base.col(i).norm(), rp = g->platform.col(i).norm();
  g->base.col(i) *= rp / rb;
  g->platform.col(i) *= rb / rp;
}

// Of the two branches of each revolute cable, the one closer to nominal.
inline void ChooseRadii(const core::ModuleGeometry<double>& nominal,
                        core::ModuleGeometry<double>* g) {
  for (int i = 0; i < g->cables(); ++i) {
    auto distance = [&](const core::ModuleGeometry<double>& x) {
      return (x.base.col(i) - nominal.base.col(i)).squaredNorm() +
             (x.platform.col(i) - nominal.platform.col(i)).squaredNorm();
    };
    core::ModuleGeometry<double> other = *g;
    ExchangeRadii(&other, i);
    if (distance(other) < distance(*g)) *g = other;
  }
}

inline core::ModuleGeometry<double> InGauge(
    const core::ModuleGeometry<double>& nominal,
    const core::ModuleGeometry<double>& g) {
  core::ModuleGeometry<double> out = g;
  if (g.type == core::JointType::kRevolute) {
    for (int i = 0; i < g.cables(); ++i) {
      const core::Vec3<double> n = nominal.base.col(i), b = g.base.col(i);
      // Ry(psi) takes (x, z) by psi towards +x from +z: angle = atan2(x, z).
      const double psi = std::atan2(n.x(), n.z()) - std::atan2(b.x(), b.z());
      const core::Mat3<double> r = core::Ry<double>(psi);
      out.base.col(i) = r * g.base.col(i);
      out.platform.col(i) = r * g.platform.col(i);
    }
    ChooseRadii(nominal, &out);
    return out;
  }
  // Kabsch: the rotation Q maximising sum_j n_j . (Q b_j).
  const core::Mat3<double> h = nominal.base * g.base.transpose();
  Eigen::JacobiSVD<core::Mat3<double>> svd(
      h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  core::Mat3<double> d = core::Mat3<double>::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0
                                                                          : 1.0;
  const core::Mat3<double> q = svd.matrixU() * d * svd.matrixV().transpose();
  out.base = q * g.base;
  out.platform = q * g.platform;
  return out;
}

}  // namespace cdra::calibration

#endif  // CDRA_CALIBRATION_MODULE_GAUGE_H_
