#include "tankside/core/camera/camera_calibration_file.h"

#include <string>

#include <gtest/gtest.h>

namespace tankside::core {
namespace {

const char* kRos =
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_name: forward\n"
    "camera_matrix:\n"
    "  rows: 3\n"
    "  cols: 3\n"
    "  data: [562.0, 0.0, 321.7, 0.0, 560.0, 238.2, 0.0, 0.0, 1.0]\n"
    "distortion_model: plumb_bob\n"
    "distortion_coefficients:\n"
    "  rows: 1\n"
    "  cols: 5\n"
    "  data: [-0.28, 0.09, 0.0008, -0.0005, 0.0]\n";

const char* kFileStorage =
    "%YAML:1.0\n"
    "---\n"
    "image_width: 640\n"
    "image_height: 480\n"
    "camera_matrix: !!opencv-matrix\n"
    "   rows: 3\n"
    "   cols: 3\n"
    "   dt: d\n"
    "   data: [ 562., 0., 321.7, 0., 560., 238.2, 0., 0., 1. ]\n"
    "distortion_coefficients: !!opencv-matrix\n"
    "   rows: 5\n"
    "   cols: 1\n"
    "   dt: d\n"
    "   data: [ -0.28, 0.09, 8.0e-04, -5.0e-04, 0. ]\n";

void expectSimulatedCamera(const CameraModel& c) {
  EXPECT_EQ(c.intrinsics().width_px, 640);
  EXPECT_EQ(c.intrinsics().height_px, 480);
  EXPECT_DOUBLE_EQ(c.intrinsics().fx_px, 562.0);
  EXPECT_DOUBLE_EQ(c.intrinsics().fy_px, 560.0);
  EXPECT_DOUBLE_EQ(c.intrinsics().cx_px, 321.7);
  EXPECT_DOUBLE_EQ(c.intrinsics().cy_px, 238.2);
  EXPECT_DOUBLE_EQ(c.distortion().k1, -0.28);
  EXPECT_DOUBLE_EQ(c.distortion().p1, 0.0008);
}

std::string errorOf(const std::string& text) {
  try {
    parseCameraCalibration(text, "cam.yaml");
  } catch (const CalibrationFileError& e) {
    return e.what();
  }
  return "(accepted)";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(CameraCalibrationFile, ReadsRosCameraInfo) { expectSimulatedCamera(parseCameraCalibration(kRos, "cam.yaml")); }

TEST(CameraCalibrationFile, ReadsOpenCvFileStorage) {
  expectSimulatedCamera(parseCameraCalibration(kFileStorage, "cam.yml"));
}

TEST(CameraCalibrationFile, WrittenCameraInfoReadsBack) {
  const CameraModel original = parseCameraCalibration(kRos, "cam.yaml");
  const std::string text = rosCameraInfoYaml(original, "forward_camera");
  expectSimulatedCamera(parseCameraCalibration(text, "written.yaml"));
  EXPECT_NE(text.find("projection_matrix"), std::string::npos);
}

TEST(CameraCalibrationFile, MalformedRosFilesNameTheFieldAndLine) {
  EXPECT_EQ(errorOf(replaced(kRos, "image_width: 640\n", "")), "cam.yaml: image_width: missing");
  const std::string short_k = errorOf(replaced(kRos, "0.0, 0.0, 1.0]", "0.0, 1.0]"));
  EXPECT_NE(short_k.find("cam.yaml:7: camera_matrix.data"), std::string::npos) << short_k;
  const std::string word = errorOf(replaced(kRos, "562.0", "fx"));
  EXPECT_NE(word.find("cam.yaml:7: camera_matrix.data[0]: 'fx' is not a number"), std::string::npos) << word;
  const std::string model = errorOf(replaced(kRos, "plumb_bob", "equidistant"));
  EXPECT_NE(model.find("cam.yaml:8: distortion_model: only plumb_bob"), std::string::npos) << model;
  const std::string skew = errorOf(replaced(kRos, "[562.0, 0.0,", "[562.0, 0.5,"));
  EXPECT_NE(skew.find("skew"), std::string::npos) << skew;
  const std::string focal = errorOf(replaced(kRos, "[562.0,", "[-562.0,"));
  EXPECT_NE(focal.find("focal lengths"), std::string::npos) << focal;
  const std::string coefficients = errorOf(replaced(kRos, "data: [-0.28, 0.09, 0.0008, -0.0005, 0.0]", "data: [-0.28, 0.09]"));
  EXPECT_NE(coefficients.find("distortion_coefficients"), std::string::npos) << coefficients;
  const std::string width = errorOf(replaced(kRos, "image_width: 640", "image_width: 640.5"));
  EXPECT_NE(width.find("cam.yaml:1: image_width"), std::string::npos) << width;
  const std::string yaml = errorOf("image_width: [640\n");
  EXPECT_NE(yaml.find("not valid YAML"), std::string::npos) << yaml;
  EXPECT_EQ(errorOf("   \n"), "cam.yaml: the file is empty");
  EXPECT_NE(errorOf("- 1\n- 2\n").find("expected a ROS camera_info map"), std::string::npos);
}

TEST(CameraCalibrationFile, ALongBadValueIsShownCutToFortyCharacters) {
  // Found by calibration_fuzz: 200 bytes of 0xff after the width were echoed whole.
  const std::string junk(5000, 'x');
  const std::string width = errorOf(replaced(kRos, "image_width: 640", "image_width: 640" + junk));
  EXPECT_EQ(width, "cam.yaml:1: image_width: '640" + std::string(37, 'x') + "...(+4963 chars)' is not a number");
  EXPECT_LT(width.size(), 200u);
  const std::string model = errorOf(replaced(kRos, "plumb_bob", "plumb_bob" + junk));
  EXPECT_LT(model.size(), 200u) << model;
  EXPECT_NE(model.find("...(+"), std::string::npos) << model;
}

TEST(CameraCalibrationFile, BytesThatAreNotTextAreRefusedWithTheirLine) {
  // Found by calibration_fuzz: one 0xff byte after "rows:" of a FileStorage file cost OpenCV's
  // parser 30 s and 2 GB.
  EXPECT_EQ(errorOf(replaced(kFileStorage, "   rows: 5", "   rows:\xff" "4")),
            "cam.yaml:11: byte 0xFF is not text (a calibration file is UTF-8 YAML or XML)");
  EXPECT_EQ(errorOf(replaced(kRos, "image_height: 480", "image_height: 4\x01")),
            "cam.yaml:2: byte 0x01 is not text (a calibration file is UTF-8 YAML or XML)");
  // A truncated UTF-8 sequence is not text either; a whole one is.
  EXPECT_NE(errorOf(replaced(kRos, "camera_name: forward", "camera_name: \xc3")).find("byte 0xC3"), std::string::npos);
  EXPECT_NO_THROW(parseCameraCalibration(replaced(kRos, "camera_name: forward", "camera_name: caméra"), "cam.yaml"));
}

TEST(CameraCalibrationFile, AFileStorageThatIsNoMapIsRefused) {
  // Found by calibration_fuzz: "%YAML:1.0\n--im" made OpenCV throw its own assertion out of
  // the reader (indexing a node that is not a map).
  EXPECT_EQ(errorOf("%YAML:1.0\n--im"),
            "cam.yaml: expected an OpenCV FileStorage map of image_width, camera_matrix, ...");
  const std::string nested = errorOf("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: [1, 2]\n");
  EXPECT_EQ(nested.rfind("cam.yaml: ", 0), 0u) << nested;
}

TEST(CameraCalibrationFile, AFileStorageMatrixIsReadOnlyWhenItsSizeAndDataAgree) {
  // Found by calibration_fuzz: a camera_matrix with "rows: ;" made OpenCV's matrix reader ask
  // for 48 GB.
  const std::string untyped = replaced(kFileStorage, "camera_matrix: !!opencv-matrix\n   rows: 3", "camera_matrix:\n   rows: ;");
  EXPECT_EQ(errorOf(untyped), "cam.yaml: camera_matrix: expected an opencv-matrix with rows, cols, dt and data");
  EXPECT_EQ(errorOf(replaced(kFileStorage, "   rows: 3", "   rows: 1000000")),
            "cam.yaml: camera_matrix: 1000000x3 is no camera matrix (1 to 16 rows and columns)");
  EXPECT_EQ(errorOf(replaced(kFileStorage, "   cols: 3", "   cols: 2")), "cam.yaml: camera_matrix: data holds 9 numbers for 3x2");
}

TEST(CameraCalibrationFile, AMangledTypeTagIsRefusedNotThrownThrough) {
  // Found by calibration_fuzz: OpenCV's parser let a std::length_error out.
  const std::string text =
      "%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\ncamera_matrix: !!op!opencv-ma.trix\n   rows: 5\n"
      "   cols: 1\n   dt: d\n   : 640\nimage_height: 4800e-04, -5.0e-04, 0. ]\n";
  const std::string error = errorOf(text);
  EXPECT_EQ(error.rfind("cam.yaml: ", 0), 0u) << error;
  EXPECT_LT(error.size(), 200u) << error;
}

TEST(CameraCalibrationFile, MalformedFileStorageNamesTheField) {
  const std::string missing = errorOf(replaced(kFileStorage, "distortion_coefficients", "distortion"));
  EXPECT_NE(missing.find("distortion_coefficients: missing"), std::string::npos) << missing;
  const std::string broken = errorOf("%YAML:1.0\n---\nimage_width: [\n");
  EXPECT_NE(broken.find("cam.yaml: not a valid OpenCV FileStorage file"), std::string::npos) << broken;
}

TEST(CameraCalibrationFile, MissingFileIsAnError) {
  EXPECT_THROW(readCameraCalibration("/nonexistent/cam.yaml"), CalibrationFileError);
}

}  // namespace
}  // namespace tankside::core
