#pragma once
// One scan in, lines and corners out: the features step of the pipeline, as one call with
// one options struct. Body frame, metres and radians (see line_extractor.h, corner_detector.h).

#include <vector>

#include "tankside/core/features/corner_detector.h"
#include "tankside/core/features/line_extractor.h"
#include "tankside/core/model/range_scan.h"
#include "tankside/core/model/snapshot.h"

namespace tankside::core {

// Which sensor the defaults are for: the laser-line rangefinder's sparse scans or a dense
// planar laser scanner's.
enum class FeatureProfile { kRangefinder, kDense };

const char* featureProfileName(FeatureProfile profile);  // "rangefinder", "dense"

struct FeatureOptions {
  LineExtractorOptions lines;
  CornerDetectorOptions corners;

  static FeatureOptions forProfile(FeatureProfile profile);
  // Throws std::invalid_argument naming the first bad value.
  void check() const;
};

struct ScanFeatures {
  LineExtraction lines;
  std::vector<DetectedCorner> corners;

  // In the Snapshot's types.
  std::vector<LineFeature> lineFeatures() const;
  std::vector<CornerFeature> cornerFeatures() const;
};

class FeatureExtractor {
 public:
  // Throws std::invalid_argument when the options are refused by check().
  explicit FeatureExtractor(FeatureOptions options);

  ScanFeatures extract(const RangeScan& scan) const;
  const FeatureOptions& options() const { return options_; }

 private:
  FeatureOptions options_;
  LineExtractor lines_;
  CornerDetector corners_;
};

}  // namespace tankside::core
