#include <gtest/gtest.h>

#include "mavoid/geometry/random.hpp"
#include "mavoid/reactive/point_memory.hpp"

namespace mavoid::reactive {
namespace {

ScanPoint at(double n, double e, std::uint32_t shot, bool hit = true) {
  ScanPoint p;
  p.position_ned_m = geometry::ned_from(n, e, 50);
  p.shot = shot;
  p.hit = hit;
  return p;
}

TEST(PointMemory, KeepsTheNewestUpToItsCapacityWithoutAllocating) {
  PointMemory m(4);
  const ScanPoint* storage = &m[0];
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_FALSE(m.add(at(k, 0, k)));
  EXPECT_TRUE(m.add(at(4, 0, 4)));
  EXPECT_TRUE(m.add(at(5, 0, 5)));
  ASSERT_EQ(m.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(m[i].shot, i + 2) << i;  // oldest first: 2, 3, 4, 5
  EXPECT_EQ(m.capacity(), 4u);
  // The same storage throughout (no reallocation).
  bool same = false;
  for (std::size_t i = 0; i < 4; ++i) same = same || &m[i] == storage;
  EXPECT_TRUE(same);
  EXPECT_THROW(PointMemory(0), std::invalid_argument);
}

TEST(PointMemory, RemoveIfKeepsTheOthersInOrderAcrossTheWrap) {
  // Property over many fill levels and removal patterns, against a plain vector.
  geometry::Rng rng(3);
  for (int trial = 0; trial < 300; ++trial) {
    PointMemory m(16);
    std::vector<std::uint32_t> model;
    const int adds = static_cast<int>(geometry::uniform(rng, 0, 40));
    for (int k = 0; k < adds; ++k) {
      m.add(at(k, 0, static_cast<std::uint32_t>(k)));
      model.push_back(static_cast<std::uint32_t>(k));
      if (model.size() > 16) model.erase(model.begin());
    }
    const std::uint32_t modulus = 2 + static_cast<std::uint32_t>(geometry::uniform(rng, 0, 4));
    const std::size_t removed = m.remove_if([&](const ScanPoint& p) { return p.shot % modulus == 0; });
    std::vector<std::uint32_t> kept;
    for (auto s : model)
      if (s % modulus != 0) kept.push_back(s);
    ASSERT_EQ(removed, model.size() - kept.size());
    ASSERT_EQ(m.size(), kept.size());
    for (std::size_t i = 0; i < kept.size(); ++i) ASSERT_EQ(m[i].shot, kept[i]) << trial;
    // And it still takes new points in order afterwards.
    m.add(at(0, 0, 999));
    EXPECT_EQ(m[m.size() - 1].shot, 999u);
  }
}

TEST(PointMemory, CountsHitNeighboursWithinARadius) {
  PointMemory m(10);
  m.add(at(0, 0, 0));
  m.add(at(10, 0, 1));
  m.add(at(0, 17, 2));
  m.add(at(0, 18, 3, false));  // a miss does not count
  m.add(at(100, 0, 4));
  EXPECT_EQ(m.hit_neighbours(0, 17.5, 10), 2u);
  EXPECT_EQ(m.hit_neighbours(0, 17.5, 1), 1u);  // stops at the limit
  EXPECT_EQ(m.hit_neighbours(4, 17.5, 10), 0u);
}

}  // namespace
}  // namespace mavoid::reactive
