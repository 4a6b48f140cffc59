// The cartesian product of lists of choices: the runs of a batch sweep, the formulation
// combinations of a trade-off.
#pragma once

#include <vector>

namespace flexmbd {

// Every combination of one choice per axis, the last axis varying fastest (an odometer);
// one empty combination when there are no axes, none when an axis is empty.
template <class T>
std::vector<std::vector<T>> cartesianProduct(const std::vector<std::vector<T>>& axes) {
  std::vector<std::vector<T>> combinations{{}};
  for (const auto& axis : axes) {
    std::vector<std::vector<T>> next;
    next.reserve(combinations.size() * axis.size());
    for (const auto& prefix : combinations) {
      for (const T& choice : axis) {
        next.push_back(prefix);
        next.back().push_back(choice);
      }
    }
    combinations = std::move(next);
  }
  return combinations;
}

}  // namespace flexmbd
