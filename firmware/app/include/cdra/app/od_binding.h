// Between the generated object dictionary (protocol/cdra.eds ->
// cdra/canopen/generated/cdra_od.h) and the application: the parameters
// read out of it, the factory geometry written into it, and the process
// values (setpoints, telemetry) in the EDS's scaled integer units (0.01 mm,
// 0.01 N, 1e-4 rad).
#ifndef CDRA_APP_OD_BINDING_H_
#define CDRA_APP_OD_BINDING_H_

#include <cstdint>

#include "cdra/app/module_controller.h"
#include "cdra/app/parameters.h"
#include "cdra/canopen/generated/cdra_od.h"
#include "cdra/core/null_space.h"
#include "cdra/core/position_cables.h"
#include "cdra/core/types.h"

namespace cdra::app {

namespace od = canopen::od;

// EDS units of the process values.
inline constexpr float kLengthUnitMm = 0.01f;
inline constexpr float kTensionUnitN = 0.01f;
inline constexpr float kAngleUnitRad = 1e-4f;
inline constexpr float kAngleRateUnitRadS = 1e-4f;

// The configuration objects 0x2000-0x2086 (read by ReadParameters) and the
// home, 0x2090, 0x2091, 0x2093 (homing.h): refused (SDO 0x08000022) while
// the drives are on, applied when written.
bool IsConfigurationIndex(uint16_t index);

Parameters ReadParameters(const od::Storage& v);

// Writes the module's role and geometry (0x2000, 0x2010-0x2021).
void WriteModule(const ModuleParams& module, const GeometryParams& geometry,
                 od::Storage* v);

core::JointVector<float> JointSetpoint(const od::Storage& v, int dof);
// 0x2120: the joint rates at the joint setpoint (rad/s).
core::JointVector<float> JointRateSetpoint(const od::Storage& v, int dof);
core::CableVector<float> LengthSetpoint(const od::Storage& v, int cables);
core::CableVector<float> TensionSetpoint(const od::Storage& v, int cables);

// 0x2200, 0x2201: measured cable lengths and tensions.
void WriteCableTelemetry(const ModuleMeasurement& m, od::Storage* v);
// 0x2202, 0x2203: joint angles and FK residual.
void WritePoseTelemetry(const ModuleMeasurement& m, od::Storage* v);
// 0x2204, 0x2205: the position cables and the conditioning of N_force.
void WriteDistributionTelemetry(const ModuleController& c, od::Storage* v);

// 0x2208, 0x2209: the lost cables and the estimated external moment (N mm).
void WriteSafetyTelemetry(core::CableMask lost,
                          const core::WrenchVector<float>& moment,
                          od::Storage* v);

// Scaled integers, saturating; NaN gives 0 (signed) or the maximum
// (unsigned: an FK residual of "no pose").
int16_t ToInt16(float value, float unit);
uint16_t ToUint16(float value, float unit);

}  // namespace cdra::app

#endif  // CDRA_APP_OD_BINDING_H_
