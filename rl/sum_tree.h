// The data structure behind prioritized replay: a binary tree over the
// buffer's slots whose inner nodes hold the sum (and, in a second tree, the
// minimum) of their leaves, so that setting a priority, finding the slot at a
// cumulative priority, and reading the total or the minimum all take
// O(log n) or O(1).
#pragma once

#include <cstddef>
#include <vector>

namespace rv::rl {

class SumTree {
 public:
  explicit SumTree(std::size_t capacity);

  void set(std::size_t index, double priority);
  double get(std::size_t index) const { return sum_[leaves_ + index]; }
  double total() const { return sum_[1]; }
  // The smallest priority among the slots ever set (+inf when none).
  double min() const { return min_[1]; }
  // The slot i with prefix(i) <= mass < prefix(i) + p_i, where prefix is the
  // sum of the priorities before i; mass is clamped into [0, total).
  std::size_t find(double mass) const;
  std::size_t capacity() const { return capacity_; }

 private:
  std::size_t capacity_, leaves_;
  std::vector<double> sum_, min_;
};

}  // namespace rv::rl
