// The module controller's parameters: everything that makes one firmware
// image a shoulder, an elbow or a wrist controller (issue 3, part 2).
//
// The fields mirror the manufacturer objects of protocol/cdra.eds one for
// one (the index is named at each group), in the EDS's units: mm, rad, N,
// s, V. The CANopen object dictionary holds and persists the values; the
// application reads them into this struct, checks them (Validate) and runs
// on the checked copy, so a half-finished reconfiguration over SDO never
// reaches the loops.
//
// Sign conventions every board and plant model must follow (hal.h leaves
// them to the app): positive motor torque winds cable onto the drum (pulls),
// and encoder counts increase in that same winding direction. So a cable
// gets shorter as its counts grow:
//   l = l_home - (counts - counts_home) * mm_per_count   (cable_units.h).
#ifndef CDRA_APP_PARAMETERS_H_
#define CDRA_APP_PARAMETERS_H_

#include <cstdint>

#include "cdra/core/arm_geometry.h"
#include "cdra/core/module.h"
#include "cdra/core/types.h"

namespace cdra::app {

// Cables per module the dictionary has room for (0x2010-0x2016 sub 1-6).
inline constexpr int kMaxCables = 6;
static_assert(kMaxCables <= core::kMaxCables, "the core must hold them");

// 0x2000 sub 1: the joint, by its degrees of freedom.
enum class JointType : uint8_t {
  kUnconfigured = 0,
  kRevolute = 1,   // 1-DOF about y (§3.2)
  kSpherical = 3,  // 3-DOF, Tilt-&-Torsion angles (§3.3)
};

// 0x2000 sub 3.
enum class Role : uint8_t { kOther = 0, kShoulder = 1, kElbow = 2, kWrist = 3 };

// 0x2000.
struct ModuleParams {
  JointType joint;
  uint8_t cables;  // m, from n + 1 (§3.1.2) to kMaxCables
  Role role;
};

// 0x2010-0x2016, 0x2020, 0x2021: points relative to the joint centre (base
// points in the base frame, platform points in the platform frame, as in
// module.h), the cable lengths at the home pose where the encoders are
// referenced (§5.2.5a), and the joint limits (alpha, or phi, theta, sigma).
struct GeometryParams {
  float base_mm[kMaxCables][3];
  float platform_mm[kMaxCables][3];
  float home_length_mm[kMaxCables];
  float lower_rad[3];
  float upper_rad[3];
};

// 0x2030, the cable actuation unit of §5.2.1: a DC servo motor with a 4000
// counts/rev quadrature encoder, a 4:1 belt to the winding drum, rated for
// about 250 N and 0.3 m/s. The thesis does not give the drum radius; the
// EDS assumes 10 mm (one count = 0.003927 mm of cable).
struct ActuationParams {
  uint32_t counts_per_rev;  // encoder counts per motor revolution
  float belt_ratio;         // motor revolutions per drum revolution
  float drum_radius_mm;
  float max_speed_mm_s;     // spooling speed limit
  float max_tension_n;      // the unit's rating: no command above it
  float cable_stiffness_n;  // k' (4.11); 0: rigid cables (cable_units.h)
};

// 0x2040, 0x2041: the strain-gauge bridges are linear in the load (§5.3.2,
// Fig. 5.21): T = gain * (U - offset), U in V.
struct SensorParams {
  float gain_n_per_v[kMaxCables];
  float offset_v[kMaxCables];
};

// 0x2050: the position PID on cable length (mm -> N) and the tension PI on
// cable tension (N -> N), cable_loop.h.
struct LoopParams {
  float position_kp;  // N/mm
  float position_ki;  // N/(mm s)
  float position_kd;  // N s/mm
  float tension_kp;   // N/N
  float tension_ki;   // 1/s
};

// 0x2060: commands stay within [min, max] tension; the faults these limits
// bound are in safety_monitor.h.
struct LimitParams {
  float min_tension_n;
  float max_tension_n;
  float following_error_mm;
  float fk_residual_mm;
};

// 0x2070 sub 2: how the position modes share the work among the cables
// (module_controller.h).
enum class ControlLaw : uint8_t {
  kHybrid = 0,    // §5.3.1: n cables on position, m - n on tension
  kPosition = 1,  // every cable on position, the optimum fed forward
};

// 0x2070: the tension distribution of the position modes: the minimum-norm
// tensions (§5.3.1) within [lower_level_n, CommandMaxTension()], the lower
// level that of §4.4. It sits above T_min so that a position loop can lower
// a cable's tension as well as raise it: a loop clipped at T_min on half its
// cables no longer holds the platform. A stiffness target (N mm/rad; 0:
// none) raises the level until the module is that stiff in every direction
// (stiff_tensions.h).
struct DistributionParams {
  float lower_level_n;
  ControlLaw law;
  float stiffness_target;
};

// 0x2080: the overrun budget of the control step (safety_monitor.h, Loop
// overrun): a leaky bucket that each missed control period fills by one and
// each `overrun_drain_steps` steps drain by one; more than `overrun_limit`
// in it is the fault.
struct TimingParams {
  uint16_t overrun_limit;        // periods; 0: the first missed period
  uint16_t overrun_drain_steps;  // steps per period forgiven, >= 1
};

// 0x2081: the cut-offs of the first-order low-pass filters (low_pass.h) on
// the measured signals; 0 passes a signal through.
struct FilterParams {
  float tension_cutoff_hz;  // the tension sensors, after 0x2040, 0x2041
  float rate_cutoff_hz;     // the encoder-derived cable rates
};

// 0x2082: the thresholds of the tension, joint-limit and FK-residual faults
// (safety_monitor.h).
struct FaultThresholdParams {
  float low_tension_fraction;  // of T_min (0x2060 sub 1)
  float high_tension_margin;   // over T_max (0x2060 sub 2), a fraction
  float tension_persist_s;     // a tension out of bounds this long faults
  float joint_margin_rad;      // beyond the joint limits (0x2020, 0x2021)
  float residual_settle_s;     // driven and taut this long before the FK
                               // residual is judged
};

// 0x2083: the take-up of slack cables (take_up.h).
struct TakeUpParams {
  float taut_fraction;  // of T_min: a cable at or above it is taut
  float rest_mm_s;      // and winding slower than this
  float hold_s;         // every cable taut this long ends the take-up
  float timeout_s;      // not done in this long: tension_low
};

// 0x2084: how fast the position loop's output tension may change, N/s per
// cable (cable_loop.h); 0: no limit.
struct OutputParams {
  float tension_slew_n_per_s;
};

// 0x2086: the drive's inertia (rotor, drum and pulleys at the motor shaft,
// kg m^2), through which the cable loops feed the reference's cable
// acceleration forward (cable_loop.h); 0: no acceleration term.
struct FeedForwardParams {
  float drive_inertia_kg_m2;
};

// 0x20A0, 0x20A1: the lost-cable and collision checks (lost_cable.h,
// collision.h, docs/safety.md).
enum class CollisionReaction : uint8_t {
  kNone = 0,       // estimated and reported (0x2209), no reaction
  kYield = 1,      // quick stop, the hold following the measured pose
  kQuickStop = 2,  // quick stop, the hold where the reference was
};

struct SafetyParams {
  float lost_travel_mm;           // wound in past the reference: lost
  float lost_persist_s;           // low tension this long, and wound in
  float collision_threshold_nmm;  // |estimated external moment|, N mm
  CollisionReaction collision_reaction;
  float collision_persist_s;  // above the threshold this long
};

struct Parameters {
  ModuleParams module;
  GeometryParams geometry;
  ActuationParams actuation;
  SensorParams sensors;
  LoopParams loop;
  LimitParams limits;
  DistributionParams distribution;
  TimingParams timing;
  FilterParams filters;
  FaultThresholdParams faults;
  TakeUpParams take_up;
  OutputParams output;
  FeedForwardParams feedforward;
  SafetyParams safety;

