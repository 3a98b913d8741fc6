// The plant model's parts and the whole module plant: closed-form cases,
// the statics of (4.1), conservation laws of the integration, and the
// units the firmware reads (encoder counts, sensor volts).
#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <random>
#include <utility>

#include "cable.h"
#include "cdra/core/cable_kinematics.h"
#include "cdra/core/lie.h"
#include "cdra/generated/prototype_arm.h"
#include "encoder.h"
#include "module_plant.h"
#include "motor.h"
#include "platform.h"
#include "tension_sensor.h"
#include "transmission.h"

namespace cdra::sim {
namespace {

constexpr double kPi = 3.141592653589793;

core::ModuleGeometry<double> Module(int index) {
  return generated::PrototypeArm<double>().module[index];
}

// --- Cable ------------------------------------------------------------------

TEST(ElasticCableTest, SlackCarriesNothing) {
  const ElasticCable c(CableParams{});
  EXPECT_EQ(c.Tension(0.100, 0.0, 0.101, 0.0), 0.0);
  EXPECT_EQ(c.Tension(0.100, 0.0, 0.100, 0.0), 0.0);
  // Slack and stretching fast: still nothing (no damping while slack).
  EXPECT_EQ(c.Tension(0.100, 5.0, 0.101, 0.0), 0.0);
}

TEST(ElasticCableTest, TautIsASpringOfStiffnessKPrimeOverLength) {
  CableParams p;
  p.damping_beta_s = 0.0;
  const ElasticCable c(p);
  // (4.11): k = k' / l0; 0.1 mm of stretch on 150 mm.
  const double l0 = 0.150;
  EXPECT_NEAR(c.Tension(l0 + 1e-4, 0.0, l0, 0.0), p.k_prime_n / l0 * 1e-4,
              1e-9);
  // Twice the stretch, twice the tension; twice the length, half.
  EXPECT_NEAR(c.Tension(l0 + 2e-4, 0.0, l0, 0.0),
              2.0 * c.Tension(l0 + 1e-4, 0.0, l0, 0.0), 1e-9);
  EXPECT_NEAR(c.Tension(2 * l0 + 1e-4, 0.0, 2 * l0, 0.0),
              0.5 * c.Tension(l0 + 1e-4, 0.0, l0, 0.0), 1e-9);
}

TEST(ElasticCableTest, DampingOnlyWhileTautAndNeverPushes) {
  const CableParams p;
  const ElasticCable c(p);
  const double l0 = 0.150, stretch = 1e-4;
  const double spring = p.k_prime_n / l0 * stretch;
  // Stretching at 0.1 m/s adds beta k l_dot.
  EXPECT_NEAR(c.Tension(l0 + stretch, 0.1, l0, 0.0),
              spring + p.k_prime_n / l0 * p.damping_beta_s * 0.1, 1e-9);
  // Paying out cable (l0 growing) relaxes it like shortening the path.
  EXPECT_NEAR(c.Tension(l0 + stretch, 0.0, l0, 0.1),
              c.Tension(l0 + stretch, -0.1, l0, 0.0), 1e-9);
  // Relaxing fast: the damping would push; the cable goes to zero instead.
  EXPECT_EQ(c.Tension(l0 + stretch, -10.0, l0, 0.0), 0.0);
}

// --- Motor, transmission, encoder, sensor -----------------------------------

TEST(MotorTest, ConstantTorqueAcceleratesAsJThetaDotDotEqualsTau) {
  MotorParams p;
  p.viscous_friction_nm_s = 0.0;
  Motor m(p);
  const double tau = 0.01, dt = 1e-4;
  const int steps = 10000;
  for (int k = 0; k < steps; ++k) m.Step(tau, 0.0, dt);
  const double t = steps * dt;
  EXPECT_NEAR(m.velocity(), tau / p.rotor_inertia_kg_m2 * t, 1e-9);
  // Semi-implicit Euler overshoots theta by a/2 t dt.
  const double a = tau / p.rotor_inertia_kg_m2;
  EXPECT_NEAR(m.angle(), 0.5 * a * t * t, 0.5 * a * t * dt * 1.001);
}

TEST(MotorTest, FrictionGivesTerminalSpeedTorqueOverB) {
  const MotorParams p;
  Motor m(p);
  const double tau = 0.012, load = 0.002;
  for (int k = 0; k < 20000; ++k) m.Step(tau, load, 1e-4);  // 2 s >> J / b
  EXPECT_NEAR(m.velocity(), (tau - load) / p.viscous_friction_nm_s, 1e-6);
}

TEST(TransmissionTest, FourMotorTurnsWindOneDrumCircumference) {
  const Transmission t;
  EXPECT_NEAR(t.Wound(4 * 2 * kPi), 2 * kPi * 0.010, 1e-12);
  // protocol/README.md: 250 N is 0.625 N m at the motor.
  EXPECT_NEAR(t.MotorLoad(250.0), 0.625, 1e-12);
}

TEST(EncoderTest, FourThousandCountsPerMotorTurnToTheNearestCount) {
  const Encoder e;
  const double count = 2 * kPi / 4000;
  EXPECT_EQ(e.Counts(0.0), 0);
  EXPECT_EQ(e.Counts(2 * kPi), 4000);
  EXPECT_EQ(e.Counts(-2 * kPi), -4000);
  EXPECT_EQ(e.Counts(0.4 * count), 0);
  EXPECT_EQ(e.Counts(-0.4 * count), 0);
  EXPECT_EQ(e.Counts(0.6 * count), 1);
  EXPECT_EQ(e.Counts(-0.6 * count), -1);
  // One count of cable: 2 pi 10 mm / 16000 = 0.0039 mm (protocol/README.md).
  const Transmission t;
  EXPECT_NEAR(t.Wound(2 * kPi / 4000) * 1e3, 2 * kPi * 10.0 / 16000.0, 1e-12);
}

TEST(TensionSensorTest, ReadsTensionOverGainPlusOffset) {
  TensionSensorParams p;
  p.gain_n_per_v = 20.0;
  p.offset_v = 0.3;
  TensionSensor s(p);
  std::mt19937 rng(7);
  EXPECT_FLOAT_EQ(s.Read(100.0, rng), 100.0f / 20.0f + 0.3f);
  // Inverse of the firmware's calibration T = gain (U - offset).
  EXPECT_NEAR(p.gain_n_per_v * (s.Read(42.0, rng) - p.offset_v), 42.0, 1e-4);
}

TEST(TensionSensorTest, NoiseHasTheGivenStandardDeviationInNewtons) {
  TensionSensorParams p;
  p.noise_n = 0.5;
  TensionSensor s(p);
  std::mt19937 rng(3);
  const int n = 20000;
  double sum = 0.0, sum2 = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = p.gain_n_per_v * s.Read(10.0, rng) - 10.0;
    sum += t;
    sum2 += t * t;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 4 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.5, 0.02);
}

// --- Platform
// -----------------------------------------------------------------

TEST(PlatformTest, RevoluteTurnsAboutYOnlyUnderAConstantMoment) {
  PlatformParams p;
  p.damping_nm_s = 0.0;
  Platform body(core::JointType::kRevolute, p);
  const double m_y = 0.02, dt = 1e-4;
  const int steps = 5000;
  // x and z moments are taken by the joint.
  for (int k = 0; k < steps; ++k)
    body.Step(Eigen::Vector3d(1.0, m_y, -2.0), dt);
  const double t = steps * dt;
  const double alpha = std::atan2(body.rotation()(0, 2), body.rotation()(0, 0));
  const double a = m_y / p.inertia_kg_m2.y();
  EXPECT_NEAR(alpha, 0.5 * a * t * t, 0.5 * a * t * dt * 1.001);
  EXPECT_NEAR((body.rotation() - core::Ry<double>(alpha)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(body.angular_velocity().y(), a * t, 1e-9);
  EXPECT_EQ(body.angular_velocity().x(), 0.0);
  EXPECT_EQ(body.angular_velocity().z(), 0.0);
}

TEST(PlatformTest, DampingSlowsAsExpMinusCOverI) {
  PlatformParams p;
  p.damping_nm_s = 0.05;
  Platform body(core::JointType::kRevolute, p);
  body.set_state(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.0, 1.0, 0.0));
  const double dt = 1e-4;
  for (int k = 0; k < 1000; ++k) body.Step(Eigen::Vector3d::Zero(), dt);
  // Implicit damping: (1 + dt c / I)^-n, about exp(-c t / I).
  EXPECT_NEAR(body.angular_velocity().y(),
              std::exp(-p.damping_nm_s / p.inertia_kg_m2.y() * 0.1), 1e-3);
}

TEST(PlatformTest, FreeSphericalBodyKeepsAngularMomentumAndEnergy) {
  PlatformParams p;
  p.damping_nm_s = 0.0;
  p.inertia_kg_m2 = Eigen::Vector3d(0.02, 0.015, 0.005);
  Platform body(core::JointType::kSpherical, p);
  body.set_state(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.3, 2.0, 1.0));
  const auto momentum = [&] {
    const Eigen::Matrix3d r = body.rotation();
    const Eigen::Vector3d w_body = r.transpose() * body.angular_velocity();
    return Eigen::Vector3d(r * p.inertia_kg_m2.cwiseProduct(w_body));
  };
  const Eigen::Vector3d h0 = momentum();
  const double e0 = body.KineticEnergy();
  for (int k = 0; k < 20000; ++k) body.Step(Eigen::Vector3d::Zero(), 1e-4);
  // The gyroscopic term moves the spin axis (the body tumbles) ...
  EXPECT_GT((body.rotation() - Eigen::Matrix3d::Identity()).norm(), 0.5);
  // ... while what is conserved stays so, to the integrator's O(dt).
  EXPECT_NEAR((momentum() - h0).norm() / h0.norm(), 0.0, 2e-3);
  EXPECT_NEAR(body.KineticEnergy() / e0, 1.0, 2e-3);
  // The orientation stays a rotation.
  EXPECT_NEAR((body.rotation() * body.rotation().transpose() -
               Eigen::Matrix3d::Identity())
                  .norm(),
              0.0, 1e-12);
}

// --- The module plant -------------------------------------------------------

class ModulePlantTest : public ::testing::TestWithParam<int> {};

TEST_P(ModulePlantTest, PowersOnAtHomeWithEveryCableJustTaut) {
  const core::ModuleGeometry<double> g = Module(GetParam());
  ModulePlant plant(g, PlantParams{});
  const core::CableVector<double> home =
      core::CableLengths(g, Eigen::Matrix3d::Identity().eval());
  ASSERT_EQ(plant.cables(), g.cables());
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_EQ(plant.EncoderCounts(i), 0);
    EXPECT_NEAR(plant.length_mm(i), home(i), 1e-9);
    EXPECT_NEAR(plant.free_length_mm(i), home(i), 1e-9);
    EXPECT_FLOAT_EQ(plant.SensorReading(i), 0.0f);
  }
  // Untouched, nothing moves.
  for (int k = 0; k < 1000; ++k) plant.Step();
  EXPECT_EQ(plant.time_us(), 1000u * plant.step_us());
  EXPECT_NEAR((plant.rotation() - Eigen::Matrix3d::Identity()).norm(), 0.0,
              1e-15);
  for (int i = 0; i < plant.cables(); ++i) EXPECT_EQ(plant.tension(i), 0.0);
}

