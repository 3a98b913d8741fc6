// The module's control against the minimal plant (cable_plant.h): the
// position loops converge on joint and cable-length setpoints for all three
// prototype modules, the tension loop tracks tension setpoints, a quick
// stop holds, and no command ever leaves [T_min, T_max] or the spooling
// speed limit.
#include "cdra/app/module_controller.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "cable_plant.h"
#include "cdra/app/null_projector.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/module_joints.h"
#include "cdra/core/tension_distribution.h"
#include "fake_hal.h"
#include "test_parameters.h"

namespace cdra::app {
namespace {

using testing::CablePlant;
using testing::FactoryParameters;

constexpr float kDt = 1e-3f;  // the 1 kHz control task

struct Rig {
  explicit Rig(const Parameters& params, SetpointGenerator::Limits limits = {})
      : p(params), plant(p, CablePlant::Config{}) {
    plant.Write(&encoders, &sensors);
    controller.Configure(p, limits, encoders);
    controller.Sense(encoders, sensors, kDt);
    controller.EstimatePose();
  }

  // Runs the 1 kHz loop (FK at 100 Hz) for `seconds`, checking every
  // command against the limits.
  void Run(double seconds, const std::function<void(int)>& each = nullptr) {
    const int steps = static_cast<int>(std::lround(seconds / kDt));
    for (int k = 0; k < steps; ++k) {
      plant.Write(&encoders, &sensors);
      controller.Sense(encoders, sensors, kDt);
      if (k % 10 == 0) controller.EstimatePose();
      controller.Drive(kDt, motors);
      const core::CableVector<float>& t = controller.output().tension;
      for (int i = 0; i < t.size(); ++i) {
        min_command = std::fmin(min_command, t(i));
        max_command = std::fmax(max_command, t(i));
      }
      const core::CableVector<float>& r = controller.setpoint().rates();
      for (int i = 0; i < r.size(); ++i) {
        max_ref_speed = std::fmax(max_ref_speed, std::fabs(r(i)));
      }
      plant.Step(kDt, motors);
      if (each) each(k);
    }
  }

  core::JointVector<double> PlantJoints() const {
    return core::ModuleJoints(controller.geometry().Cast<double>(),
                              plant.rotation());
  }
  // How far the drums are from the reference, mm.
  double LengthError() const {
    const core::CableVector<double> ref =
        controller.setpoint().lengths().cast<double>();
    return (plant.PaidOutMm() - ref).cwiseAbs().maxCoeff();
  }

