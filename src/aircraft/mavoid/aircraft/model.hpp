#pragma once
// One interface over the aircraft models, so that a scenario chooses between the 6-DOF
// rigid body (Beard and McLain ch. 3-4) and the guidance-level model of paper eqs. 2-6, and
// everything above (sensors, autopilot, simulation loop) is the same for both.
#include <memory>
#include <string>

#include "mavoid/aircraft/state.hpp"

namespace mavoid::aircraft {

enum class ModelKind { kSixDof, kGuidance };
const char* to_string(ModelKind kind);

// Where a flight starts: a trimmed, wings-level flight at this position, course and airspeed.
struct InitialCondition {
  Vec3 position_ned_m{Vec3::Zero()};
  double course_rad = 0.0;
  double airspeed_mps = 0.0;
  double flight_path_rad = 0.0;  // gamma, positive climbing
};

class AircraftModel {
 public:
  virtual ~AircraftModel() = default;
  [[nodiscard]] virtual ModelKind kind() const = 0;
  // Puts the aircraft at the initial condition in trim for its airspeed (wind taken into
  // account: the heading is set so that the ground course is as asked). Returns an empty
  // string or the reason trim failed.
  virtual std::string reset(const InitialCondition& ic, const Vec3& wind_ned_mps) = 0;
  // Advances by dt_s with the commands held and the wind (NED, m/s) at the aircraft. Gusts
  // arrive as part of wind_ned_mps; their body-axis form is the wind model's business.
  virtual void step(const ActuatorCommands& commands, const Vec3& wind_ned_mps, double dt_s) = 0;
  [[nodiscard]] virtual const AircraftState& state() const = 0;
  // The trim surfaces of the last reset: the autopilot's feed-forward.
  [[nodiscard]] virtual ControlSurfaces trim_surfaces() const = 0;
};

}  // namespace mavoid::aircraft
