#pragma once
// The statistics the campaigns report: a rate's confidence interval and order statistics of
// a sample. Pure functions; no campaign knows another's way of computing them.
#include <cstddef>
#include <vector>

namespace mavoid::sim {

struct RateInterval {
  double low = 0.0;
  double high = 1.0;
};

// The 95 % Wilson score interval for events out of runs (Wilson 1927), within [0, 1], with
// z = 1.959963984540054. runs == 0 gives [0, 1]; no events gives low = 0 exactly, events ==
// runs high = 1 exactly; events above runs count as runs.
RateInterval wilson_interval(std::size_t events, std::size_t runs);

// events out of runs: the rate (0 without runs) and its Wilson interval.
struct RateCount {
  std::size_t runs = 0;
  std::size_t events = 0;
  [[nodiscard]] double rate() const { return runs > 0 ? static_cast<double>(events) / static_cast<double>(runs) : 0.0; }
  [[nodiscard]] RateInterval interval() const { return wilson_interval(events, runs); }
};

// The q-quantile (q in [0, 1]) of values sorted ascending by the nearest-rank rule: the
// smallest value with at least q of the sample at or below it; q = 0 is the least. NaN for
// an empty sample.
double nearest_rank_quantile(const std::vector<double>& sorted, double q);

// The median: the middle value, or the mean of the two middle ones. NaN for an empty sample.
double median(std::vector<double> values);

}  // namespace mavoid::sim
