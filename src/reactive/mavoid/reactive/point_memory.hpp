#pragma once
// The laser's memory (paper §IV.A: "the existence of available memory to store laser ranger
// data"): the points the beam hit and the ends of beams that met nothing, so that no area is
// scanned twice. Fixed capacity, allocated once at construction: adding to a full memory
// replaces the oldest point, and nothing in the flight loop allocates.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "mavoid/geometry/vec.hpp"

namespace mavoid::reactive {

struct ScanPoint {
  geometry::Vec3 position_ned_m{geometry::Vec3::Zero()};
  geometry::Vec3 origin_ned_m{geometry::Vec3::Zero()};  // where the beam was fired from
  double t_s = 0.0;
  bool hit = false;         // false: the end of a beam that returned nothing (a miss)
  std::uint32_t shot = 0;   // the laser shot it came from
};

class PointMemory {
 public:
  explicit PointMemory(std::size_t capacity);
  // Stores p; when full, the oldest point gives way. Returns true when one did.
  bool add(const ScanPoint& p);
  // Removes every point for which drop(point) is true, keeping the others' order. No allocation.
  template <class Pred>
  std::size_t remove_if(Pred drop);
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  // Oldest first.
  [[nodiscard]] const ScanPoint& operator[](std::size_t i) const { return slots_[(head_ + i) % slots_.size()]; }
  void clear() { head_ = size_ = 0; }
  // How many other stored hits lie within radius_m of point i, horizontally (the dimension
  // scan's neighbour count, paper-notes §5); stops counting at limit.
  [[nodiscard]] std::size_t hit_neighbours(std::size_t i, double radius_m, std::size_t limit) const;

 private:
  std::vector<ScanPoint> slots_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

template <class Pred>
std::size_t PointMemory::remove_if(Pred drop) {
  const std::size_t n = size_;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const ScanPoint p = (*this)[i];
    if (drop(p)) continue;
    slots_[(head_ + kept) % slots_.size()] = p;
    ++kept;
  }
  size_ = kept;
  return n - kept;
}

}  // namespace mavoid::reactive
