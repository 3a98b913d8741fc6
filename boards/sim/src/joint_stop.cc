#include "joint_stop.h"

#include <algorithm>
#include <cmath>

#include "cdra/core/module_joints.h"

namespace cdra::sim {
namespace {

// The generalised force of one stop on coordinate q at rate q_dot (N m): a
// push back inside [lower, upper], zero within them.
double StopForce(double q, double q_dot, double lower, double upper,
                 double inertia, double omega) {
  const double k = inertia * omega * omega;
  const double c = 2.0 * inertia * omega;
  if (q > upper) return std::min(0.0, -k * (q - upper) - c * q_dot);
  if (q < lower) return std::max(0.0, -k * (q - lower) - c * q_dot);
  return 0.0;
}

}  // namespace

Eigen::Vector3d JointStopMoment(const core::ModuleGeometry<double>& g,
                                const JointStopParams& p,
                                const Eigen::Vector3d& inertia_kg_m2,
                                const Eigen::Matrix3d& r,
                                const Eigen::Vector3d& w) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  if (!p.enabled) return m;
  const core::JointVector<double> q = core::ModuleJoints(g, r);
  const core::JointLimits<double>& lim = g.limits;
  if (g.type == core::JointType::kRevolute) {
    m.y() = StopForce(q(0), w.y(), lim.lower(0), lim.upper(0),
                      inertia_kg_m2.y(), p.omega_rad_s);
    return m;
  }
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d zp = r.col(2);
  const Eigen::Vector3d axis = z.cross(zp);
  const double s = axis.norm();
  if (s > 1e-9) {  // theta = 0: no tilt axis, and no stop at the upright
    const Eigen::Vector3d a = axis / s;
    m += StopForce(q(1), w.dot(a), lim.lower(1), lim.upper(1),
                   inertia_kg_m2.x(), p.omega_rad_s) *
         a;
  }
  const Eigen::Vector3d twist = (z + zp) / (1.0 + zp.z());
  m += StopForce(q(2), w.dot(twist), lim.lower(2), lim.upper(2),
                 inertia_kg_m2.z(), p.omega_rad_s) *
       twist;
  return m;
}

}  // namespace cdra::sim
