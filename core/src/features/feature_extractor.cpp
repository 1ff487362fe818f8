#include "tankside/core/features/feature_extractor.h"

namespace tankside::core {

const char* featureProfileName(FeatureProfile profile) {
  return profile == FeatureProfile::kDense ? "dense" : "rangefinder";
}

FeatureOptions FeatureOptions::forProfile(FeatureProfile profile) {
  FeatureOptions options;
  if (profile == FeatureProfile::kDense) {
    options.lines = LineExtractorOptions::dense();
    options.corners = CornerDetectorOptions::dense();
  } else {
    options.lines = LineExtractorOptions::rangefinder();
    options.corners = CornerDetectorOptions::rangefinder();
  }
  return options;
}

void FeatureOptions::check() const {
  lines.check();
  corners.check();
}

std::vector<LineFeature> ScanFeatures::lineFeatures() const {
  std::vector<LineFeature> out;
  out.reserve(lines.lines.size());
  for (const auto& line : lines.lines) out.push_back(line.toFeature());
  return out;
}

std::vector<CornerFeature> ScanFeatures::cornerFeatures() const {
  std::vector<CornerFeature> out;
  out.reserve(corners.size());
  for (const auto& corner : corners) out.push_back(corner.feature);
  return out;
}

FeatureExtractor::FeatureExtractor(FeatureOptions options)
    : options_(options), lines_(options.lines), corners_(options.corners) {}

ScanFeatures FeatureExtractor::extract(const RangeScan& scan) const {
  ScanFeatures features;
  features.lines = lines_.extract(scan);
  features.corners = corners_.detect(features.lines.lines);
  return features;
}

}  // namespace tankside::core