// Winds every cable in by the stretch that gives tension t_i.
void Pretension(ModulePlant* plant, const PlantParams& p,
                const core::CableVector<double>& t) {
  for (int i = 0; i < plant->cables(); ++i) {
    const double l = plant->length_mm(i) * 1e-3;
    // t = k' (l - l0) / l0  =>  l0 = k' l / (k' + t).
    const double l0 = p.cable.k_prime_n * l / (p.cable.k_prime_n + t(i));
    const double angle =
        (l - l0) * p.transmission.belt_ratio / p.transmission.drum_radius_m;
    plant->motor(i).set_state(angle, 0.0);
  }
}

TEST_P(ModulePlantTest, TensionsInTheNullSpaceOfAHoldThePlatformStill) {
  const core::ModuleGeometry<double> g = Module(GetParam());
  PlantParams p;
  ModulePlant plant(g, p);
  const core::CableState<double> s =
      core::ComputeCables(g, Eigen::Matrix3d::Identity().eval());
  const core::StructureMatrix<double> a = core::Structure(g, s);
  // Equal tensions projected onto the null space of A: a positive t with
  // A t = 0 (home is tension-closed, §4.3.5), so the cables cancel (4.1).
  const Eigen::MatrixXd ad = a;
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(g.cables());
  const Eigen::VectorXd x =
      ad.completeOrthogonalDecomposition().solve(Eigen::VectorXd(ad * ones));
  core::CableVector<double> t = ones - x;
  ASSERT_GT(t.minCoeff(), 0.0);
  ASSERT_LT((a * t).norm(), 1e-9);
  t *= 20.0 / t.minCoeff();  // at least 20 N in every cable
  Pretension(&plant, p, t);
  // Holding the motors with torques that balance the cables.
  const Transmission tr;
  for (int i = 0; i < plant.cables(); ++i)
    plant.SetTorque(i, tr.MotorLoad(t(i)));
  for (int k = 0; k < 5000; ++k) plant.Step();  // 0.5 s
  EXPECT_LT(core::LogSo3<double>(plant.rotation()).norm(), 1e-6);
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_NEAR(plant.tension(i), t(i), 1e-3 * t(i)) << "cable " << i;
    // The default sensor: 25 N/V, no offset.
    EXPECT_NEAR(25.0 * plant.SensorReading(i), t(i), 1e-3 * t(i));
  }
}

