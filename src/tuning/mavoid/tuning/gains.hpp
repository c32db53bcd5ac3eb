#pragma once
// The tools that compute the flight software's parameters from an airframe file: the loop gains
// by successive loop closure on the airframe's transfer functions (Beard and McLain ch. 6), and
// the steepest bank and tightest turn the autopilot holds on it. They run on the ground, before
// flight; the flight software (src/flight) takes their results as parameters and never sees the
// model they came from.
#include <string>

#include "mavoid/aircraft/airframe.hpp"
#include "mavoid/aircraft/guidance_model.hpp"
#include "mavoid/aircraft/rigid_body.hpp"
#include "mavoid/flight/autopilot.hpp"

namespace mavoid::tuning {

using aircraft::Airframe;
using aircraft::GuidanceParams;
using aircraft::TransferFunctions;
using flight::AutopilotGains;
using flight::AutopilotParams;
using vehicle::ControlSurfaces;

// The steepest bank this autopilot holds in a level turn: its roll limit, or less where the
// airframe (given for the 6-DOF model) cannot trim a level turn that steep at the airspeed with
// the angle of attack short of the stall stop, alpha0 - stall_margin_rad (sustained_bank_rad:
// the Aerosonde at 20 m/s holds 58.6 deg, at 15 m/s 21.4 deg).
double holdable_bank_rad(const AutopilotParams& p, const Airframe* airframe);

// The tightest turn radius this autopilot holds in a steady wind of this speed: the radius
// needed downwind at holdable_bank_rad less turn_bank_reserve_rad; infinite when that leaves
// under 1 deg. `mavoid fly` plans with at least this.
double holdable_turn_radius_m(const AutopilotParams& p, double wind_speed_mps, const Airframe* airframe = nullptr);

AutopilotGains design_gains(const AutopilotParams& p, const TransferFunctions& tf,
                            const ControlSurfaces& trim, double trim_pitch_rad,
                            const Airframe& airframe);
AutopilotGains design_gains(const AutopilotParams& p, const GuidanceParams& g);

// The whole design for an airframe at the autopilot's airspeed: its trim, its transfer
// functions, then design_gains. error says why there are none: no trim (trimmed false), or a
// control with no effect at trim, which the gains would divide by.
struct GainsDesign {
  AutopilotGains gains;
  bool trimmed = false;
  std::string error;
  [[nodiscard]] bool ok() const { return error.empty(); }
};
GainsDesign design_gains_for(const AutopilotParams& p, const Airframe& airframe);

}  // namespace mavoid::tuning
