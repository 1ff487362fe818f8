#include "tankside/core/camera/camera_calibration_file.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "tankside/core/model/input_file.h"
#include "tankside/core/model/output_file.h"

namespace tankside::core {

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& reason) {
  throw CalibrationFileError(where + ": " + reason);
}

// The intrinsics and distortion checked the same way for both formats. `where(field)` says
// where a field is, for messages.
template <typename Where>
CameraModel buildModel(double width, double height, const std::vector<double>& k,
                       const std::vector<double>& d, Where where) {
  if (!(width >= 1 && width <= 65535 && width == std::floor(width))) {
    fail(where("image_width"), "image_width must be a whole number of pixels in [1, 65535]");
  }
  if (!(height >= 1 && height <= 65535 && height == std::floor(height))) {
    fail(where("image_height"), "image_height must be a whole number of pixels in [1, 65535]");
  }
  if (k.size() != 9) {
    fail(where("camera_matrix"), "camera_matrix: expected 9 numbers (3x3), got " + std::to_string(k.size()));
  }
  for (double v : k) {
    if (!std::isfinite(v)) fail(where("camera_matrix"), "camera_matrix: a value is not finite");
  }
  if (k[1] != 0.0) fail(where("camera_matrix"), "camera_matrix: skew (row 1, column 2) must be 0");
  if (k[3] != 0.0 || k[6] != 0.0 || k[7] != 0.0 || k[8] != 1.0) {
    fail(where("camera_matrix"), "camera_matrix: the last row must be [0, 0, 1] and element (2, 1) 0");
  }
  if (!(k[0] > 0.0) || !(k[4] > 0.0)) {
    fail(where("camera_matrix"), "camera_matrix: focal lengths fx and fy must be positive");
  }
  if (d.size() != 4 && d.size() != 5) {
    fail(where("distortion_coefficients"),
         "distortion_coefficients: plumb_bob needs 4 or 5 numbers (k1 k2 p1 p2 [k3]), got " +
             std::to_string(d.size()));
  }
  for (double v : d) {
    if (!std::isfinite(v)) fail(where("distortion_coefficients"), "distortion_coefficients: a value is not finite");
  }
  CameraIntrinsics intrinsics;
  intrinsics.width_px = static_cast<int>(width);
  intrinsics.height_px = static_cast<int>(height);
  intrinsics.fx_px = k[0];
  intrinsics.cx_px = k[2];
  intrinsics.fy_px = k[4];
  intrinsics.cy_px = k[5];
  PlumbBobDistortion distortion{d[0], d[1], d[2], d[3], d.size() == 5 ? d[4] : 0.0};
  try {
    return CameraModel(intrinsics, distortion);
  } catch (const std::invalid_argument& e) {
    fail(where("camera_matrix"), e.what());
  }
}

// ---- ROS camera_info YAML --------------------------------------------------------------

class RosReader {
 public:
  RosReader(const YAML::Node& root, std::string source) : root_(root), source_(std::move(source)) {}

  std::string where(const YAML::Node& node) const {
    return node.IsDefined() && node.Mark().line >= 0
               ? source_ + ":" + std::to_string(node.Mark().line + 1)
               : source_;
  }
  std::string whereField(const std::string& field) const {
    const YAML::Node node = root_[field];
    return node.IsDefined() ? where(node) : source_;
  }

  YAML::Node required(const std::string& field) const {
    const YAML::Node node = root_[field];
    if (!node.IsDefined() || node.IsNull()) fail(source_, field + ": missing");
    return node;
  }

