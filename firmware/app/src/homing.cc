#include "cdra/app/homing.h"

#include <cmath>
#include <limits>

#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module_fk.h"
#include "cdra/core/tension_distribution.h"

namespace cdra::app {

core::CableVector<float> Homing::HomeTensions(const ModuleController& c) {
  const Parameters& p = c.parameters();
  const core::ModuleGeometry<float>& g = c.geometry();
  const core::Mat3<float> home = core::Mat3<float>::Identity();
  const core::StructureMatrix<float> A =
      core::Structure(g, core::ComputeCables(g, home));
  const float level = p.distribution.lower_level_n;
  core::WrenchVector<float> d = core::WrenchVector<float>::Zero(p.dof());
  if (g.type == core::JointType::kRevolute) d(0) = kHardStopMomentNmm;
  const core::TensionSolution<float> optimum =
      core::MinimumNormTensions(A, d, level, p.CommandMaxTension());
  if (optimum.status == core::TensionStatus::kOptimal) return optimum.tensions;
  return core::CableVector<float>::Constant(p.cables(), level);
}

void Homing::Start() {
  state_ = HomingState::kInProgress;
  phase_ = Phase::kSettling;
  elapsed_s_ = 0.0f;
  window_s_ = -1.0f;  // the window starts at the first step
  residual_mm_ = 0.0f;
}

void Homing::Interrupt() {
  if (in_progress()) state_ = HomingState::kInterrupted;
}

void Homing::RestartWindow(const ModuleMeasurement& m) {
  window_s_ = 0.0f;
  for (int i = 0; i < m.length.size(); ++i) window_start_mm_[i] = m.length(i);
}

bool Homing::Step(const ModuleController& c, const hal::Encoders& encoders,
                  float dt) {
  if (!in_progress()) return false;
  const ModuleMeasurement& m = c.measurement();
  const int cables = c.parameters().cables();
  elapsed_s_ += dt;
  if (phase_ == Phase::kVerifying) {
    window_s_ += dt;
    if (window_s_ < kVerifyS) return false;
    residual_mm_ = CheckResidual(c, encoders);
    // No pose fitting (an infinite residual) is refused as well.
    if (!(residual_mm_ <= c.parameters().limits.fk_residual_mm)) {
      state_ = HomingState::kRefused;
      return false;
    }
    state_ = HomingState::kAttained;
    return true;
  }
  if (elapsed_s_ > kTimeoutS) {
    state_ = HomingState::kNotSettled;
    return false;
  }
  if (window_s_ < 0.0f) {
    RestartWindow(m);
    for (int i = 0; i < cables; ++i) origin_mm_[i] = m.length(i);
    return false;
  }
  for (int i = 0; i < cables; ++i) {
    if (std::fabs(m.length(i) - origin_mm_[i]) > kMaxTravelMm) {
      state_ = HomingState::kTooFar;
      return false;
    }
  }
  for (int i = 0; i < cables; ++i) {
    if (std::fabs(m.length(i) - window_start_mm_[i]) > kSettleBandMm) {
      RestartWindow(m);
      return false;
    }
  }
  window_s_ += dt;
  if (window_s_ < kSettleS) return false;
  // At rest: this is the home pose. The zero is the counts now, less the
  // stretch of the home tensions: the encoders count free cable, which is
  // FreeMm(home length) under them (cable_units.h).
  for (int i = 0; i < cables; ++i) {
    const float home_mm = c.parameters().geometry.home_length_mm[i];
    const float stretch_mm = home_mm - c.units().FreeMm(home_mm, m.tension(i));
    candidate_[i] = encoders.Counts(i) -
                    static_cast<int32_t>(
                        std::lround(stretch_mm / c.units().mm_per_count()));
  }
  phase_ = Phase::kVerifying;
  window_s_ = 0.0f;
  return false;
}

float Homing::CheckResidual(const ModuleController& c,
                            const hal::Encoders& encoders) const {
  const Parameters& p = c.parameters();
  core::CableVector<float> l(p.cables());
  for (int i = 0; i < p.cables(); ++i) {
    l(i) = c.units().StretchedMm(
        c.units().LengthMm(encoders.Counts(i), candidate_[i],
                           p.geometry.home_length_mm[i]),
        c.measurement().tension(i));
  }
  const core::ModuleFkResult<float> fk = core::SolveModuleFk(
      c.geometry(), l, core::Mat3<float>::Identity().eval());
  if (fk.status != core::FkStatus::kOk) {
    return std::numeric_limits<float>::infinity();
  }
  return fk.residual;
}

}  // namespace cdra::app
