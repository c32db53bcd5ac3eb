// The campaigns' statistics (statistics.hpp): the Wilson interval against values computed
// independently, and the order statistics against their definitions over random samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <random>
#include <vector>

#include "mavoid/sim/statistics.hpp"

namespace {

using namespace mavoid;

TEST(WilsonInterval, KnownValues) {
  struct Case {
    std::size_t events, runs;
    double low, high;
  };
  // Computed independently from the score interval's closed form with z = 1.959963984540054.
  for (const Case& c : {Case{0, 10, 0.0, 0.277533}, Case{5, 10, 0.236593, 0.763407}, Case{10, 10, 0.722467, 1.0},
                        Case{0, 0, 0.0, 1.0}, Case{12, 200, 0.034652, 0.101932}, Case{3, 7, 0.158220, 0.749542},
                        Case{1, 1, 0.206549, 1.0}}) {
    const sim::RateInterval ci = sim::wilson_interval(c.events, c.runs);
    EXPECT_NEAR(ci.low, c.low, 1e-4) << c.events << " of " << c.runs;
    EXPECT_NEAR(ci.high, c.high, 1e-4) << c.events << " of " << c.runs;
  }
}

TEST(WilsonInterval, ExactAtTheEndsAndContainsTheRate) {
  EXPECT_EQ(sim::wilson_interval(0, 1000).low, 0.0);
  EXPECT_NEAR(sim::wilson_interval(0, 1000).high, 0.003827, 1e-5);
  EXPECT_EQ(sim::wilson_interval(1000, 1000).high, 1.0);
  for (std::size_t runs = 1; runs <= 60; ++runs) {
    double previous_low = -1.0;
    for (std::size_t events = 0; events <= runs; ++events) {
      const sim::RateInterval ci = sim::wilson_interval(events, runs);
      const double rate = static_cast<double>(events) / static_cast<double>(runs);
      ASSERT_LE(0.0, ci.low);
      ASSERT_LE(ci.low, rate);
      ASSERT_LE(rate, ci.high);
      ASSERT_LE(ci.high, 1.0);
      ASSERT_GT(ci.low, previous_low - 1e-12) << "the interval moves up with the events";
      previous_low = ci.low;
    }
  }
  // Narrower with more runs at the same rate.
  const sim::RateInterval few = sim::wilson_interval(10, 100);
  const sim::RateInterval many = sim::wilson_interval(100, 1000);
  EXPECT_LT(many.high - many.low, few.high - few.low);
}

TEST(WilsonInterval, MoreEventsThanRunsCountAsAllOfThem) {
  const sim::RateInterval over = sim::wilson_interval(12, 10);
  const sim::RateInterval all = sim::wilson_interval(10, 10);
  EXPECT_EQ(over.low, all.low);
  EXPECT_EQ(over.high, all.high);
}

TEST(OrderStatistics, EmptySamplesHaveNone) {
  EXPECT_TRUE(std::isnan(sim::median({})));
  EXPECT_TRUE(std::isnan(sim::nearest_rank_quantile({}, 0.5)));
}

TEST(OrderStatistics, SmallSamples) {
  EXPECT_EQ(sim::median({3.0}), 3.0);
  EXPECT_EQ(sim::median({4.0, 1.0}), 2.5);
  EXPECT_EQ(sim::median({5.0, 1.0, 3.0}), 3.0);
  const std::vector<double> sorted{1.0, 2.0, 3.0, 4.0};
  EXPECT_EQ(sim::nearest_rank_quantile(sorted, 0.0), 1.0);
  EXPECT_EQ(sim::nearest_rank_quantile(sorted, 0.25), 1.0);
  EXPECT_EQ(sim::nearest_rank_quantile(sorted, 0.26), 2.0);
  EXPECT_EQ(sim::nearest_rank_quantile(sorted, 0.5), 2.0);
  EXPECT_EQ(sim::nearest_rank_quantile(sorted, 0.95), 4.0);
  EXPECT_EQ(sim::nearest_rank_quantile(sorted, 1.0), 4.0);
}

// Against the definitions, over random samples with ties: the median splits the sample in
// halves (nth_element, not sorting), and the nearest-rank q-quantile is the least value with at
// least q of the sample at or below it.
TEST(OrderStatistics, MatchTheirDefinitionsOverManySamples) {
  for (unsigned seed = 1; seed <= 200; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_int_distribution<std::size_t> size(1, 41);
    std::uniform_int_distribution<int> value(-20, 20);
    std::vector<double> v(size(rng));
    for (double& x : v) x = 0.5 * value(rng);

    std::vector<double> w = v;
    const std::size_t n = w.size();
    std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(n / 2), w.end());
    double expected = w[n / 2];
    if (n % 2 == 0) expected = 0.5 * (expected + *std::max_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(n / 2)));
    ASSERT_DOUBLE_EQ(sim::median(v), expected) << "seed " << seed;

    std::vector<double> sorted = v;
    std::sort(sorted.begin(), sorted.end());
    for (const double q : {0.0, 0.05, 0.1, 0.5, 0.9, 0.95, 0.99, 1.0}) {
      double least = std::numeric_limits<double>::infinity();
      for (const double x : v) {
        const auto at_or_below = static_cast<double>(std::count_if(v.begin(), v.end(), [&](double y) { return y <= x; }));
        if (at_or_below >= q * static_cast<double>(n)) least = std::min(least, x);
      }
      ASSERT_EQ(sim::nearest_rank_quantile(sorted, q), least) << "seed " << seed << " q " << q;
    }
  }
}

}  // namespace