  double number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar()) fail(where(node), field + ": expected a number");
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(where(node), field + ": '" + excerpt(node.Scalar()) + "' is not a number");
    }
  }

  // A {rows, cols, data} matrix; rows x cols must match the data's length.
  std::vector<double> matrix(const std::string& field) const {
    const YAML::Node node = required(field);
    if (!node.IsMap()) fail(where(node), field + ": expected a map with rows, cols and data");
    const YAML::Node data = node["data"];
    if (!data.IsDefined() || !data.IsSequence()) fail(where(node), field + ".data: expected a list of numbers");
    std::vector<double> values;
    for (std::size_t i = 0; i < data.size(); ++i) {
      values.push_back(number(data[i], field + ".data[" + std::to_string(i) + "]"));
    }
    const YAML::Node rows = node["rows"];
    const YAML::Node cols = node["cols"];
    if (rows.IsDefined() && cols.IsDefined()) {
      const double r = number(rows, field + ".rows");
      const double c = number(cols, field + ".cols");
      if (r * c != static_cast<double>(values.size())) {
        fail(where(data), field + ".data: rows x cols is " + std::to_string(static_cast<long>(r * c)) +
                              " but " + std::to_string(values.size()) + " numbers are given");
      }
    }
    return values;
  }

  CameraModel read() const {
    if (!root_.IsMap()) fail(source_, "expected a ROS camera_info map (image_width, camera_matrix, ...)");
    const double width = number(required("image_width"), "image_width");
    const double height = number(required("image_height"), "image_height");
    const std::vector<double> k = matrix("camera_matrix");
    const YAML::Node model = root_["distortion_model"];
    if (model.IsDefined() && !model.IsNull()) {
      if (!model.IsScalar() || model.Scalar() != "plumb_bob") {
        fail(where(model), "distortion_model: only plumb_bob is supported, not '" +
                               (model.IsScalar() ? excerpt(model.Scalar()) : std::string("?")) + "'");
      }
    }
    const std::vector<double> d = matrix("distortion_coefficients");
    return buildModel(width, height, k, d, [this](const std::string& f) { return whereField(f); });
  }

 private:
  YAML::Node root_;
  std::string source_;
};

CameraModel parseRos(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail(source + ":" + std::to_string(e.mark.line + 1), "not valid YAML: " + e.msg);
  }
  return RosReader(root, source).read();
}

// ---- OpenCV FileStorage ---------------------------------------------------------------

// Camera and distortion matrices are small: 3x3 and 1x5 (or 5x1), 1x4, 1x8.
constexpr int kMaxMatrixSide = 16;

std::vector<double> storageMatrix(const cv::FileNode& node, const std::string& field,
                                  const std::string& source) {
  if (node.empty()) fail(source, field + ": missing");
  std::vector<double> values;
  try {
    if (node.isSeq()) {
      if (node.size() > kMaxMatrixSide * kMaxMatrixSide) fail(source, field + ": more numbers than a matrix holds");
      node >> values;
      return values;
    }
    // Read here rather than by OpenCV's matrix reader, which allocates rows x cols from the
    // file before it looks at the data (calibration_fuzz: "rows: ;" asked for 48 GB).
    const cv::FileNode rows = node["rows"];
    const cv::FileNode cols = node["cols"];
    const cv::FileNode data = node["data"];
    if (!node.isMap() || !rows.isInt() || !cols.isInt() || !data.isSeq()) {
      fail(source, field + ": expected an opencv-matrix with rows, cols, dt and data");
    }
    const int r = static_cast<int>(rows);
    const int c = static_cast<int>(cols);
    if (r < 1 || c < 1 || r > kMaxMatrixSide || c > kMaxMatrixSide) {
      fail(source, field + ": " + std::to_string(r) + "x" + std::to_string(c) + " is no camera matrix (1 to " +
                       std::to_string(kMaxMatrixSide) + " rows and columns)");
    }
    if (data.size() != static_cast<std::size_t>(r) * static_cast<std::size_t>(c)) {
      fail(source, field + ": data holds " + std::to_string(data.size()) + " numbers for " + std::to_string(r) + "x" +
                       std::to_string(c));
    }
    for (const cv::FileNode& v : data) {
      if (!v.isReal() && !v.isInt()) fail(source, field + ": data: expected numbers");
      values.push_back(v.real());
    }
  } catch (const cv::Exception& e) {
    fail(source, field + ": not a matrix (" + excerpt(e.err, 120) + ")");
  }
  return values;
}

double storageNumber(const cv::FileNode& node, const std::string& field, const std::string& source) {
  if (node.empty()) fail(source, field + ": missing");
  if (!node.isReal() && !node.isInt()) fail(source, field + ": expected a number");
  return node.real();
}

