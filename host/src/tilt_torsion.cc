// tilt_torsion.h: Tilt-&-Torsion angles both ways (3.23), E_T&T, S_T&T and
// their partials (3.31-3.34, App. A). Angles rad, rates rad/s; angular
// velocities spatial, in base axes.
#include "cdra/core/tilt_torsion.h"

#include <nanobind/eigen/dense.h>
#include <nanobind/nanobind.h>

#include "bindings.h"
#include "convert.h"

namespace cdra::host {
namespace {

using Vec3D = core::Vec3<double>;

// Binds f(q) -> Mat3 for one of the T&T matrices.
template <core::Mat3<double> (*F)(const Vec3D&)>
void BindMatrixOfAngles(nb::module_& m, const char* name, const char* doc) {
  m.def(
      name,
      [](const VecX& q) {
        return ToMatX(F(ToVec3(q, "angles (phi, theta, sigma)")));
      },
      nb::arg("q"), doc);
}

}  // namespace

void BindTiltTorsion(nb::module_& m) {
  BindMatrixOfAngles<&core::TiltTorsionRotation<double>>(
      m, "tilt_torsion_rotation",
      "R = Rz(phi) Ry(theta) Rz(sigma - phi) (3.23).");
  m.def(
      "tilt_torsion_angles",
      [](const MatX& r) {
        return VecX(core::TiltTorsionAngles(ToRotation(r)));
      },
      nb::arg("rotation"),
      "(phi, theta, sigma) of R (inverse of 3.23): theta in [0, pi], phi and "
      "sigma in (-pi, pi]; "
      "phi = 0 where sin(theta) = 0.");
  BindMatrixOfAngles<&core::TiltTorsionE<double>>(
      m, "tilt_torsion_e", "E_T&T (3.31, A.7): omega = E q_dot.");
  BindMatrixOfAngles<&core::TiltTorsionS<double>>(
      m, "tilt_torsion_s",
      "S_T&T = E_T&T^-1 (3.32): q_dot = S omega; singular at sin(theta) = 0.");
  BindMatrixOfAngles<&core::TiltTorsionEPhi<double>>(m, "tilt_torsion_e_phi",
                                                     "dE_T&T/dphi (3.33).");
  BindMatrixOfAngles<&core::TiltTorsionETheta<double>>(
      m, "tilt_torsion_e_theta", "dE_T&T/dtheta (3.33).");
  BindMatrixOfAngles<&core::TiltTorsionSPhi<double>>(m, "tilt_torsion_s_phi",
                                                     "dS_T&T/dphi (3.34).");
  BindMatrixOfAngles<&core::TiltTorsionSTheta<double>>(
      m, "tilt_torsion_s_theta", "dS_T&T/dtheta (3.34).");
  m.def(
      "tilt_torsion_angular_acceleration",
      [](const VecX& q, const VecX& q_dot, const VecX& q_ddot) {
        return VecX(core::TiltTorsionAngularAcceleration<double>(
            ToVec3(q, "q"), ToVec3(q_dot, "q_dot"), ToVec3(q_ddot, "q_ddot")));
      },
      nb::arg("q"), nb::arg("q_dot"), nb::arg("q_ddot"),
      "omega_dot = (E_phi phi_dot + E_theta theta_dot) q_dot + E q_ddot "
      "(3.33).");
  m.def(
      "tilt_torsion_angle_accelerations",
      [](const VecX& q, const VecX& omega, const VecX& omega_dot) {
        return VecX(core::TiltTorsionAngleAccelerations<double>(
            ToVec3(q, "q"), ToVec3(omega, "omega"),
            ToVec3(omega_dot, "omega_dot")));
      },
      nb::arg("q"), nb::arg("omega"), nb::arg("omega_dot"),
      "q_ddot = (S_phi phi_dot + S_theta theta_dot) omega + S omega_dot "
      "(3.34).");
}

}  // namespace cdra::host