  int dof() const { return module.joint == JointType::kRevolute ? 1 : 3; }
  int cables() const { return module.cables; }
  // The tension bound every command respects: the lower of the limit
  // (0x2060 sub 2) and the unit's rating (0x2030 sub 5).
  float CommandMaxTension() const {
    return limits.max_tension_n < actuation.max_tension_n
               ? limits.max_tension_n
               : actuation.max_tension_n;
  }
};

// Why a parameter set is unusable (EMCY 0x6320 on enable): the first group
// found inconsistent.
enum class ParamError : uint8_t {
  kOk,
  kModule,           // unconfigured joint, or not n + 1 <= cables <= 6
  kGeometry,         // non-finite point, a cable of zero length, empty joint
                     // range, non-positive home length
  kActuation,        // non-positive counts, ratio, radius, speed or rating
  kSensors,          // non-finite or zero gain, non-finite offset
  kLoop,             // a negative or non-finite gain
  kLimits,           // not 0 <= min < max, or non-positive windows
  kDistribution,     // an unknown law, or not T_min <= level < command max
  kTiming,           // an overrun drain interval of 0
  kFilters,          // a negative or non-finite cut-off
  kFaultThresholds,  // a negative or non-finite threshold, or a low-tension
                     // fraction of 1 or more
  kTakeUp,       // not low-tension fraction < taut fraction <= 1, a rest speed
                 // <= 0, or not 0 <= hold time < timeout
  kOutput,       // a negative or non-finite slew limit
  kFeedForward,  // a negative or non-finite drive inertia
  kSafety,       // a non-positive travel or threshold, an unknown reaction, a
                 // negative persistence
};

const char* ToString(ParamError e);

ParamError Validate(const Parameters& p);

// The factory geometry for a node id: the module of the embedded default
// arm (arm/prototype_arm.yaml, generated PrototypeArm) that the module
// roster (arm/roster.yaml) assigns the id (1 shoulder, 2 elbow, 3 wrist),
// with home lengths at R = I. False, and `geometry` untouched, for any other
// id: the module stays unconfigured until configured over SDO.
bool DefaultModule(uint8_t node_id, ModuleParams* module,
                   GeometryParams* geometry);

// The core's view of the module (float, as on the MCU).
core::ModuleGeometry<float> ModuleGeometryOf(const Parameters& p);

core::CableVector<float> HomeLengths(const Parameters& p);

}  // namespace cdra::app

#endif  // CDRA_APP_PARAMETERS_H_
