#include "cdra/app/parameters.h"

#include <cmath>

#include "cdra/core/cable_kinematics.h"
#include "cdra/generated/prototype_arm.h"
#include "cdra/generated/roster.h"

namespace cdra::app {
namespace {

bool Finite(float x) { return std::isfinite(x); }
bool Positive(float x) { return Finite(x) && x > 0.0f; }
bool NonNegative(float x) { return Finite(x) && x >= 0.0f; }

ParamError CheckModule(const ModuleParams& m) {
  if (m.joint != JointType::kRevolute && m.joint != JointType::kSpherical) {
    return ParamError::kModule;
  }
  const int n = static_cast<int>(m.joint);
  if (m.cables < n + 1 || m.cables > kMaxCables) return ParamError::kModule;
  return ParamError::kOk;
}

ParamError CheckGeometry(int cables, const GeometryParams& g) {
  for (int i = 0; i < cables; ++i) {
    float d2 = 0.0f;
    for (int k = 0; k < 3; ++k) {
      if (!Finite(g.base_mm[i][k]) || !Finite(g.platform_mm[i][k])) {
        return ParamError::kGeometry;
      }
      const float d = g.base_mm[i][k] - g.platform_mm[i][k];
      d2 += d * d;
    }
    if (!(d2 > 0.0f) || !Positive(g.home_length_mm[i])) {
      return ParamError::kGeometry;
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!Finite(g.lower_rad[k]) || !Finite(g.upper_rad[k]) ||
        !(g.lower_rad[k] <= g.upper_rad[k])) {
      return ParamError::kGeometry;
    }
  }
  return ParamError::kOk;
}

ParamError CheckActuation(const ActuationParams& a) {
  const bool ok = a.counts_per_rev > 0 && Positive(a.belt_ratio) &&
                  Positive(a.drum_radius_mm) && Positive(a.max_speed_mm_s) &&
                  Positive(a.max_tension_n) && NonNegative(a.cable_stiffness_n);
  return ok ? ParamError::kOk : ParamError::kActuation;
}

ParamError CheckSensors(int cables, const SensorParams& s) {
  for (int i = 0; i < cables; ++i) {
    if (!Finite(s.gain_n_per_v[i]) || s.gain_n_per_v[i] == 0.0f ||
        !Finite(s.offset_v[i])) {
      return ParamError::kSensors;
    }
  }
  return ParamError::kOk;
}

ParamError CheckLoop(const LoopParams& l) {
  const bool ok = NonNegative(l.position_kp) && NonNegative(l.position_ki) &&
                  NonNegative(l.position_kd) && NonNegative(l.tension_kp) &&
                  NonNegative(l.tension_ki);
  return ok ? ParamError::kOk : ParamError::kLoop;
}

ParamError CheckLimits(const LimitParams& l, float rating) {
  const bool ok = NonNegative(l.min_tension_n) && Finite(l.max_tension_n) &&
                  l.min_tension_n < l.max_tension_n &&
                  l.min_tension_n < rating && Positive(l.following_error_mm) &&
                  Positive(l.fk_residual_mm);
  return ok ? ParamError::kOk : ParamError::kLimits;
}

ParamError CheckDistribution(const DistributionParams& d, float min_tension,
                             float max_tension) {
  const bool law =
      d.law == ControlLaw::kHybrid || d.law == ControlLaw::kPosition;
  const bool ok =
      law && Finite(d.lower_level_n) && d.lower_level_n >= min_tension &&
      d.lower_level_n < max_tension && NonNegative(d.stiffness_target);
  return ok ? ParamError::kOk : ParamError::kDistribution;
}

ParamError CheckTiming(const TimingParams& t) {
  return t.overrun_drain_steps >= 1 ? ParamError::kOk : ParamError::kTiming;
}

ParamError CheckFilters(const FilterParams& f) {
  const bool ok = NonNegative(f.tension_cutoff_hz) &&
                  NonNegative(f.rate_cutoff_hz) &&
                  Finite(f.tension_cutoff_hz) && Finite(f.rate_cutoff_hz);
  return ok ? ParamError::kOk : ParamError::kFilters;
}

ParamError CheckFaultThresholds(const FaultThresholdParams& f) {
  const bool ok =
      NonNegative(f.low_tension_fraction) && f.low_tension_fraction < 1.0f &&
      NonNegative(f.high_tension_margin) && Finite(f.high_tension_margin) &&
      NonNegative(f.tension_persist_s) && Finite(f.tension_persist_s) &&
      NonNegative(f.joint_margin_rad) && Finite(f.joint_margin_rad) &&
      NonNegative(f.residual_settle_s) && Finite(f.residual_settle_s);
  return ok ? ParamError::kOk : ParamError::kFaultThresholds;
}

// The taut level stays above the low-tension fault's, so that a take-up
// done is no low tension (take_up.h).
ParamError CheckTakeUp(const TakeUpParams& t, float low_tension_fraction) {
  const bool ok = t.taut_fraction > low_tension_fraction &&
                  t.taut_fraction <= 1.0f && Positive(t.rest_mm_s) &&
                  NonNegative(t.hold_s) && t.hold_s < t.timeout_s &&
                  Finite(t.timeout_s);
  return ok ? ParamError::kOk : ParamError::kTakeUp;
}

ParamError CheckOutput(const OutputParams& o) {
  const bool ok =
      NonNegative(o.tension_slew_n_per_s) && Finite(o.tension_slew_n_per_s);
  return ok ? ParamError::kOk : ParamError::kOutput;
}

ParamError CheckFeedForward(const FeedForwardParams& f) {
  const bool ok =
      NonNegative(f.drive_inertia_kg_m2) && Finite(f.drive_inertia_kg_m2);
  return ok ? ParamError::kOk : ParamError::kFeedForward;
}

ParamError CheckSafety(const SafetyParams& s) {
  const bool ok =
      Positive(s.lost_travel_mm) && Finite(s.lost_travel_mm) &&
      NonNegative(s.lost_persist_s) && Positive(s.collision_threshold_nmm) &&
      Finite(s.collision_threshold_nmm) &&
      s.collision_reaction <= CollisionReaction::kQuickStop &&
      NonNegative(s.collision_persist_s) && Finite(s.collision_persist_s);
  return ok ? ParamError::kOk : ParamError::kSafety;
}

}  // namespace

const char* ToString(ParamError e) {
  switch (e) {
    case ParamError::kOk:
      return "ok";
    case ParamError::kModule:
      return "module (0x2000): joint type or cable count";
    case ParamError::kGeometry:
      return "geometry (0x2010-0x2021): points, home lengths or limits";
    case ParamError::kActuation:
      return "cable actuation unit (0x2030)";
    case ParamError::kSensors:
      return "tension-sensor calibration (0x2040, 0x2041)";
    case ParamError::kLoop:
      return "loop gains (0x2050)";
    case ParamError::kLimits:
      return "limits (0x2060)";
    case ParamError::kDistribution:
      return "tension distribution (0x2070)";
    case ParamError::kTiming:
      return "control timing (0x2080): overrun drain interval";
    case ParamError::kFilters:
      return "signal filters (0x2081): a cut-off below 0 or not finite";
    case ParamError::kFaultThresholds:
      return "fault thresholds (0x2082): below 0, not finite, or a low "
             "tension fraction of 1 or more";
    case ParamError::kTakeUp:
      return "take-up (0x2083): taut fraction not above 0x2082 sub 1 and "
             "at most 1, rest speed, or not hold time < timeout";
    case ParamError::kOutput:
      return "position loop output (0x2084): a slew limit below 0 or not "
             "finite";
    case ParamError::kFeedForward:
      return "feed-forward (0x2086): a drive inertia below 0 or not finite";
    case ParamError::kSafety:
      return "lost cable, collision (0x20A0, 0x20A1): a travel or threshold "
             "not above 0, a reaction above 2, or a persistence below 0";
  }
  return "unknown";
}

ParamError Validate(const Parameters& p) {
  ParamError e = CheckModule(p.module);
  if (e == ParamError::kOk) e = CheckGeometry(p.cables(), p.geometry);
  if (e == ParamError::kOk) e = CheckActuation(p.actuation);
  if (e == ParamError::kOk) e = CheckSensors(p.cables(), p.sensors);
  if (e == ParamError::kOk) e = CheckLoop(p.loop);
  if (e == ParamError::kOk) {
    e = CheckLimits(p.limits, p.actuation.max_tension_n);
  }
  if (e == ParamError::kOk) {
    e = CheckDistribution(p.distribution, p.limits.min_tension_n,
                          p.CommandMaxTension());
  }
  if (e == ParamError::kOk) e = CheckTiming(p.timing);
  if (e == ParamError::kOk) e = CheckFilters(p.filters);
  if (e == ParamError::kOk) e = CheckFaultThresholds(p.faults);
  if (e == ParamError::kOk) {
    e = CheckTakeUp(p.take_up, p.faults.low_tension_fraction);
  }
  if (e == ParamError::kOk) e = CheckOutput(p.output);
  if (e == ParamError::kOk) e = CheckFeedForward(p.feedforward);
  if (e == ParamError::kOk) e = CheckSafety(p.safety);
  return e;
}

bool DefaultModule(uint8_t node_id, ModuleParams* module,
                   GeometryParams* geometry) {
  static_assert(generated::kRosterSize == core::kModuleCount,
                "the roster's modules are the core's, in its order");
  int index = -1;  // the roster's module with this default node id
  for (int i = 0; i < generated::kRosterSize; ++i) {
    if (generated::kRoster[i].node_id == node_id) index = i;
  }
  if (index < 0) return false;
  const core::ModuleGeometry<float> g =
      generated::PrototypeArm<float>().module[index];
  if (g.cables() > kMaxCables) return false;
  module->joint = g.type == core::JointType::kRevolute ? JointType::kRevolute
                                                       : JointType::kSpherical;
  module->cables = static_cast<uint8_t>(g.cables());
  module->role = static_cast<Role>(index + 1);
  *geometry = GeometryParams{};
  const core::CableVector<float> home =
      core::CableLengths(g, core::Mat3<float>::Identity().eval());
  for (int i = 0; i < g.cables(); ++i) {
    for (int k = 0; k < 3; ++k) {
      geometry->base_mm[i][k] = g.base(k, i);
      geometry->platform_mm[i][k] = g.platform(k, i);
    }
    geometry->home_length_mm[i] = home(i);
  }
  for (int k = 0; k < 3; ++k) {
    geometry->lower_rad[k] = g.limits.lower(k);
    geometry->upper_rad[k] = g.limits.upper(k);
  }
  return true;
}

core::ModuleGeometry<float> ModuleGeometryOf(const Parameters& p) {
  core::ModuleGeometry<float> g;
  const int m = p.cables();
  g.type = p.module.joint == JointType::kRevolute ? core::JointType::kRevolute
                                                  : core::JointType::kSpherical;
  g.base.resize(3, m);
  g.platform.resize(3, m);
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) {
      g.base(k, i) = p.geometry.base_mm[i][k];
      g.platform(k, i) = p.geometry.platform_mm[i][k];
    }
  }
  for (int k = 0; k < 3; ++k) {
    g.limits.lower(k) = p.geometry.lower_rad[k];
    g.limits.upper(k) = p.geometry.upper_rad[k];
  }
  return g;
}

core::CableVector<float> HomeLengths(const Parameters& p) {
  core::CableVector<float> l(p.cables());
  for (int i = 0; i < p.cables(); ++i) l(i) = p.geometry.home_length_mm[i];
  return l;
}

}  // namespace cdra::app
