#include "tankside/core/laser/two_group_partition.h"

#include <algorithm>
#include <vector>

namespace tankside::core {

TwoGroupPartition partitionIntoTwoGroups(std::span<const double> values) {
  TwoGroupPartition best;
  const std::size_t n = values.size();
  if (n == 0) return best;
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());

  double total = 0.0;
  double total_sq = 0.0;
  for (double v : sorted) {
    total += v;
    total_sq += v * v;
  }
  // One group holding everything: the fallback when no split separates distinct values.
  best.low_count = n;
  best.low_mean = total / static_cast<double>(n);
  best.cost = std::max(0.0, total_sq - total * total / static_cast<double>(n));
  best.split = sorted.back() + 1.0;

  bool found = false;
  double low_sum = 0.0;
  double low_sq = 0.0;
  for (std::size_t k = 1; k < n; ++k) {  // k values in the low group
    low_sum += sorted[k - 1];
    low_sq += sorted[k - 1] * sorted[k - 1];
    if (sorted[k] == sorted[k - 1]) continue;  // equal values stay in one group
    const double high_sum = total - low_sum;
    const double high_sq = total_sq - low_sq;
    const double nl = static_cast<double>(k);
    const double nh = static_cast<double>(n - k);
    const double cost = std::max(0.0, low_sq - low_sum * low_sum / nl) +
                        std::max(0.0, high_sq - high_sum * high_sum / nh);
    if (!found || cost < best.cost) {
      found = true;
      best.cost = cost;
      best.low_count = k;
      best.high_count = n - k;
      best.low_mean = low_sum / nl;
      best.high_mean = high_sum / nh;
      best.split = 0.5 * (sorted[k - 1] + sorted[k]);
    }
  }
  return best;
}

}  // namespace tankside::core