CameraModel parseFileStorage(const std::string& text, const std::string& source) {
  cv::FileStorage storage;
  try {
    storage.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
  } catch (const cv::Exception& e) {
    fail(source, "not a valid OpenCV FileStorage file: " + excerpt(e.err, 120));
  } catch (const std::exception& e) {
    // OpenCV's parser lets the standard library's own errors out too (calibration_fuzz: a
    // mangled type tag ended in std::length_error from basic_string).
    fail(source, std::string("not a valid OpenCV FileStorage file: ") + excerpt(e.what(), 120));
  }
  if (!storage.isOpened()) fail(source, "not a valid OpenCV FileStorage file");
  const cv::FileNode root = storage.root();
  // OpenCV asserts (throws) when a node that is not a map is indexed by name.
  if (!root.isMap()) fail(source, "expected an OpenCV FileStorage map of image_width, camera_matrix, ...");
  double width = 0.0;
  double height = 0.0;
  std::vector<double> k;
  std::vector<double> d;
  try {
    width = storageNumber(root["image_width"], "image_width", source);
    height = storageNumber(root["image_height"], "image_height", source);
    k = storageMatrix(root["camera_matrix"], "camera_matrix", source);
    d = storageMatrix(root["distortion_coefficients"], "distortion_coefficients", source);
  } catch (const cv::Exception& e) {
    fail(source, "not a valid OpenCV FileStorage calibration: " + excerpt(e.err, 120));
  }
  return buildModel(width, height, k, d, [&source](const std::string&) { return source; });
}

// A calibration file is text: UTF-8 without control characters other than tab, CR and LF.
// Other bytes are refused with their line before any parser sees them (OpenCV's FileStorage
// parser spent 30 s and 2 GB on one 0xff byte after a key of a 289-byte file).
void requireText(const std::string& text, const std::string& source) {
  int line = 1;
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = 1;
    if (c >= 0xc2 && c <= 0xdf) length = 2;
    else if (c >= 0xe0 && c <= 0xef) length = 3;
    else if (c >= 0xf0 && c <= 0xf4) length = 4;
    bool ok = c >= 0x20 ? (c < 0x7f || length > 1) : (c == '\t' || c == '\r' || c == '\n');
    for (std::size_t k = 1; ok && k < length; ++k) {
      ok = i + k < text.size() && (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    }
    if (!ok) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(c));
      fail(source + ":" + std::to_string(line),
           std::string("byte ") + hex + " is not text (a calibration file is UTF-8 YAML or XML)");
    }
    if (c == '\n') ++line;
    i += length;
  }
}

bool looksLikeFileStorage(const std::string& text) {
  const std::size_t start = text.find_first_not_of(" \t\r\n");
  if (start == std::string::npos) return false;
  return text.compare(start, 6, "%YAML:") == 0 || text.compare(start, 5, "<?xml") == 0 ||
         text.compare(start, 16, "<opencv_storage>") == 0;
}

}  // namespace

CameraModel parseCameraCalibration(const std::string& text, const std::string& source) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) fail(source, "the file is empty");
  requireText(text, source);
  return looksLikeFileStorage(text) ? parseFileStorage(text, source) : parseRos(text, source);
}

CameraModel readCameraCalibration(const std::string& path) {
  std::string text;
  try {
    text = readInputFile(path, "calibration file", kMaxTextFileBytes);
  } catch (const InputFileError& e) {
    fail(path, std::string(e.what()).substr(path.size() + 2));
  }
  return parseCameraCalibration(text, path);
}

std::string rosCameraInfoYaml(const CameraModel& camera, const std::string& camera_name) {
  const CameraIntrinsics& k = camera.intrinsics();
  const PlumbBobDistortion& d = camera.distortion();
  std::ostringstream out;
  out << std::setprecision(12);
  auto list = [&out](std::initializer_list<double> values) {
    out << "[";
    bool first = true;
    for (double v : values) {
      out << (first ? "" : ", ") << v;
      first = false;
    }
    out << "]\n";
  };
  out << "image_width: " << k.width_px << "\n";
  out << "image_height: " << k.height_px << "\n";
  out << "camera_name: " << camera_name << "\n";
  out << "camera_matrix:\n  rows: 3\n  cols: 3\n  data: ";
  list({k.fx_px, 0.0, k.cx_px, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 1.0});
  out << "distortion_model: plumb_bob\n";
  out << "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: ";
  list({d.k1, d.k2, d.p1, d.p2, d.k3});
  out << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: ";
  list({1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0});
  out << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: ";
  list({k.fx_px, 0.0, k.cx_px, 0.0, 0.0, k.fy_px, k.cy_px, 0.0, 0.0, 0.0, 1.0, 0.0});
  return out.str();
}

void writeRosCameraInfo(const std::string& path, const CameraModel& camera,
                        const std::string& camera_name,
                        const std::vector<std::filesystem::path>& inputs) {
  try {
    writeOutputFile(path, rosCameraInfoYaml(camera, camera_name), inputs, "calibration file");
  } catch (const OutputFileError& e) {
    fail(path, std::string(e.what()).substr(path.size() + 2));
  }
}

}  // namespace tankside::core
