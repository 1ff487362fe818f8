#pragma once
// Writer of the range-bearing text log (.rblog, version 1): odometry, headings, landmark
// sightings, range scans and ground truth, with numbers written so that they read back
// exactly. Camera frames and pilot commands have no rblog record and are not written.

#include <ostream>
#include <string>

#include "tankside/core/model/sensor_event.h"

namespace tankside::core {

class RblogWriter {
 public:
  // Writes the version line and the given comment lines (each prefixed with "# ").
  explicit RblogWriter(std::ostream& out, const std::vector<std::string>& comments = {});

  // Writes the event's records. Returns false, writing nothing, for an event kind that rblog
  // cannot hold, for a reading that implausibleReading() refuses (a NaN heading: the reader
  // would refuse the line), or for a scan whose bearings are not evenly spaced (rblog scans
  // are angle_min + i * increment); `why` then says which.
  bool write(const SensorEvent& event, std::string* why = nullptr);

  void comment(const std::string& text);

 private:
  std::ostream& out_;
};

// Shortest decimal text that reads back as the same double ("0.1", "-3.25", "nan").
std::string formatRblogNumber(double value);

}  // namespace tankside::core
