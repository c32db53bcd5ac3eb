#pragma once
// Wind: a steady component in NED plus Dryden gusts (MIL-F-8785C; Beard and McLain,
// "Small Unmanned Aircraft" §4.4, transfer functions eq. 4.20 and Table 4.1), generated from a
// seeded generator so that a run is reproduced from its seed. Paper §VII.A flies with wind of
// about 30 % of airspeed.
//
// The shaping filters, driven by white noise of unit power spectral density, are
//   H_u(s) = sigma_u sqrt(2 Va / L_u) / (s + Va / L_u),
//   H_v(s) = sigma_v sqrt(3 Va / L_v) (s + Va / (sqrt(3) L_v)) / (s + Va / L_v)^2,
//   H_w(s) likewise with sigma_w and L_w,
// and each has an output variance of exactly sigma^2. They are discretised exactly: over a step
// of dt_s the state is propagated by the transition matrix exp(A dt) and receives a Gaussian
// increment whose covariance is the integral of the continuous noise over the step (this is
// the sampled continuous process, so the statistics are right at any step length; no 1/dt
// scaling of a sampled white noise is involved). The states are kept normalised so that their
// stationary covariance does not depend on the airspeed: a change of airspeed changes the
// gusts' bandwidth, never their intensity. The filters start from their stationary
// distribution, so gusts are present from the first step.
#include <cstdint>
#include <string>

#include "mavoid/geometry/random.hpp"
#include "mavoid/aircraft/state.hpp"

namespace mavoid::aircraft {

struct GustParams {
  bool enabled = false;
  // Intensities (m/s) and length scales (m) along the body axes u, v, w. Defaults: Table 4.1,
  // low altitude, light turbulence.
  double sigma_u_mps = 1.06, sigma_v_mps = 1.06, sigma_w_mps = 0.7;
  double length_u_m = 200.0, length_v_m = 200.0, length_w_m = 50.0;
};

struct WindParams {
  Vec3 steady_ned_mps{Vec3::Zero()};
  GustParams gusts;
};

// Empty, or a message naming the bad field and its allowed range, e.g.
// "wind.gusts.sigma_u_mps = -1 is out of range [0, 10]". Ranges: sigmas [0, 10] m/s, length
// scales (0, 2000] m, steady wind finite with magnitude [0, 30] m/s. Gust fields are checked
// whether or not gusts are enabled.
std::string validate(const WindParams& p);

// Dryden gust parameters of Beard and McLain Table 4.1 (enabled = true):
//   altitude_m < 300 (the table's "low altitude", 50 m): L_u = L_v = 200 m, L_w = 50 m;
//     "light":    sigma_u = sigma_v = 1.06 m/s, sigma_w = 0.7 m/s
//     "moderate": sigma_u = sigma_v = 2.12 m/s, sigma_w = 1.4 m/s
//   altitude_m >= 300 (the table's "medium altitude", 600 m): L_u = L_v = L_w = 533 m;
//     "light":    sigma_u = sigma_v = sigma_w = 1.5 m/s
//     "moderate": sigma_u = sigma_v = sigma_w = 3.0 m/s
// An unknown name or a non-finite altitude returns GustParams{} (gusts disabled) and sets
// *ok to false; otherwise *ok is set to true. ok may be null.
GustParams dryden_preset(const std::string& name, double altitude_m, bool* ok = nullptr);

// A body-axis vector expressed in NED: the transpose of the 3-2-1 (yaw, pitch, roll) rotation
// from the vehicle frame to the body frame (Beard and McLain §2.2).
Vec3 body_to_ned(const Vec3& v_body, double roll_rad, double pitch_rad, double yaw_rad);

class WindModel {
 public:
  // Throws std::invalid_argument when validate(params) is not empty.
  WindModel(const WindParams& params, std::uint64_t seed);
  // Advances the gust filters by dt_s for an aircraft at airspeed_mps with attitude
  // (roll, pitch, yaw) and returns the total wind at the aircraft in NED: steady plus the
  // body-axis gusts rotated into NED. An airspeed below 1 m/s (or not finite) is taken as
  // 1 m/s; a dt_s that is not positive and finite advances nothing (the gusts are only
  // rotated anew).
  // With gusts disabled the steady wind is returned exactly and no random numbers are drawn;
  // with gusts enabled every advancing step draws exactly five standard normals.
  Vec3 step(double dt_s, double airspeed_mps, double roll_rad, double pitch_rad, double yaw_rad);
  // The value the last step() returned (the steady wind before the first step).
  [[nodiscard]] Vec3 current_ned_mps() const { return current_ned_mps_; }
  // The current gusts along the body axes u, v, w (zero when gusts are disabled).
  [[nodiscard]] Vec3 gust_body_mps() const;
  [[nodiscard]] const WindParams& params() const { return params_; }

 private:
  WindParams params_;
  geometry::Rng rng_;
  // Normalised states of the three Dryden shaping filters (first order for u, second for v
  // and w). Stationary: xu_ ~ N(0, 1); (x[0], x[1]) ~ N(0, [[1, 1/sqrt 2], [1/sqrt 2, 1]]).
  double xu_ = 0.0;
  double xv_[2] = {0.0, 0.0};
  double xw_[2] = {0.0, 0.0};
  // Discrete-time coefficients of one filter for the bandwidth a = Va / L and step h they were
  // computed for, reused while neither changes: s <- phi M s + chol(Q) z.
  struct Discretisation {
    double a = -1.0, h = -1.0;
    double phi = 0.0;                  // exp(-a h)
    double coupling = 0.0;             // sqrt(2) a h (second order only)
    double l11 = 0.0, l21 = 0.0, l22 = 0.0;  // Cholesky factor of the increment's covariance
  };
  Discretisation du_, dv_, dw_;
  Vec3 current_ned_mps_{Vec3::Zero()};
};

}  // namespace mavoid::aircraft
