#pragma once
// Reads the sensor events of a mission log back as core::SensorEvent, in log-time order:
// what replay, `tankside-cli slam` and `export --rblog` consume. Messages that are not
// sensor events (calibrations, estimates, station records) are counted and passed over.

#include <cstdint>
#include <functional>
#include <vector>

#include "tankside/core/log/mcap_reader.h"
#include "tankside/core/model/sensor_event.h"

namespace tankside::core::log {

struct MissionReadReport {
  std::uint64_t events = 0;
  std::uint64_t other_messages = 0;   // valid messages of other kinds
  std::uint64_t undecodable = 0;      // sensor messages that did not decode, in `problems`
  bool stopped = false;
  std::vector<McapProblem> problems;  // the reader's and the decoder's
};

// Calls `on_event` until it returns false. Never throws for bad data.
MissionReadReport readSensorEvents(const McapReader& reader, const McapReadOptions& options,
                                   const std::function<bool(SensorEvent&&)>& on_event);

}  // namespace tankside::core::log
