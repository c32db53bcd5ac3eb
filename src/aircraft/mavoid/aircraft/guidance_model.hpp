#pragma once
// The guidance-level aircraft of paper §IV.A, eqs. 2-6 (Saunders et al. 2005; the same
// first-order model as Beard and McLain, "Small Unmanned Aircraft" §9.3): north and east from
// airspeed and heading plus the wind, coordinated turn rate from bank, first-order airspeed and
// bank responses to their commands. Altitude, which eqs. 2-6 leave out, follows the second-order
// response of Beard and McLain eq. 9.19 to the commanded altitude with the climb-rate feed-forward,
// within the climb-rate limit.
#include <string>

#include "mavoid/aircraft/model.hpp"
#include "mavoid/geometry/vec.hpp"

namespace mavoid::aircraft {

struct GuidanceParams {
  double alpha_airspeed_per_s = 1.0;  // eq. 5
  double alpha_roll_per_s = 3.0;      // eq. 6
  double altitude_b_h = 0.64;         // altitude loop: h'' = b_hdot (hdot_c - hdot) + b_h (h_c - h)
  double altitude_b_hdot = 1.6;
  double roll_limit_rad = geometry::deg_to_rad(60.0);  // above the autopilot's 55 deg command limit
  double max_climb_rate_mps = 3.0;
  double max_descent_rate_mps = 3.0;
  double min_airspeed_mps = 9.0;
  double max_airspeed_mps = 25.0;
};

std::string validate(const GuidanceParams& p);

class GuidanceModel final : public AircraftModel {
 public:
  explicit GuidanceModel(const GuidanceParams& params);
  [[nodiscard]] ModelKind kind() const override { return ModelKind::kGuidance; }
  std::string reset(const InitialCondition& ic, const Vec3& wind_ned_mps) override;
  void step(const ActuatorCommands& commands, const Vec3& wind_ned_mps, double dt_s) override;
  [[nodiscard]] const AircraftState& state() const override { return state_; }
  [[nodiscard]] ControlSurfaces trim_surfaces() const override { return {}; }

 private:
  void update_outputs(const Vec3& wind_ned_mps);
  GuidanceParams p_;
  // x = north, east, heading, airspeed, roll, altitude, climb rate
  double north_m_ = 0, east_m_ = 0, heading_rad_ = 0, airspeed_mps_ = 0, roll_rad_ = 0;
  double altitude_m_ = 0, climb_rate_mps_ = 0, roll_rate_radps_ = 0;
  AircraftState state_;
};

}  // namespace mavoid::aircraft
