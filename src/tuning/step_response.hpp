#pragma once
// Test support: step-response figures, for the loop tests of autopilot_6dof_test.cpp and
// ultrastick_flight_test.cpp.
#include <algorithm>
#include <cmath>
#include <limits>

namespace mavoid::tuning::testing {

// Figures of y(t), sampled every step_s, for a step from y0 to target: first time at 90 % of
// the step, overshoot as a fraction of the step, and settling time (after which
// |y - target| <= band).
struct StepResponse {
  double y0 = 0.0, target = 0.0, band = 0.0, step_s = 0.01;
  double rise90_s = std::numeric_limits<double>::infinity();
  double overshoot = 0.0;
  double settle_s = 0.0;
  double last = 0.0;
  StepResponse(double y0_, double target_, double band_, double step_s_ = 0.01)
      : y0(y0_), target(target_), band(band_), step_s(step_s_) {}
  void add(double t, double y) {
    const double fraction = (y - y0) / (target - y0);
    if (fraction >= 0.9 && !std::isfinite(rise90_s)) rise90_s = t;
    overshoot = std::max(overshoot, fraction - 1.0);
    if (std::abs(y - target) > band) settle_s = t + step_s;
    last = y;
  }
};

}  // namespace mavoid::tuning::testing
