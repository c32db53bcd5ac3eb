#pragma once
// The values of common.xml's enums that mavoid's link sends or acts on.
#include <cstdint>

namespace mavoid::link::mav {

// MAV_TYPE, MAV_AUTOPILOT, MAV_COMPONENT
inline constexpr std::uint8_t kTypeFixedWing = 1, kTypeGcs = 6;
inline constexpr std::uint8_t kAutopilotGeneric = 0, kAutopilotInvalid = 8;
inline constexpr std::uint8_t kCompAutopilot1 = 1, kCompMissionPlanner = 190;
// MAV_MODE_FLAG
inline constexpr std::uint8_t kModeFlagCustomModeEnabled = 1, kModeFlagAutoEnabled = 4, kModeFlagGuidedEnabled = 8,
                              kModeFlagStabilizeEnabled = 16, kModeFlagSafetyArmed = 128;
// MAV_STATE
inline constexpr std::uint8_t kStateStandby = 3, kStateActive = 4, kStateCritical = 5, kStateEmergency = 6,
                              kStatePoweroff = 7;
// MAV_MISSION_TYPE
inline constexpr std::uint8_t kMissionTypeMission = 0, kMissionTypeFence = 1, kMissionTypeRally = 2,
                              kMissionTypeAll = 255;
// MAV_MISSION_RESULT
inline constexpr std::uint8_t kMissionAccepted = 0, kMissionError = 1, kMissionUnsupportedFrame = 2,
                              kMissionUnsupported = 3, kMissionNoSpace = 4, kMissionInvalid = 5,
                              kMissionInvalidSequence = 13, kMissionDenied = 14, kMissionOperationCancelled = 15;
// MAV_FRAME
inline constexpr std::uint8_t kFrameGlobal = 0, kFrameMission = 2, kFrameGlobalRelativeAlt = 3, kFrameGlobalInt = 5,
                              kFrameGlobalRelativeAltInt = 6;
// MAV_CMD
inline constexpr std::uint16_t kCmdNavWaypoint = 16, kCmdNavLoiterUnlim = 17, kCmdNavReturnToLaunch = 20,
                               kCmdNavTakeoff = 22, kCmdDoSetMode = 176, kCmdDoSetHome = 179,
                               kCmdDoPauseContinue = 193, kCmdMissionStart = 300, kCmdComponentArmDisarm = 400,
                               kCmdSetMessageInterval = 511, kCmdRequestMessage = 512,
                               kCmdRequestAutopilotCapabilities = 520;
// MAV_RESULT
inline constexpr std::uint8_t kResultAccepted = 0, kResultTemporarilyRejected = 1, kResultDenied = 2,
                              kResultUnsupported = 3, kResultFailed = 4;
// MAV_SEVERITY
inline constexpr std::uint8_t kSeverityEmergency = 0, kSeverityCritical = 2, kSeverityError = 3,
                              kSeverityWarning = 4, kSeverityNotice = 5, kSeverityInfo = 6;
// MAV_DISTANCE_SENSOR, MAV_SENSOR_ORIENTATION
inline constexpr std::uint8_t kDistanceSensorLaser = 0, kSensorRotationCustom = 100;
// GPS_FIX_TYPE
inline constexpr std::uint8_t kGpsFix3d = 3;
// MAV_SYS_STATUS_SENSOR bits
inline constexpr std::uint32_t kSensor3dGyro = 0x1, kSensor3dAccel = 0x2, kSensorAbsolutePressure = 0x8,
                               kSensorDifferentialPressure = 0x10, kSensorGps = 0x20,
                               kSensorLaserPosition = 0x100, kSensorAngularRateControl = 0x400,
                               kSensorAttitudeStabilization = 0x800, kSensorYawPosition = 0x1000,
                               kSensorAltitudeControl = 0x2000, kSensorXyPositionControl = 0x4000,
                               kSensorMotorOutputs = 0x8000, kSensorAhrs = 0x200000;

}  // namespace mavoid::link::mav