TEST_P(ModulePlantTest, TheCablesTurnThePlatformByTheirMomentAT) {
  const core::ModuleGeometry<double> g = Module(GetParam());
  PlantParams p;
  p.platform.damping_nm_s = 0.0;
  p.cable.damping_beta_s = 0.0;
  ModulePlant plant(g, p);
  core::CableVector<double> t = core::CableVector<double>::Zero(g.cables());
  t(0) = 50.0;  // one cable alone
  Pretension(&plant, p, t);
  plant.Step();
  // After one step from rest: omega = dt I^-1 M, M = A t in N m (mm -> m).
  const core::CableState<double> s =
      core::ComputeCables(g, Eigen::Matrix3d::Identity().eval());
  const core::JointVector<double> moment = core::Structure(g, s) * t * 1e-3;
  const double dt = p.step_us * 1e-6;
  const Eigen::Vector3d w = plant.platform().angular_velocity();
  const Eigen::Vector3d& inertia = p.platform.inertia_kg_m2;
  if (g.type == core::JointType::kRevolute) {
    EXPECT_NEAR(w.y(), dt * moment(0) / inertia.y(), 1e-6 * std::abs(w.y()));
  } else {
    const Eigen::Vector3d expected =
        dt *
        Eigen::Vector3d(moment(0), moment(1), moment(2)).cwiseQuotient(inertia);
    EXPECT_NEAR((w - expected).norm(), 0.0, 1e-6 * expected.norm());
  }
  EXPECT_NEAR(plant.tension(0), 50.0, 1e-9);
}

