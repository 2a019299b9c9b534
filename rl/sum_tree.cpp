#include "rl/sum_tree.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace rv::rl {

SumTree::SumTree(std::size_t capacity) : capacity_(capacity), leaves_(1) {
  if (capacity == 0) throw std::invalid_argument("sum tree capacity must be positive");
  while (leaves_ < capacity) leaves_ *= 2;
  sum_.assign(2 * leaves_, 0.0);
  min_.assign(2 * leaves_, std::numeric_limits<double>::infinity());
}

void SumTree::set(std::size_t index, double priority) {
  if (index >= capacity_) throw std::out_of_range("sum tree index");
  if (!(priority >= 0.0)) throw std::invalid_argument("priorities must be non-negative numbers");
  std::size_t node = leaves_ + index;
  sum_[node] = priority;
  min_[node] = priority;
  for (node /= 2; node >= 1; node /= 2) {
    sum_[node] = sum_[2 * node] + sum_[2 * node + 1];
    min_[node] = std::min(min_[2 * node], min_[2 * node + 1]);
  }
}

std::size_t SumTree::find(double mass) const {
  mass = std::clamp(mass, 0.0, std::nextafter(total(), 0.0));
  std::size_t node = 1;
  while (node < leaves_) {
    std::size_t left = 2 * node;
    if (mass < sum_[left] || sum_[left + 1] == 0.0) {
      node = left;
    } else {
      mass -= sum_[left];
      node = left + 1;
    }
  }
  return std::min(node - leaves_, capacity_ - 1);
}

}  // namespace rv::rl
