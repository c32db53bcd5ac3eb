#include "mavoid/aircraft/wind.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace mavoid::aircraft {

namespace {

using geometry::standard_normal;

constexpr double kSqrt2 = 1.41421356237309504880;
constexpr double kSqrt3 = 1.73205080756887729353;

std::string out_of_range(const char* field, double v, const char* range) {
  return fmt::format("{} = {} is out of range {}", field, v, range);
}

bool in_closed(double v, double lo, double hi) { return v >= lo && v <= hi; }  // false for NaN

// Regularised lower incomplete gamma function for integer n >= 1:
//   P(n, x) = 1 - exp(-x) sum_{j<n} x^j / j! = exp(-x) sum_{j>=n} x^j / j!.
// The second form (a series) is used for small x, where the first cancels.
double lower_gamma_p(int n, double x) {
  if (!(x > 0.0)) return 0.0;
  if (x < 1.0) {
    double term = 1.0;
    for (int j = 1; j <= n; ++j) term *= x / j;  // x^n / n!
    double sum = 0.0;
    for (int j = n + 1; j < n + 60 && term > 1e-18 * sum; ++j) {
      sum += term;
      term *= x / j;
    }
    return std::exp(-x) * sum;
  }
  double term = 1.0, sum = 0.0;
  for (int j = 0; j < n; ++j) {
    sum += term;
    term *= x / (j + 1);
  }
  return 1.0 - std::exp(-x) * sum;
}

// The first-order (u) filter in its normalised state s = sqrt(2a) x, where x' = -a x + w and
// the gust is sigma s. Exact over a step h: s <- e^{-ah} s + sqrt(1 - e^{-2ah}) z.
template <typename D>
void discretise_first_order(D& d, double a, double h) {
  if (d.a == a && d.h == h) return;
  d.a = a;
  d.h = h;
  d.phi = std::exp(-a * h);
  d.l11 = std::sqrt(lower_gamma_p(1, 2.0 * a * h));  // 1 - e^{-2ah}
}

// The second-order (v, w) filter. Unnormalised states x1' = -a x1 + x2, x2' = -a x2 + w give
// x1 = w / (s + a)^2 and x2 = w / (s + a); since
//   (s + c) / (s + a)^2 = 1 / (s + a) + (c - a) / (s + a)^2,
// the gust is K (x2 + (c - a) x1) with K = sigma sqrt(3a), c = a / sqrt 3. Normalised states
// s1 = 2 a^{3/2} x1, s2 = sqrt(2a) x2 have the stationary covariance [[1, 1/sqrt2], [1/sqrt2, 1]]
// whatever a is, and the gust becomes sigma (sqrt(3/2) s2 + (1 - sqrt 3)/2 s1). Over a step h
// the transition is e^{-ah} [[1, sqrt2 a h], [0, 1]] and, with y = 2ah, the increment's
// covariance is [[P(3, y), P(2, y)/sqrt2], [P(2, y)/sqrt2, P(1, y)]] (the integral over the
// step of e^{At} B B^T e^{A^T t}, scaled to the normalised states).
template <typename D>
void discretise_second_order(D& d, double a, double h) {
  if (d.a == a && d.h == h) return;
  d.a = a;
  d.h = h;
  const double y = 2.0 * a * h;
  const double q11 = lower_gamma_p(3, y);
  const double q12 = lower_gamma_p(2, y) / kSqrt2;
  const double q22 = lower_gamma_p(1, y);
  d.phi = std::exp(-a * h);
  d.coupling = kSqrt2 * a * h;
  d.l11 = std::sqrt(q11);
  d.l21 = d.l11 > 0.0 ? q12 / d.l11 : 0.0;
  d.l22 = std::sqrt(std::max(0.0, q22 - d.l21 * d.l21));
}

template <typename D>
void step_first_order(double& s, const D& d, geometry::Rng& rng) {
  s = d.phi * s + d.l11 * standard_normal(rng);
}

template <typename D>
void step_second_order(double (&s)[2], const D& d, geometry::Rng& rng) {
  const double z1 = standard_normal(rng);
  const double z2 = standard_normal(rng);
  const double s1 = d.phi * (s[0] + d.coupling * s[1]) + d.l11 * z1;
  const double s2 = d.phi * s[1] + d.l21 * z1 + d.l22 * z2;
  s[0] = s1;
  s[1] = s2;
}

double second_order_output(const double (&s)[2], double sigma) {
  return sigma * (std::sqrt(1.5) * s[1] + 0.5 * (1.0 - kSqrt3) * s[0]);
}

void draw_stationary(double (&s)[2], geometry::Rng& rng) {
  const double z1 = standard_normal(rng);
  const double z2 = standard_normal(rng);
  s[0] = z1;
  s[1] = (z1 + z2) / kSqrt2;
}

}  // namespace

