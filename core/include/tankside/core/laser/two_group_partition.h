#pragma once
// The optimal partition of a set of numbers into two groups: the 2-means clustering of the
// seed paper's eq. (7), solved exactly. In one dimension the optimal groups are the values
// below and above some split of the sorted values, so trying every split with prefix sums
// finds the global minimum of J in O(n log n), where Lloyd's k-means may stop in a local one.

#include <cstddef>
#include <span>

namespace tankside::core {

struct TwoGroupPartition {
  double split = 0.0;        // values < split are in the low group, >= split in the high one
  double low_mean = 0.0;
  double high_mean = 0.0;
  std::size_t low_count = 0;
  std::size_t high_count = 0;
  double cost = 0.0;         // J: the sum of squared distances to each group's mean
};

// Fewer than two values, or all values equal, leave one group empty (high_count == 0 when
// nothing is given; with equal values all are in the low group). Ties in the cost go to the
// lowest split.
TwoGroupPartition partitionIntoTwoGroups(std::span<const double> values);

}  // namespace tankside::core