  Parameters p;
  CablePlant plant;
  testing::FakeEncoders encoders;
  testing::FakeTensionSensors sensors;
  testing::FakeMotors motors;
  ModuleController controller;
  float min_command = 1e9f;
  float max_command = -1e9f;
  float max_ref_speed = 0.0f;
};

core::JointVector<float> Joints(std::initializer_list<float> q) {
  core::JointVector<float> v(static_cast<int>(q.size()));
  int k = 0;
  for (float x : q) v(k++) = x;
  return v;
}

double JointDistance(const core::JointVector<double>& a,
                     const core::JointVector<float>& b) {
  // Compare rotations, not angles: phi is ill-conditioned near theta = 0.
  core::ModuleGeometry<double> g;
  g.type =
      a.size() == 1 ? core::JointType::kRevolute : core::JointType::kSpherical;
  const core::Mat3<double> d =
      core::ModuleRotation(g, a).transpose() *
      core::ModuleRotation(g, core::JointVector<double>(b.cast<double>()));
  return std::acos(std::fmin(1.0, (d.trace() - 1.0) / 2.0));
}

struct Case {
  uint8_t node;
  core::JointVector<float> target;
};

// How far the drums are from the reference in the directions a pose change
// can correct, mm: the error left once the internal stretch of the cables
// (the null-space part, null_projector.h) is taken out.
double MotionError(const Rig& rig) {
  const core::ModuleGeometry<float>& g = rig.controller.geometry();
  const CableProjector n = NullProjector(
      g, core::ModuleRotation(g, rig.controller.setpoint().joints()));
  const core::CableVector<float> e =
      rig.plant.PaidOutMm().cast<float>() - rig.controller.setpoint().lengths();
  return (e - n * e).cwiseAbs().maxCoeff();
}

SetpointResult Target(ModuleController& c, const core::JointVector<float>& q) {
  int joint = -1;
  return c.SetJointTarget(q, &joint);
}

// A target well inside the limits of each prototype module (k = 0, 1, 2),
// far from home.
Case FarTarget(int k) {
  const Case cases[] = {
      {testing::kShoulder, Joints({0.5f, 0.6f, 0.3f})},
      {testing::kElbow, Joints({0.8f})},
      {testing::kWrist, Joints({-1.0f, 0.5f, -0.4f})},
  };
  return cases[k];
}

class JointSetpoints : public ::testing::TestWithParam<int> {};

// Each prototype module reaches a joint setpoint well inside its limits,
// with the EDS default gains (a PD: Ki = 0): every drum within 3 mm of its
// reference and the platform within 3 degrees, at rest, with a consistent
// FK, and no command outside [T_min, T_max]. A PD leaves a steady-state
// error: the cables stretch under the internal tension (0.5 mm at
// 50 N here) while the drums measure the unstretched length, and the
// pre-tension is only nearly balanced; over the wrist's 40 mm moment arms
// a millimetre is 1.5 degrees. The integral test below removes it.
TEST_P(JointSetpoints, ThePositionLoopConverges) {
  const Case c = FarTarget(GetParam());
  Rig rig(FactoryParameters(c.node));
  rig.controller.Engage(Mode::kJointAngles);
  ASSERT_EQ(Target(rig.controller, c.target), SetpointResult::kAccepted);
  rig.Run(4.0);
  EXPECT_TRUE(rig.controller.setpoint().at_target());
  EXPECT_LT(rig.LengthError(), 3.0);
  EXPECT_LT(JointDistance(rig.PlantJoints(), c.target), 3.0 * M_PI / 180);
  EXPECT_GE(rig.min_command, rig.p.limits.min_tension_n);
  EXPECT_LE(rig.max_command, rig.p.CommandMaxTension());
  EXPECT_LT(rig.plant.PayoutRateMmS().cwiseAbs().maxCoeff(), 1.0);
  EXPECT_TRUE(rig.controller.measurement().pose_known);
  EXPECT_LT(rig.controller.measurement().fk_residual,
            rig.p.limits.fk_residual_mm);
}

INSTANTIATE_TEST_SUITE_P(PrototypeModules, JointSetpoints,
                         ::testing::Values(0, 1, 2));

// With integral action the error a pose change can remove goes to zero,
// and the platform reaches the target itself; the internal tension stays
// at the feed-forward instead of winding down to T_min.
TEST(ModuleController, IntegralActionRemovesTheSteadyStateError) {
  for (uint8_t node : {testing::kShoulder, testing::kElbow, testing::kWrist}) {
    Parameters p = FactoryParameters(node);
    p.loop.position_ki = 20.0f;  // N/(mm s)
    Rig rig(p);
    rig.controller.Engage(Mode::kJointAngles);
    const core::JointVector<float> target =
        node == testing::kElbow ? Joints({1.0f}) : Joints({0.4f, 0.5f, 0.2f});
    ASSERT_EQ(Target(rig.controller, target), SetpointResult::kAccepted);
    rig.Run(6.0);
    EXPECT_LT(MotionError(rig), 0.05) << int{node};
    EXPECT_LT(JointDistance(rig.PlantJoints(), target), 0.2 * M_PI / 180)
        << int{node};
    const core::CableVector<double> t = rig.plant.Tensions();
    EXPECT_GT(t.minCoeff(), 0.5 * p.distribution.lower_level_n) << int{node};
  }
}

// The feed-forward is the optimal tensions at the reference pose (5.1): the
// minimum-norm ones within [lower level, T_max] for the moment D the law
// carries (no load here: zero, or under the default hybrid law the small
// moment its position cables' integral action estimates), and at rest every
// cable carries its optimum within 10 % (the loops add what the stretch of
// the cables asks for).
TEST(ModuleController, TheFeedforwardIsTheOptimalTensions) {
  for (uint8_t node : {testing::kShoulder, testing::kElbow, testing::kWrist}) {
    Parameters p = FactoryParameters(node);
    p.loop.position_ki = 20.0f;
    Rig rig(p);
    rig.controller.Engage(Mode::kJointAngles);
    const core::JointVector<float> target =
        node == testing::kElbow ? Joints({0.6f}) : Joints({0.3f, 0.4f, -0.2f});
    ASSERT_EQ(Target(rig.controller, target), SetpointResult::kAccepted);
    rig.Run(4.0);
    const ModuleController& c = rig.controller;
    const core::ModuleGeometry<float>& g = c.geometry();
    const core::StructureMatrix<float> A = core::Structure(
        g, core::ComputeCables(g, core::ModuleRotation(g, target)));
    EXPECT_LT(c.wrench().norm(), 50.0f) << int{node};  // N mm
    const core::TensionSolution<float> optimum = core::MinimumNormTensions(
        A, c.wrench(), p.distribution.lower_level_n, p.CommandMaxTension());
    ASSERT_EQ(optimum.status, core::TensionStatus::kOptimal);
    ASSERT_TRUE(c.distribution_feasible());
    const core::CableVector<double> t = rig.plant.Tensions();
    for (int i = 0; i < g.cables(); ++i) {
      EXPECT_NEAR(c.feedforward()(i), optimum.tensions(i), 1e-3f);
      EXPECT_GE(c.feedforward()(i), p.distribution.lower_level_n - 1e-3f);
      EXPECT_NEAR(t(i), optimum.tensions(i), 0.1 * optimum.tensions(i))
          << int{node} << " " << i;
    }
  }
}

// A far target with a generous joint-rate limit: the cable speed limit of
// the actuation unit (0.3 m/s) is what binds the reference; the drums
// follow it, overshooting only by their dynamics.
TEST(ModuleController, SpoolingSpeedStaysWithinTheUnitsLimit) {
  Parameters p = FactoryParameters(testing::kShoulder);
  SetpointGenerator::Limits limits;
  limits.max_joint_rate_rad_s = 50.0f;
  Rig rig(p, limits);
  rig.controller.Engage(Mode::kJointAngles);
  const core::JointVector<float> target = Joints({0.0f, 1.0f, 0.0f});
  ASSERT_EQ(Target(rig.controller, target), SetpointResult::kAccepted);
  double max_drum_speed = 0.0;
  bool limited = false;
  rig.Run(3.0, [&](int) {
    max_drum_speed = std::fmax(max_drum_speed,
                               rig.plant.PayoutRateMmS().cwiseAbs().maxCoeff());
    limited = limited || rig.controller.setpoint().limited();
  });
  const float vmax = p.actuation.max_speed_mm_s;
  EXPECT_TRUE(limited);
  EXPECT_LE(rig.max_ref_speed, vmax * 1.001f);
  EXPECT_GT(rig.max_ref_speed, 0.9f * vmax) << "the limit was reached";
  EXPECT_LT(max_drum_speed, 1.5 * vmax);
  EXPECT_LT(JointDistance(rig.PlantJoints(), target), 1.5 * M_PI / 180);
}

// A load on the platform (2 N m on the elbow: 1 kg at 200 mm) is carried
// by the PID without creep: the loop's authority is the whole tension
// range, not just its damping.
TEST(ModuleController, ALoadIsHeldWithoutCreep) {
  Parameters p = FactoryParameters(testing::kElbow);
  p.loop.position_ki = 20.0f;
  CablePlant::Config loaded;
  loaded.load_nm = core::Vec3<double>(0.0, 2.0, 0.0);
  Rig rig(p);
  rig.plant = CablePlant(p, loaded);
  rig.controller.Engage(Mode::kJointAngles);
  ASSERT_EQ(Target(rig.controller, Joints({0.6f})), SetpointResult::kAccepted);
  rig.Run(5.0);
  EXPECT_LT(JointDistance(rig.PlantJoints(), Joints({0.6f})), 0.5 * M_PI / 180);
  EXPECT_LT(rig.plant.PayoutRateMmS().cwiseAbs().maxCoeff(), 0.5);
  const core::CableVector<double> t = rig.plant.Tensions();
  EXPECT_GT(std::fabs(t(0) - t(1)), 10.0) << "the cables carry the load";
  EXPECT_LE(rig.max_command, p.CommandMaxTension());
}

// A load the module knows of (set_known_moment: gravity, the payload) is
// fed forward through the optimum, D = D_known in (5.1): without integral
// action the cables carry it, and the elbow holds its target far closer
// than the PD alone would with the load unknown.
TEST(ModuleController, AKnownLoadIsFedForwardByTheOptimum) {
  const auto settle = [](bool known) {
    Parameters p = FactoryParameters(testing::kElbow);
    p.loop.position_ki = 0.0f;
    CablePlant::Config loaded;
    loaded.load_nm = core::Vec3<double>(0.0, 2.0, 0.0);
    Rig rig(p);
    rig.plant = CablePlant(p, loaded);
    if (known) {
      rig.controller.set_known_moment(
          core::WrenchVector<float>::Constant(1, -2000.0f));
    }
    rig.controller.Engage(Mode::kJointAngles);
    EXPECT_EQ(Target(rig.controller, Joints({0.6f})),
              SetpointResult::kAccepted);
    rig.Run(4.0);
    EXPECT_TRUE(rig.controller.distribution_feasible());
    return JointDistance(rig.PlantJoints(), Joints({0.6f}));
  };
  const double unknown = settle(false);
  const double known = settle(true);
  EXPECT_LT(known, 0.25 * M_PI / 180) << "unknown: " << unknown;
  EXPECT_GT(unknown, 5.0 * known) << "the feed-forward made no difference";
}

TEST(ModuleController, CableLengthSetpointsConverge) {
  Rig rig(FactoryParameters(testing::kWrist));
  rig.controller.Engage(Mode::kCableLengths);
  const core::ModuleGeometry<float>& g = rig.controller.geometry();
  const core::JointVector<float> pose = Joints({0.3f, 0.4f, 0.1f});
  const core::CableVector<float> target =
      core::CableLengths(g, core::ModuleRotation(g, pose));
  ASSERT_TRUE(rig.controller.SetLengthTarget(target));
  rig.Run(3.0);
  EXPECT_TRUE(rig.controller.setpoint().at_target());
  EXPECT_LT(
      (rig.plant.PaidOutMm() - target.cast<double>()).cwiseAbs().maxCoeff(),
      2.0);
  EXPECT_LT(JointDistance(rig.PlantJoints(), pose), 1.5 * M_PI / 180);
  EXPECT_FALSE(rig.controller.SetLengthTarget(-target));
}

// The tension loop with the platform held (as in its homing clamp): each
// cable's measured tension reaches its setpoint; setpoints outside
// [T_min, T_max] are clipped to the bounds.
TEST(ModuleController, TheTensionLoopTracksTensionSetpoints) {
  for (uint8_t node : {testing::kShoulder, testing::kElbow}) {
    Parameters p = FactoryParameters(node);
    CablePlant::Config locked;
    locked.locked_platform = true;
    Rig rig(p);
    rig.plant = CablePlant(p, locked);
    rig.controller.Engage(Mode::kCableTensions);
    const int m = p.cables();
    core::CableVector<float> t(m);
    for (int i = 0; i < m; ++i) t(i) = 20.0f + 10.0f * static_cast<float>(i);
    rig.controller.SetTensionTarget(t);
    rig.Run(2.0);
    const core::CableVector<double> measured = rig.plant.Tensions();
    for (int i = 0; i < m; ++i) {
      EXPECT_NEAR(measured(i), t(i), 0.5) << int{node} << " cable " << i;
    }
    EXPECT_TRUE(rig.controller.target_reached());
    EXPECT_FALSE(rig.controller.position_control());
    t.setConstant(1000.0f);
    t(0) = 0.0f;
    rig.controller.SetTensionTarget(t);
    rig.Run(2.0);
    const core::CableVector<double> clipped = rig.plant.Tensions();
    EXPECT_NEAR(clipped(0), p.limits.min_tension_n, 0.5);
    EXPECT_NEAR(clipped(1), p.CommandMaxTension(), 1.0);
    EXPECT_LE(rig.max_command, p.CommandMaxTension());
    EXPECT_GE(rig.min_command, p.limits.min_tension_n);
  }
}

// A module enabled with slack cables (drums that turned free while
// unpowered) first takes the slack up, holding the pose the FK fits best,
// and only then starts position control from the taut cables: no
// following error is left to fault on (take_up.h), and a setpoint sent
// with the enable is started then, not lost.
TEST(ModuleController, SlackIsTakenUpBeforePositionControlStarts) {
  for (uint8_t node : {testing::kShoulder, testing::kElbow, testing::kWrist}) {
    Rig rig(FactoryParameters(node));
    const int m = rig.p.cables();
    for (int i = 0; i < m; i += 2) rig.plant.PayOut(i, 8.0 + i);
    rig.plant.Write(&rig.encoders, &rig.sensors);
    rig.controller.Sense(rig.encoders, rig.sensors, kDt);
    rig.controller.Engage(Mode::kJointAngles);
    ASSERT_TRUE(rig.controller.taking_up()) << int{node};
    EXPECT_FALSE(rig.controller.target_reached());
    const core::JointVector<float> target =
        node == testing::kElbow ? Joints({0.5f}) : Joints({0.5f, 0.3f, 0.1f});
    EXPECT_EQ(Target(rig.controller, target), SetpointResult::kAccepted);
    int took = -1;
    rig.Run(1.0, [&](int k) {
      if (took < 0 && !rig.controller.taking_up()) took = k;
    });
    ASSERT_GE(took, 0) << int{node};
    EXPECT_LT(took * kDt, 0.5) << int{node};
    rig.Run(3.0);
    EXPECT_LT(JointDistance(rig.PlantJoints(), target), 3.0 * M_PI / 180)
        << int{node};
    EXPECT_LT(rig.controller.following().cwiseAbs().maxCoeff(),
              rig.p.limits.following_error_mm);
    EXPECT_GE(rig.plant.Tensions().minCoeff(),
              0.9 * rig.p.limits.min_tension_n);
    EXPECT_GE(rig.min_command, rig.p.limits.min_tension_n);
    EXPECT_LE(rig.max_command, rig.p.CommandMaxTension());
  }
}

// A quick stop while the slack is still being taken up keeps taking it up,
// then holds the pose the taut cables give, and drops the pending setpoint.
TEST(ModuleController, QuickStopDuringTheTakeUpHoldsWhereTheCablesComeTaut) {
  Rig rig(FactoryParameters(testing::kElbow));
  rig.plant.PayOut(1, 10.0);
  rig.plant.Write(&rig.encoders, &rig.sensors);
  rig.controller.Sense(rig.encoders, rig.sensors, kDt);
  rig.controller.Engage(Mode::kJointAngles);
  ASSERT_EQ(Target(rig.controller, Joints({1.0f})), SetpointResult::kAccepted);
  rig.Run(0.005);
  ASSERT_TRUE(rig.controller.taking_up());
  rig.controller.Hold();
  EXPECT_EQ(Target(rig.controller, Joints({0.5f})), SetpointResult::kIgnored);
  rig.Run(2.0);
  EXPECT_FALSE(rig.controller.taking_up());
  EXPECT_TRUE(rig.controller.setpoint().at_target());
  const float held = rig.controller.setpoint().joints()(0);
  EXPECT_LT(std::fabs(held), 0.1f) << "not the pending 1 rad";
  EXPECT_NEAR(rig.PlantJoints()(0), held, 1.5 * M_PI / 180);
  EXPECT_GE(rig.plant.Tensions().minCoeff(), 0.9 * rig.p.limits.min_tension_n);
}

// In mode -3 the tension loop is the take-up: it starts at once.
TEST(ModuleController, TensionModeNeedsNoTakeUp) {
  Rig rig(FactoryParameters(testing::kElbow));
  rig.plant.PayOut(0, 8.0);
  rig.controller.Engage(Mode::kCableTensions);
  EXPECT_FALSE(rig.controller.taking_up());
}

TEST(ModuleController, QuickStopHoldsThePoseReachedSoFar) {
  Rig rig(FactoryParameters(testing::kElbow));
  rig.controller.Engage(Mode::kJointAngles);
  ASSERT_EQ(Target(rig.controller, Joints({1.2f})), SetpointResult::kAccepted);
  rig.Run(0.4);  // part of the way at 1 rad/s
  rig.controller.Hold();
  const float held = rig.controller.setpoint().joints()(0);
  EXPECT_GT(held, 0.2f);
  EXPECT_LT(held, 0.6f);
  // Setpoints are ignored while holding.
  EXPECT_EQ(Target(rig.controller, Joints({0.1f})), SetpointResult::kIgnored);
  rig.Run(2.0);
  EXPECT_NEAR(rig.PlantJoints()(0), held, 1.5 * M_PI / 180);
  EXPECT_FLOAT_EQ(rig.controller.setpoint().joints()(0), held);
  EXPECT_LT(rig.plant.PayoutRateMmS().cwiseAbs().maxCoeff(), 1.0);
}

// Leaving a quick stop under load (the elbow carrying 2 N m, the PID's
// integrator holding it): Resume goes on from the held reference with the
// loop's effort, so the platform does not move; starting afresh (Engage)
// clears the integrator and re-references at the measured pose, and the
// platform sags. Afterwards setpoints are taken again.
TEST(ModuleController, ResumingAQuickStopUnderLoadDoesNotSag) {
  for (bool resume : {true, false}) {
    Parameters p = FactoryParameters(testing::kElbow);
    p.loop.position_ki = 20.0f;
    CablePlant::Config loaded;
    loaded.load_nm = core::Vec3<double>(0.0, 2.0, 0.0);
    Rig rig(p);
    rig.plant = CablePlant(p, loaded);
    rig.controller.Engage(Mode::kJointAngles);
    ASSERT_EQ(Target(rig.controller, Joints({0.6f})),
              SetpointResult::kAccepted);
    rig.Run(5.0);
    rig.controller.Hold();
    rig.Run(1.0);
    const double held = rig.PlantJoints()(0);
    if (resume) {
      rig.controller.Resume(Mode::kJointAngles);
    } else {
      rig.controller.Engage(Mode::kJointAngles);
    }
    double moved = 0.0;
    rig.Run(1.0, [&](int) {
      moved = std::fmax(moved, std::fabs(rig.PlantJoints()(0) - held));
    });
    if (resume) {
      EXPECT_LT(moved, 0.5e-3) << "resuming moved the loaded elbow";
      EXPECT_FALSE(rig.controller.taking_up());
      ASSERT_EQ(Target(rig.controller, Joints({0.8f})),
                SetpointResult::kAccepted);
      rig.Run(3.0);
      EXPECT_LT(JointDistance(rig.PlantJoints(), Joints({0.8f})),
                0.5 * M_PI / 180);
    } else {
      EXPECT_GT(moved, 10e-3) << "the sag Resume avoids";
    }
  }
}

// Resume engages afresh where there is no position hold to go on from:
// another mode than the held one.
TEST(ModuleController, ResumingInAnotherModeEngagesAfresh) {
  Rig rig(FactoryParameters(testing::kElbow));
  rig.controller.Engage(Mode::kJointAngles);
  rig.Run(0.5);
  rig.controller.Hold();
  rig.controller.Resume(Mode::kCableLengths);
  EXPECT_EQ(rig.controller.mode(), Mode::kCableLengths);
  EXPECT_TRUE(rig.controller.taking_up());  // as every fresh engage
}

TEST(ModuleController, QuickStopInTensionModeHoldsTheMeasuredLengths) {
  Parameters p = FactoryParameters(testing::kElbow);
  Rig rig(p);
  rig.controller.Engage(Mode::kCableTensions);
  core::CableVector<float> t(2);
  t << 30.0f, 30.0f;
  rig.controller.SetTensionTarget(t);
  rig.Run(0.2);
  rig.controller.Hold();
  EXPECT_TRUE(rig.controller.position_control());
  const core::CableVector<float> held = rig.controller.setpoint().lengths();
  rig.Run(1.0);
  EXPECT_LT((rig.plant.PaidOutMm() - held.cast<double>()).cwiseAbs().maxCoeff(),
            2.0);
}

TEST(ModuleController, UnsafeJointSetpointsAreRefused) {
  Rig rig(FactoryParameters(testing::kElbow));
  rig.controller.Engage(Mode::kJointAngles);
  int joint = -1;
  EXPECT_EQ(rig.controller.SetJointTarget(Joints({-0.2f}), &joint),
            SetpointResult::kOutOfLimits);  // alpha < 0
  EXPECT_EQ(joint, 0);
  EXPECT_EQ(Target(rig.controller, Joints({2.5f})),
            SetpointResult::kOutOfLimits);  // > 140 deg
  EXPECT_EQ(Target(rig.controller, Joints({NAN})),
            SetpointResult::kOutOfLimits);
  Rig shoulder(FactoryParameters(testing::kShoulder));
  shoulder.controller.Engage(Mode::kJointAngles);
  EXPECT_EQ(
      shoulder.controller.SetJointTarget(Joints({0.0f, 0.5f, 1.7f}), &joint),
      SetpointResult::kOutOfLimits);
  EXPECT_EQ(joint, 2);  // |sigma| <= 90 deg
  EXPECT_EQ(
      shoulder.controller.SetJointTarget(Joints({0.0f, 2.5f, 0.0f}), &joint),
      SetpointResult::kOutOfLimits);
  EXPECT_EQ(joint, 1);  // theta <= 140 deg
  EXPECT_EQ(Target(shoulder.controller, Joints({0.0f, 0.5f, 0.0f})),
            SetpointResult::kAccepted);
  // Within the wrist's limits (theta <= 90 deg) but not tension-closed.
  Rig wrist(FactoryParameters(testing::kWrist));
  wrist.controller.Engage(Mode::kJointAngles);
  EXPECT_EQ(
      wrist.controller.SetJointTarget(Joints({-1.0f, 1.5f, -0.4f}), &joint),
      SetpointResult::kNotTensionClosed);
  EXPECT_EQ(joint, -1);
  // Joint setpoints mean nothing in mode -2.
  wrist.controller.Engage(Mode::kCableLengths);
  EXPECT_EQ(Target(wrist.controller, Joints({0.0f, 0.5f, 0.0f})),
            SetpointResult::kIgnored);
}

// Random setpoints: whatever happens, every command stays within
// [T_min, T_max] and every reference within the spooling speed.
TEST(ModuleController, NoCommandEverLeavesTheTensionBounds) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (uint8_t node : {testing::kShoulder, testing::kElbow, testing::kWrist}) {
    Parameters p = FactoryParameters(node);
    p.loop.position_kp = 50.0f;  // stiff, to reach the clips often
    p.loop.position_ki = 30.0f;
    SetpointGenerator::Limits limits;
    limits.max_joint_rate_rad_s = 5.0f;
    Rig rig(p, limits);
    rig.controller.Engage(Mode::kJointAngles);
    const auto& lim = rig.controller.geometry().limits;
    int accepted = 0;
    rig.Run(3.0, [&](int k) {
      if (k % 300 != 0) return;
      const int n = rig.controller.geometry().dof();
      core::JointVector<float> q(n);
      for (int j = 0; j < n; ++j) {
        const float lo = std::fmax(lim.lower(j), -1.2f);
        const float hi = std::fmin(lim.upper(j), 1.2f);
        q(j) = lo + (hi - lo) * u(rng);
      }
      accepted += Target(rig.controller, q) == SetpointResult::kAccepted;
    });
    EXPECT_GT(accepted, 3) << int{node};
    EXPECT_GE(rig.min_command, p.limits.min_tension_n) << int{node};
    EXPECT_LE(rig.max_command, p.CommandMaxTension()) << int{node};
    EXPECT_LE(rig.max_ref_speed, p.actuation.max_speed_mm_s * 1.001f);
  }
}

TEST(ModuleController, SensingConvertsCountsAndVolts) {
  Parameters p = FactoryParameters(testing::kElbow);
  testing::FakeEncoders enc;
  testing::FakeTensionSensors sensors;
  enc.counts[0] = 1000;  // home here
  enc.counts[1] = -50;
  ModuleController c;
  c.Configure(p, {}, enc);
  enc.counts[0] = 1000 + 2546;  // wound in: 2546 counts ~ 10 mm
  enc.counts[1] = -50 - 1273;   // paid out ~ 5 mm
  sensors.volts[0] = 2.0f;      // 25 N/V (EDS default gain)
  sensors.volts[1] = 0.4f;
  c.Sense(enc, sensors, kDt);
  const double per_count = 2 * M_PI * 10.0 / 16000.0;
  // The free cable the counts give, stretched by T/k' (4.11; k' = 5e4 N).
  EXPECT_NEAR(
      c.measurement().length(0),
      (p.geometry.home_length_mm[0] - 2546 * per_count) * (1.0 + 50.0 / 5e4),
      1e-3);
  EXPECT_NEAR(
      c.measurement().length(1),
      (p.geometry.home_length_mm[1] + 1273 * per_count) * (1.0 + 10.0 / 5e4),
      1e-3);
  EXPECT_NEAR(c.measurement().tension(0), 50.0f, 1e-4f);
  EXPECT_NEAR(c.measurement().tension(1), 10.0f, 1e-4f);
}

// The hybrid law (§5.3.1, 0x2070 sub 2 = 0), the default, with the gains it
// needs as the EDS defaults (position Kp 20 N/mm, Kd 0.3 N s/mm, tension Kp
// 0.3): n position cables hold the pose against the constant tensions of the
// other m - n, so a soft position loop (Kp 5, the default before) let the
// force cables' tensions, which do not follow a pose error, push the wrist
// over into another pose; the tension PI's Kp 1 rang on this plant's stiff
// cables.
class HybridLaw : public ::testing::TestWithParam<int> {};

// Each module reaches its target under the hybrid law: n cables on
// position (readable as 0x2204) with N_force well conditioned (0x2205), the
// other m - n at their optimal tensions within 10 %, every command within
// [T_min, T_max], the platform within 3 degrees (a PD, as above).
TEST_P(HybridLaw, EachModuleReachesItsTarget) {
  const Case c = FarTarget(GetParam());
  Rig rig(FactoryParameters(c.node));
  rig.controller.Engage(Mode::kJointAngles);
  ASSERT_EQ(Target(rig.controller, c.target), SetpointResult::kAccepted);
  rig.Run(4.0);
  const ModuleController& mc = rig.controller;
  const core::CableMask position = mc.position_cables();
  EXPECT_EQ(core::CountCables(position), rig.p.dof());
  EXPECT_GT(mc.conditioning(), 0.3f);
  EXPECT_LT(JointDistance(rig.PlantJoints(), c.target), 3.0 * M_PI / 180);
  EXPECT_GE(rig.min_command, rig.p.limits.min_tension_n);
  EXPECT_LE(rig.max_command, rig.p.CommandMaxTension());
  const core::CableVector<double> t = rig.plant.Tensions();
  for (int i = 0; i < rig.p.cables(); ++i) {
    if (position & (1u << i)) continue;
    EXPECT_NEAR(t(i), mc.feedforward()(i), 0.1 * mc.feedforward()(i)) << i;
  }
}

INSTANTIATE_TEST_SUITE_P(PrototypeModules, HybridLaw,
                         ::testing::Values(0, 1, 2));

// A load no model knows (2 N m on the elbow) is carried under the hybrid
// law: the position cable's integral action becomes the wrench D the
// optimum distributes (5.1), so the force cable takes its share and the
// position cable is not left to carry it alone down to T_min. D converges
// to the moment that balances the load, A t = D (§4.3), and the elbow
// holds its target.
TEST(HybridLawLoad, AnUnknownLoadBecomesTheWrenchTheOptimumCarries) {
  Parameters p = FactoryParameters(testing::kElbow);
  p.loop.position_ki = 20.0f;
  CablePlant::Config loaded;
  loaded.load_nm = core::Vec3<double>(0.0, 2.0, 0.0);
  Rig rig(p);
  rig.plant = CablePlant(p, loaded);
  rig.controller.Engage(Mode::kJointAngles);
  ASSERT_EQ(Target(rig.controller, Joints({0.6f})), SetpointResult::kAccepted);
  rig.Run(6.0);
  EXPECT_LT(JointDistance(rig.PlantJoints(), Joints({0.6f})), 0.5 * M_PI / 180);
  EXPECT_EQ(core::CountCables(rig.controller.position_cables()), 1);
  ASSERT_EQ(rig.controller.wrench().size(), 1);
  EXPECT_NEAR(rig.controller.wrench()(0), -2000.0f, 100.0f);
  EXPECT_TRUE(rig.controller.distribution_feasible());
  EXPECT_GE(rig.min_command, p.limits.min_tension_n);
}

// The hybrid law is the default position law, with its gains (above).
TEST(HybridLawLoad, TheHybridLawIsTheDefault) {
  const Parameters p = FactoryParameters(testing::kShoulder);
  EXPECT_EQ(p.distribution.law, ControlLaw::kHybrid);
  EXPECT_EQ(p.loop.position_kp, 20.0f);
  EXPECT_EQ(p.loop.position_kd, 0.3f);
  EXPECT_EQ(p.loop.tension_kp, 0.3f);
}

// The all-position law (0x2070 sub 2 = 1) has every cable on position and
// reports no conditioning: there is no N_force to condition.
TEST(HybridLawLoad, TheAllPositionLawKeepsEveryCableOnPosition) {
  Parameters p = FactoryParameters(testing::kShoulder);
  p.distribution.law = ControlLaw::kPosition;
  Rig rig(p);
  rig.controller.Engage(Mode::kJointAngles);
  ASSERT_EQ(Target(rig.controller, Joints({0.3f, 0.2f, 0.1f})),
            SetpointResult::kAccepted);
  rig.Run(1.0);
  EXPECT_EQ(rig.controller.position_cables(), 0x3f);
  EXPECT_EQ(rig.controller.conditioning(), 0.0f);
}

// 0x2081 sub 1: the calibrated tension signal goes through a first-order
// low-pass, starting from the first sample; with the default 0 it is the
// calibrated signal as it is (SensingConvertsCountsAndVolts).
TEST(ModuleController, TheTensionSignalIsLowPassFiltered) {
  Parameters p = FactoryParameters(testing::kElbow);
  p.filters.tension_cutoff_hz = 20.0f;
  ASSERT_EQ(Validate(p), ParamError::kOk);
  testing::FakeEncoders enc;
  testing::FakeTensionSensors sensors;
  ModuleController c;
  c.Configure(p, {}, enc);
  sensors.volts[0] = 2.0f;  // 50 N at the EDS gain of 25 N/V
  c.Sense(enc, sensors, kDt);
  EXPECT_NEAR(c.measurement().tension(0), 50.0f, 1e-4f);
  sensors.volts[0] = 4.0f;  // a step to 100 N
  c.Sense(enc, sensors, kDt);
  const double a = 1.0 - std::exp(-2.0 * M_PI * 20.0 * 1e-3);
  EXPECT_NEAR(c.measurement().tension(0), 50.0 + 50.0 * a, 1e-3);
  for (int k = 0; k < 99; ++k) c.Sense(enc, sensors, kDt);
  EXPECT_NEAR(c.measurement().tension(0), 100.0 - 50.0 * std::exp(-4.0 * M_PI),
              1e-2);
}

// The tension loop closes on the filtered signal. The filter's lag costs
// phase: on this stiff plant a Kp of 1 (the default before 0.3) goes
// unstable below a cut-off of about 300 Hz, while a Kp of 0.2 tracks through
// 20-200 Hz
// (docs/control.md, Tunables).
TEST(ModuleController, TheTensionLoopTracksThroughTheFilter) {
  Parameters p = FactoryParameters(testing::kElbow);
  p.filters.tension_cutoff_hz = 50.0f;
  p.loop.tension_kp = 0.2f;
  CablePlant::Config locked;
  locked.locked_platform = true;
  Rig rig(p);
  rig.plant = CablePlant(p, locked);
  rig.controller.Engage(Mode::kCableTensions);
  const core::CableVector<float> t =
      core::CableVector<float>::Constant(p.cables(), 40.0f);
  rig.controller.SetTensionTarget(t);
  rig.Run(2.0);
  const core::CableVector<double> measured = rig.plant.Tensions();
  for (int i = 0; i < p.cables(); ++i) EXPECT_NEAR(measured(i), 40.0, 0.5);
}

}  // namespace
}  // namespace cdra::app
