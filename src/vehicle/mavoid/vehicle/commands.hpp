#pragma once
// The contract between the flight computer and the airframe, outward half: what the flight
// computer sends down each step. The inward half is vehicle/readings.hpp. Neither side knows the
// other: the flight software (src/flight) reads readings and writes commands, a simulated
// aircraft (src/aircraft) or a real one takes the commands and produces the readings.
#include "mavoid/geometry/vec.hpp"

namespace mavoid::vehicle {

using geometry::Vec2;
using geometry::Vec3;

// Control surface deflections (rad, positive as in Beard and McLain ch. 4: trailing edge down
// for the elevator gives a nose-down moment with a negative C_m_delta_e) and throttle 0..1.
// A flying wing's elevons are the mix of elevator and aileron; the model does the mixing.
struct ControlSurfaces {
  double elevator_rad = 0.0;
  double aileron_rad = 0.0;
  double rudder_rad = 0.0;
  double throttle = 0.0;
};

// Everything the autopilot sends down in one step. A 6-DOF model flies the surfaces; the
// guidance model (paper eqs. 2-6) replaces the inner loops and flies the commanded roll,
// airspeed and altitude through first-order responses. Sending both keeps one interface.
struct ActuatorCommands {
  ControlSurfaces surfaces;
  double roll_cmd_rad = 0.0;
  double pitch_cmd_rad = 0.0;
  double airspeed_cmd_mps = 0.0;
  double altitude_cmd_m = 0.0;
  double climb_rate_cmd_mps = 0.0;  // feed-forward along a climbing leg
};

}  // namespace mavoid::vehicle
