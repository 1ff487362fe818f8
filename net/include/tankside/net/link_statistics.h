#pragma once
// A /station/link_statistics record (tankside.LinkStatistics, operator.proto): the link's
// health over one reporting interval, from two LinkHealth snapshots taken that far apart.
// What `tankside-cli record` and the station's Record dock write once a second.

#include <cstdint>

#include "tankside/net/vehicle_link.h"
#include "tankside/operator.pb.h"

namespace tankside::net {

// Counts are the differences between `previous` and `now` (streams matched by topic; a
// stream new in `now` counts from zero); latencies and the heartbeat's age are `now`'s.
// `now_ns` stamps the record (station clock).
tankside::LinkStatistics linkStatisticsBetween(const LinkHealth& previous, const LinkHealth& now,
                                               double interval_s, std::int64_t now_ns);

}  // namespace tankside::net
