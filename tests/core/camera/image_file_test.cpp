// Image headers read before decoding: a small file declaring a huge picture is refused at once.
#include "tankside/core/camera/image_file.h"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

namespace tankside::core {
namespace {

std::vector<std::uint8_t> encoded(const std::string& ext, int width, int height) {
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(20, 180, 40));
  std::vector<std::uint8_t> bytes;
  EXPECT_TRUE(cv::imencode(ext, image, bytes));
  return bytes;
}

void putBigEndian32(std::vector<std::uint8_t>& b, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) b[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

// A real PNG whose IHDR is rewritten to declare another size (its CRC no longer matches, which
// the probe does not need and the decoder never gets to see).
std::vector<std::uint8_t> pngDeclaring(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> b = encoded(".png", 8, 8);
  putBigEndian32(b, 16, width);
  putBigEndian32(b, 20, height);
  return b;
}

TEST(ImageFile, ReadsTheHeadersOfEachFormat) {
  std::string why;
  for (const auto& [ext, format] : std::vector<std::pair<std::string, std::string>>{
           {".png", "png"}, {".jpg", "jpeg"}, {".bmp", "bmp"}, {".ppm", "pnm"}}) {
    const auto bytes = encoded(ext, 37, 21);
    const auto header = probeImageHeader(bytes.data(), bytes.size(), why);
    ASSERT_TRUE(header) << ext << ": " << why;
    EXPECT_EQ(header->format, format);
    EXPECT_EQ(header->width_px, 37) << ext;
    EXPECT_EQ(header->height_px, 21) << ext;
    EXPECT_EQ(header->channels, 3) << ext;
    const cv::Mat image = decodeImageBytes(bytes.data(), bytes.size(), cv::IMREAD_COLOR, {}, why);
    EXPECT_EQ(image.cols, 37) << ext << ": " << why;
  }
}

TEST(ImageFile, RefusesADeclaredSizeBeyondTheLimitBeforeDecoding) {
  const auto bytes = pngDeclaring(20000, 20000);
  std::string why;
  const cv::Mat image = decodeImageBytes(bytes.data(), bytes.size(), cv::IMREAD_COLOR, {}, why);
  EXPECT_TRUE(image.empty());
  EXPECT_NE(why.find("png declares 20000x20000 pixels, beyond the limit of 16384 px a side"),
            std::string::npos) << why;
  // Within each side's limit but too many pixels in all.
  const auto wide = pngDeclaring(16000, 16000);
  decodeImageBytes(wide.data(), wide.size(), cv::IMREAD_COLOR, {}, why);
  EXPECT_NE(why.find("16000x16000"), std::string::npos) << why;
}

TEST(ImageFile, RefusesAJpegWhoseFrameHeaderDeclaresTooMuch) {
  std::vector<std::uint8_t> b = encoded(".jpg", 16, 16);
  // Find the start-of-frame marker and rewrite height and width to 60000 x 60000.
  for (std::size_t i = 2; i + 9 < b.size(); ++i) {
    if (b[i] == 0xff && b[i + 1] == 0xc0) {
      b[i + 5] = b[i + 7] = 0xea;
      b[i + 6] = b[i + 8] = 0x60;
      break;
    }
  }
  std::string why;
  EXPECT_TRUE(decodeImageBytes(b.data(), b.size(), cv::IMREAD_COLOR, {}, why).empty());
  EXPECT_NE(why.find("jpeg declares 60000x60000"), std::string::npos) << why;
}

TEST(ImageFile, NamesWhatIsNotAnImage) {
  const std::string text = "not an image at all";
  std::string why;
  EXPECT_FALSE(probeImageHeader(reinterpret_cast<const std::uint8_t*>(text.data()), text.size(), why));
  EXPECT_NE(why.find("not an image in a format read here"), std::string::npos) << why;
  auto cut = encoded(".png", 8, 8);
  cut.resize(20);
  EXPECT_FALSE(probeImageHeader(cut.data(), cut.size(), why));
  EXPECT_NE(why.find("cut short"), std::string::npos) << why;
}

TEST(ImageFile, ReadImageFileRefusesADeviceAndNamesThePathOnce) {
  try {
    readImageFile("/dev/zero", cv::IMREAD_COLOR);
    FAIL();
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("character device"), std::string::npos) << m;
    EXPECT_EQ(m.find("/dev/zero"), m.rfind("/dev/zero")) << m;
  }
}

}  // namespace
}  // namespace tankside::core
