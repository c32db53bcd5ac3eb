#pragma once
// The 6-DOF rigid-body aircraft of Beard and McLain, "Small Unmanned Aircraft" (2012):
// kinematics and dynamics of ch. 3 (attitude as a unit quaternion, appendix B), forces and
// moments of ch. 4 (gravity, aerodynamics with the stall blending of eqs. 4.9-4.11,
// propulsion eq. 4.18, wind through the airspeed vector), integrated by classical RK4.
// Trim (ch. 5.3) is computed by Newton's method on the trim equations, not tabulated.
#include <array>
#include <limits>
#include <string>

#include "mavoid/aircraft/airframe.hpp"
#include "mavoid/aircraft/model.hpp"

namespace mavoid::aircraft {

// The 13 states of Beard and McLain eq. 3.14 with the quaternion of appendix B:
// pn, pe, pd, u, v, w, e0, e1, e2, e3, p, q, r.
using RigidBodyState = std::array<double, 13>;

struct ForcesMoments {
  Vec3 force_body_n{Vec3::Zero()};
  Vec3 moment_body_nm{Vec3::Zero()};
  double airspeed_mps = 0.0, alpha_rad = 0.0, beta_rad = 0.0;
};

// Forces and moments on the airframe in state x with surfaces u, wind in NED.
ForcesMoments forces_moments(const Airframe& a, const RigidBodyState& x, const ControlSurfaces& u,
                             const Vec3& wind_ned_mps);
// dx/dt (eqs. 3.14-3.17 with quaternion kinematics).
RigidBodyState derivatives(const Airframe& a, const RigidBodyState& x, const ControlSurfaces& u,
                           const Vec3& wind_ned_mps);

// Trim for airspeed Va, flight-path angle gamma and turn radius R (R = inf: straight; R > 0
// turns right, R < 0 left), in still air (Beard and McLain §5.3).
struct TrimRequest {
  double airspeed_mps = 0.0;
  double flight_path_rad = 0.0;
  double turn_radius_m = 0.0;  // 0 or inf means straight
};
struct TrimResult {
  bool ok = false;
  std::string message;      // why not, when !ok
  double alpha_rad = 0.0, beta_rad = 0.0, roll_rad = 0.0, pitch_rad = 0.0;
  ControlSurfaces surfaces;
  RigidBodyState state{};   // at the origin, heading north
  double residual = 0.0;    // norm of the trim equations' residual at the solution
};
TrimResult compute_trim(const Airframe& a, const TrimRequest& request);

// The steepest steady climb and descent the airframe holds at this airspeed in still air: the
// flight-path angles up to which a trim exists within the throttle's range (full throttle
// climbing, idle descending), the surfaces' limits, short of stall, and with the pitch within
// max_pitch_rad (the autopilot's pitch command limit: a steady climb pitches to gamma + alpha).
// Found by bisection on compute_trim, to 0.05 deg. Both 0 with `why` set when not even level
// flight trims.
struct ClimbEnvelope {
  double max_climb_rad = 0.0;
  double max_descent_rad = 0.0;  // positive, a descent's depression
  std::string why;
};
ClimbEnvelope climb_envelope(const Airframe& a, double airspeed_mps,
                             double max_pitch_rad = std::numeric_limits<double>::infinity());

// The steepest bank of a level coordinated turn the airframe holds at this airspeed in still
// air: a trim exists (throttle, surfaces and stall as compute_trim checks them) with the angle
// of attack at most alpha_max_rad (the autopilot's stall stop trims at alpha0 less its margin).
// Found by bisection on compute_trim to 0.05 deg, up to max_bank_rad; 0 when not even level
// flight trims so.
double sustained_bank_rad(const Airframe& a, double airspeed_mps, double alpha_max_rad, double max_bank_rad);

// Coefficients of the linear transfer functions about a trim (Beard and McLain §5.4), which
// the autopilot's gains are designed from (ch. 6):
//   phi = a_phi2 / (s (s + a_phi1)) delta_a,  theta = a_theta3 / (s^2 + a_theta1 s + a_theta2) delta_e,
//   Va  = (a_V2 delta_t - a_V3 theta) / (s + a_V1).
struct TransferFunctions {
  double a_phi1 = 0.0, a_phi2 = 0.0;
  double a_theta1 = 0.0, a_theta2 = 0.0, a_theta3 = 0.0;
  double a_v1 = 0.0, a_v2 = 0.0, a_v3 = 0.0;
  double airspeed_mps = 0.0;  // of the trim they were computed at
};
TransferFunctions transfer_functions(const Airframe& a, const TrimResult& trim);

class RigidBodyModel final : public AircraftModel {
 public:
  explicit RigidBodyModel(Airframe airframe);
  [[nodiscard]] ModelKind kind() const override { return ModelKind::kSixDof; }
  std::string reset(const InitialCondition& ic, const Vec3& wind_ned_mps) override;
  void step(const ActuatorCommands& commands, const Vec3& wind_ned_mps, double dt_s) override;
  [[nodiscard]] const AircraftState& state() const override { return state_; }
  [[nodiscard]] ControlSurfaces trim_surfaces() const override { return trim_.surfaces; }

  [[nodiscard]] const Airframe& airframe() const { return airframe_; }
  [[nodiscard]] const RigidBodyState& raw_state() const { return x_; }
  void set_raw_state(const RigidBodyState& x, const Vec3& wind_ned_mps);  // for tests

 private:
  void update_outputs(const ControlSurfaces& u, const Vec3& wind_ned_mps);
  Airframe airframe_;
  RigidBodyState x_{};
  TrimResult trim_;
  ControlSurfaces applied_;  // surfaces and throttle of the last step, after clamping
  AircraftState state_;
};

}  // namespace mavoid::aircraft
