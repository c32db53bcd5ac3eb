#include "mavoid/sim/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mavoid::sim {

namespace {
// The 97.5 % quantile of the standard normal distribution.
constexpr double kZ95 = 1.959963984540054;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

RateInterval wilson_interval(std::size_t events, std::size_t runs) {
  RateInterval out;
  if (runs == 0) return out;
  const double n = static_cast<double>(runs);
  const double k = static_cast<double>(std::min(events, runs));
  const double p = k / n;
  const double z2 = kZ95 * kZ95;
  const double denom = 1.0 + z2 / n;
  const double centre = (p + z2 / (2.0 * n)) / denom;
  const double half = kZ95 * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n)) / denom;
  out.low = events == 0 ? 0.0 : std::clamp(centre - half, 0.0, 1.0);
  out.high = events >= runs ? 1.0 : std::clamp(centre + half, 0.0, 1.0);
  return out;
}

double nearest_rank_quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const auto rank = static_cast<std::size_t>(std::ceil(q * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

double median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace mavoid::sim
