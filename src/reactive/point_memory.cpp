#include "mavoid/reactive/point_memory.hpp"

#include <stdexcept>

namespace mavoid::reactive {

PointMemory::PointMemory(std::size_t capacity) {
  if (capacity == 0) throw std::invalid_argument("PointMemory: capacity must be positive");
  slots_.resize(capacity);
}

bool PointMemory::add(const ScanPoint& p) {
  if (size_ < slots_.size()) {
    slots_[(head_ + size_) % slots_.size()] = p;
    ++size_;
    return false;
  }
  slots_[head_] = p;  // the oldest gives way; the new point is now the newest
  head_ = (head_ + 1) % slots_.size();
  return true;
}

std::size_t PointMemory::hit_neighbours(std::size_t i, double radius_m, std::size_t limit) const {
  const geometry::Vec2 c = geometry::horizontal((*this)[i].position_ned_m);
  const double r2 = radius_m * radius_m;
  std::size_t count = 0;
  for (std::size_t j = 0; j < size_ && count < limit; ++j) {
    if (j == i) continue;
    const ScanPoint& q = (*this)[j];
    if (q.hit && (geometry::horizontal(q.position_ned_m) - c).squaredNorm() <= r2) ++count;
  }
  return count;
}

}  // namespace mavoid::reactive
