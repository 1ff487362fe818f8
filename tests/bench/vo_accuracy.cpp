// Shift accuracy of the visual odometry on pairs with a known motion (issue #6's figures):
// the simulator's floor and photographs of real textured surfaces, each method on the same
// pairs, with OpenCV's phaseCorrelate on the same greyscale frames beside them.
//
//   vo_accuracy [--pairs N] [--seed S] [PHOTO ...]
//
// A measurement program, not a Google Benchmark and not a test: it prints one table row per
// data set and method (valid share, median and 90th-percentile error of the valid pairs in
// full-resolution pixels, and how many valid pairs were more than 1 px wrong).

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "tankside/core/vo/prepared_frame.h"
#include "tankside/core/vo/shift_estimator.h"
#include "vo_pairs.h"

namespace {

using tankside::core::VoMethod;
using tankside::core::VoOptions;
using tankside::test::ShiftPair;

struct Row {
  int pairs = 0;
  int valid = 0;
  int wrong = 0;  // valid and more than 1 px off
  std::vector<double> errors_px;
};

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return -1.0;
  std::sort(values.begin(), values.end());
  const double index = q * static_cast<double>(values.size() - 1);
  const auto low = static_cast<std::size_t>(index);
  const std::size_t high = std::min(low + 1, values.size() - 1);
  return values[low] + (index - static_cast<double>(low)) * (values[high] - values[low]);
}

void add(Row& row, bool valid, double du, double dv, const ShiftPair& pair) {
  ++row.pairs;
  if (!valid) return;
  ++row.valid;
  const double error = std::hypot(du - pair.du_px, dv - pair.dv_px);
  row.errors_px.push_back(error);
  if (error > 1.0) ++row.wrong;
}

Row measureVo(const std::vector<ShiftPair>& pairs, VoMethod method) {
  VoOptions options;
  options.method = method;
  Row row;
  for (const ShiftPair& pair : pairs) {
    const auto previous = tankside::core::prepareFrame(pair.previous, options);
    const auto current = tankside::core::prepareFrame(pair.current, options);
    const auto estimate = tankside::core::estimateShift(previous, current, options);
    add(row, estimate.valid, estimate.du_px, estimate.dv_px, pair);
  }
  return row;
}

cv::Mat floatGrey(const cv::Mat& image) {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat out;
  grey.convertTo(out, CV_64F);
  return out;
}

// phaseCorrelate(a, b) returns the shift of b relative to a: a point at p in a is at p + r in b.
Row measurePhaseCorrelation(const std::vector<ShiftPair>& pairs) {
  Row row;
  for (const ShiftPair& pair : pairs) {
    const cv::Mat a = floatGrey(pair.previous);
    cv::Mat window;
    cv::createHanningWindow(window, a.size(), CV_64F);
    double response = 0.0;
    const cv::Point2d shift = cv::phaseCorrelate(a, floatGrey(pair.current), window, &response);
    add(row, true, shift.x, shift.y, pair);
  }
  return row;
}

void print(const std::string& data, const std::string& method, const Row& row) {
  std::printf("%-22s %-15s %6d %7.1f%% %10.4f %10.4f %8d\n", data.c_str(), method.c_str(),
              row.pairs, row.pairs > 0 ? 100.0 * row.valid / row.pairs : 0.0,
              percentile(row.errors_px, 0.5), percentile(row.errors_px, 0.9), row.wrong);
}

void measure(const std::string& data, const std::vector<ShiftPair>& pairs,
             std::vector<Row>& all_refined, std::vector<Row>& all_paper) {
  const Row refined = measureVo(pairs, VoMethod::kRefined);
  const Row paper = measureVo(pairs, VoMethod::kPaper);
  print(data, "refined", refined);
  print(data, "paper", paper);
  print(data, "phaseCorrelate", measurePhaseCorrelation(pairs));
  all_refined.push_back(refined);
  all_paper.push_back(paper);
}

Row merged(const std::vector<Row>& rows) {
  Row total;
  for (const Row& r : rows) {
    total.pairs += r.pairs;
    total.valid += r.valid;
    total.wrong += r.wrong;
    total.errors_px.insert(total.errors_px.end(), r.errors_px.begin(), r.errors_px.end());
  }
  return total;
}

}  // namespace

int main(int argc, char** argv) {
  int count = 200;
  std::uint64_t seed = 1;
  std::vector<std::string> photos;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if ((arg == "--pairs" || arg == "--seed") && i + 1 < argc) {
      const long long value = std::atoll(argv[++i]);
      if (value < 1) {
        std::fprintf(stderr, "vo_accuracy: %s needs a whole number >= 1\n", arg.c_str());
        return 2;
      }
      if (arg == "--pairs") {
        count = static_cast<int>(value);
      } else {
        seed = static_cast<std::uint64_t>(value);
      }
    } else if (arg == "--help") {
      std::printf("usage: vo_accuracy [--pairs N] [--seed S] [PHOTO ...]\n");
      return 0;
    } else {
      photos.push_back(arg);
    }
  }
  std::printf(
      "pairs: motion up to 15%% of the frame, rotation up to 1 degree; error = |shift - truth|, "
      "px\n");
  std::printf("%-22s %-15s %6s %8s %10s %10s %8s\n", "data", "method", "pairs", "valid",
              "median_px", "p90_px", ">1px");
  std::vector<Row> refined;
  std::vector<Row> paper;
  measure("simulator-floor", tankside::test::simulatorFloorPairs(count, seed), refined, paper);
  for (std::size_t k = 0; k < photos.size(); ++k) {
    const cv::Mat photo = cv::imread(photos[k], cv::IMREAD_GRAYSCALE);
    if (photo.empty()) {
      std::fprintf(stderr, "vo_accuracy: %s: cannot read the image\n", photos[k].c_str());
      return 1;
    }
    const std::string name = std::filesystem::path(photos[k]).stem().string();
    measure("photo:" + name,
            tankside::test::photographPairs(photo, count, seed + 100 + k, {320, 240}), refined,
            paper);
  }
  print("all", "refined", merged(refined));
  print("all", "paper", merged(paper));
  return 0;
}
