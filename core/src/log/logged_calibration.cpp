#include "tankside/core/log/logged_calibration.h"

#include <stdexcept>

#include "foxglove/CameraCalibration.pb.h"

#include "tankside/core/model/input_file.h"

namespace tankside::core::log {

std::optional<CameraModel> readLoggedCalibration(const McapReader& reader, const std::string& topic,
                                                 std::vector<std::string>* problems) {
  std::optional<CameraModel> found;
  McapReadOptions options;
  options.topics = {topic};
  auto complain = [&](const McapMessageView& m, const std::string& why) {
    if (problems != nullptr) {
      problems->push_back("offset " + std::to_string(m.source_offset) + ": " + topic + ": " + why);
    }
  };
  const McapReadReport report = reader.readMessages(options, [&](const McapMessageView& m) {
    foxglove::CameraCalibration c;
    if (!c.ParseFromArray(m.data, static_cast<int>(m.size))) {
      complain(m, "not a foxglove.CameraCalibration message");
      return true;
    }
    if (c.distortion_model() != "plumb_bob") {
      complain(m, "distortion model '" + excerpt(c.distortion_model()) + "' is not plumb_bob");
      return true;
    }
    if (c.k_size() != 9 || (c.d_size() != 4 && c.d_size() != 5)) {
      complain(m, "expected 9 K values and 4 or 5 D values, got " + std::to_string(c.k_size()) + " and " +
                      std::to_string(c.d_size()));
      return true;
    }
    CameraIntrinsics k;
    k.width_px = static_cast<int>(c.width());
    k.height_px = static_cast<int>(c.height());
    k.fx_px = c.k(0);
    k.cx_px = c.k(2);
    k.fy_px = c.k(4);
    k.cy_px = c.k(5);
    const PlumbBobDistortion d{c.d(0), c.d(1), c.d(2), c.d(3), c.d_size() == 5 ? c.d(4) : 0.0};
    try {
      found = CameraModel(k, d);
    } catch (const std::invalid_argument& e) {
      complain(m, e.what());
      return true;
    }
    return false;  // the first good one is enough
  });
  if (problems != nullptr) {
    for (const McapProblem& p : report.problems) problems->push_back(p.toString());
  }
  return found;
}

}  // namespace tankside::core::log