// The lowest and highest energy, relative to the start, over 2 s of a
// lossless plant ringing from stretched cables and a spinning platform
// (the cables go slack and taut again as it turns).
std::pair<double, double> EnergyBand(int module, uint32_t step_us) {
  PlantParams p;
  p.platform = DefaultPlatform(module);
  p.platform.damping_nm_s = 0.0;
  p.cable.damping_beta_s = 0.0;
  p.motor.viscous_friction_nm_s = 0.0;
  p.step_us = step_us;
  ModulePlant plant(Module(module), p);
  Pretension(&plant, p,
             core::CableVector<double>::Constant(plant.cables(), 30.0));
  plant.platform().set_state(Eigen::Matrix3d::Identity(),
                             Eigen::Vector3d(0.2, 0.5, 0.1));
  const double e0 = plant.Energy();
  double lo = e0, hi = e0;
  for (uint32_t t = 0; t < 2000000; t += step_us) {
    plant.Step();
    lo = std::min(lo, plant.Energy());
    hi = std::max(hi, plant.Energy());
  }
  return {lo / e0, hi / e0};
}

TEST_P(ModulePlantTest, WithoutLossesTheIntegrationKeepsTheEnergy) {
  // Semi-implicit Euler: a bounded oscillation of the energy, no drift (k =
  // k' / l0 is not exactly conservative either, by about the strain).
  const auto [lo, hi] = EnergyBand(GetParam(), 100);
  EXPECT_GT(lo, 0.95);
  EXPECT_LT(hi, 1.01);
  // First order: half the step, half the excursion.
  const auto [lo_half, hi_half] = EnergyBand(GetParam(), 50);
  EXPECT_NEAR((1.0 - lo) / (1.0 - lo_half), 2.0, 0.3);
  EXPECT_LT(hi_half, 1.01);
}

TEST_P(ModulePlantTest, WithTheDefaultLossesARingingPlantSettles) {
  const core::ModuleGeometry<double> g = Module(GetParam());
  PlantParams p;
  p.platform = DefaultPlatform(GetParam());
  ModulePlant plant(g, p);
  Pretension(&plant, p, core::CableVector<double>::Constant(g.cables(), 30.0));
  plant.platform().set_state(Eigen::Matrix3d::Identity(),
                             Eigen::Vector3d(0.2, 0.5, 0.1));
  const double e0 = plant.Energy();
  for (int k = 0; k < 20000; ++k) plant.Step();
  EXPECT_LT(plant.Energy(), 0.5 * e0);
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_TRUE(std::isfinite(plant.tension(i)));
  }
}