std::string validate(const WindParams& p) {
  const Vec3& w = p.steady_ned_mps;
  if (!w.allFinite()) {
    return fmt::format("wind.steady_ned_mps = ({}, {}, {}) is not finite", w.x(), w.y(), w.z());
  }
  if (!(w.norm() <= 30.0)) {
    return fmt::format("wind.steady_ned_mps magnitude = {} is out of range [0, 30]", w.norm());
  }
  const GustParams& g = p.gusts;
  const struct {
    const char* name;
    double value;
  } sigmas[] = {{"wind.gusts.sigma_u_mps", g.sigma_u_mps},
                {"wind.gusts.sigma_v_mps", g.sigma_v_mps},
                {"wind.gusts.sigma_w_mps", g.sigma_w_mps}},
    lengths[] = {{"wind.gusts.length_u_m", g.length_u_m},
                 {"wind.gusts.length_v_m", g.length_v_m},
                 {"wind.gusts.length_w_m", g.length_w_m}};
  for (const auto& f : sigmas) {
    if (!in_closed(f.value, 0.0, 10.0)) return out_of_range(f.name, f.value, "[0, 10]");
  }
  for (const auto& f : lengths) {
    if (!(f.value > 0.0 && f.value <= 2000.0)) return out_of_range(f.name, f.value, "(0, 2000]");
  }
  return {};
}

GustParams dryden_preset(const std::string& name, double altitude_m, bool* ok) {
  if (ok != nullptr) *ok = false;
  if (!std::isfinite(altitude_m)) return {};
  const bool light = name == "light";
  if (!light && name != "moderate") return {};
  GustParams g;
  g.enabled = true;
  if (altitude_m < 300.0) {  // Table 4.1, low altitude (50 m)
    g.length_u_m = g.length_v_m = 200.0;
    g.length_w_m = 50.0;
    g.sigma_u_mps = g.sigma_v_mps = light ? 1.06 : 2.12;
    g.sigma_w_mps = light ? 0.7 : 1.4;
  } else {  // Table 4.1, medium altitude (600 m)
    g.length_u_m = g.length_v_m = g.length_w_m = 533.0;
    g.sigma_u_mps = g.sigma_v_mps = g.sigma_w_mps = light ? 1.5 : 3.0;
  }
  if (ok != nullptr) *ok = true;
  return g;
}

Vec3 body_to_ned(const Vec3& v, double roll_rad, double pitch_rad, double yaw_rad) {
  const double cf = std::cos(roll_rad), sf = std::sin(roll_rad);
  const double ct = std::cos(pitch_rad), st = std::sin(pitch_rad);
  const double cp = std::cos(yaw_rad), sp = std::sin(yaw_rad);
  return {ct * cp * v.x() + (sf * st * cp - cf * sp) * v.y() + (cf * st * cp + sf * sp) * v.z(),
          ct * sp * v.x() + (sf * st * sp + cf * cp) * v.y() + (cf * st * sp - sf * cp) * v.z(),
          -st * v.x() + sf * ct * v.y() + cf * ct * v.z()};
}

WindModel::WindModel(const WindParams& params, std::uint64_t seed)
    : params_(params), rng_(seed), current_ned_mps_(params.steady_ned_mps) {
  if (std::string why = validate(params_); !why.empty()) throw std::invalid_argument(why);
  if (params_.gusts.enabled) {
    xu_ = standard_normal(rng_);
    draw_stationary(xv_, rng_);
    draw_stationary(xw_, rng_);
  }
}

Vec3 WindModel::gust_body_mps() const {
  const GustParams& g = params_.gusts;
  if (!g.enabled) return Vec3::Zero();
  return {g.sigma_u_mps * xu_, second_order_output(xv_, g.sigma_v_mps),
          second_order_output(xw_, g.sigma_w_mps)};
}

Vec3 WindModel::step(double dt_s, double airspeed_mps, double roll_rad, double pitch_rad,
                     double yaw_rad) {
  const GustParams& g = params_.gusts;
  if (!g.enabled) {
    current_ned_mps_ = params_.steady_ned_mps;
    return current_ned_mps_;
  }
  if (dt_s > 0.0 && std::isfinite(dt_s)) {
    const double va = (std::isfinite(airspeed_mps) && airspeed_mps >= 1.0) ? airspeed_mps : 1.0;
    discretise_first_order(du_, va / g.length_u_m, dt_s);
    discretise_second_order(dv_, va / g.length_v_m, dt_s);
    discretise_second_order(dw_, va / g.length_w_m, dt_s);
    step_first_order(xu_, du_, rng_);
    step_second_order(xv_, dv_, rng_);
    step_second_order(xw_, dw_, rng_);
  }
  current_ned_mps_ =
      params_.steady_ned_mps + body_to_ned(gust_body_mps(), roll_rad, pitch_rad, yaw_rad);
  return current_ned_mps_;
}

}  // namespace mavoid::aircraft