TEST_P(ModulePlantTest, WindingAMotorShortensTheFreeCableByTheDrum) {
  const core::ModuleGeometry<double> g = Module(GetParam());
  PlantParams p;
  ModulePlant plant(g, p);
  const double before = plant.free_length_mm(0);
  plant.motor(0).set_state(2 * kPi * 4, 0.0);  // one drum turn
  EXPECT_EQ(plant.EncoderCounts(0), 16000);
  EXPECT_NEAR(before - plant.free_length_mm(0), 2 * kPi * 10.0, 1e-9);
}

// The absolute encoders: a plant that powers on elsewhere reads that pose,
// its cables just taut there.
TEST_P(ModulePlantTest, PowersOnAtItsStartPoseWithTheEncodersReadingIt) {
  const core::ModuleGeometry<double> g = Module(GetParam());
  PlantParams p;
  const bool elbow = g.type == core::JointType::kRevolute;
  p.start_joints =
      elbow ? std::vector<double>{0.3} : std::vector<double>{0.5, 0.2, -0.1};
  ModulePlant plant(g, p);
  for (size_t k = 0; k < p.start_joints.size(); ++k) {
    EXPECT_NEAR(plant.joints()(static_cast<int>(k)), p.start_joints[k], 1e-9);
  }
  const core::CableVector<double> home =
      core::CableLengths(g, Eigen::Matrix3d::Identity().eval());
  const double mm_per_count = 2 * kPi * 10.0 / 16000;
  for (int i = 0; i < plant.cables(); ++i) {
    EXPECT_NEAR(plant.free_length_mm(i), plant.length_mm(i), 1e-9);
    EXPECT_EQ(plant.tension(i), 0.0);
    // l = l_home - counts * mm_per_count, to the count.
    EXPECT_NEAR(home(i) - plant.EncoderCounts(i) * mm_per_count,
                plant.length_mm(i), mm_per_count);
  }
}

// The homing clamps hold the tilt and leave the twist; the elbow's hard
// stop only pushes alpha up.
TEST_P(ModulePlantTest, TheHomingClampsHoldTheTiltButNotTheTwist) {
  const core::ModuleGeometry<double> g = Module(GetParam());
  const bool elbow = g.type == core::JointType::kRevolute;
  const Eigen::Vector3d tilt =
      elbow ? Eigen::Vector3d(0.0, -3.0, 0.0) : Eigen::Vector3d(3.0, 1.5, 0.0);
  const Eigen::Vector3d twist(0.0, 0.0, 3.0);
  // 0.5 s from home spinning at `w`, every drum 20 mm paid out (no cable
  // taut: the platform free but for the clamps).
  const auto run = [&](bool clamps, const Eigen::Vector3d& w) {
    PlantParams p;
    p.homing_clamps = clamps;
    p.joint_stops.enabled = false;  // the clamps alone (arm_plant_test.cc)
    ModulePlant plant(g, p);
    for (int i = 0; i < plant.cables(); ++i) {
      plant.motor(i).set_state(-0.020 / p.transmission.Wound(1.0), 0.0);
    }
    plant.platform().set_state(Eigen::Matrix3d::Identity(), w);
    for (int k = 0; k < 5000; ++k) plant.Step();
    return plant.joints();
  };
  if (elbow) {
    EXPECT_NEAR(run(true, tilt)(0), 0.0, 2e-3);  // stopped at alpha = 0
    EXPECT_LT(run(false, tilt)(0), -0.1);        // no stop: on it goes
    return;
  }
  const core::JointVector<double> q = run(true, tilt + twist);
  EXPECT_NEAR(q(1), 0.0, 2e-3);         // theta held
  EXPECT_GT(q(2), 0.1);                 // the twist turned on
  EXPECT_GT(run(false, tilt)(1), 0.1);  // unclamped it tilts
}

std::string ModuleName(const ::testing::TestParamInfo<int>& info) {
  static const char* const kNames[] = {"Shoulder", "Elbow", "Wrist"};
  return kNames[info.param];
}

INSTANTIATE_TEST_SUITE_P(Modules, ModulePlantTest,
                         ::testing::Values(core::kShoulder, core::kElbow,
                                           core::kWrist),
                         ModuleName);

}  // namespace
}  // namespace cdra::sim
