// Sensor events through a real mission log and back, and the recorder's file management.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "mcap_test_support.h"
#include "tankside/core/log/mission_reader.h"
#include "tankside/core/log/mission_recorder.h"
#include "tankside/core/log/mission_topics.h"
#include "tankside/estimates.pb.h"
#include "tankside/operator.pb.h"

namespace tankside::core::log {
namespace {

using testing::TempDir;

EventHeader at(double capture_s, std::uint64_t sequence = 0) {
  EventHeader h;
  h.capture = Stamp::fromSeconds(capture_s);
  h.receive = Stamp::fromSeconds(capture_s + 0.004);
  h.sequence = sequence;
  return h;
}

cv::Mat testImage(int type) {
  cv::Mat image(48, 64, type, cv::Scalar::all(30));
  cv::rectangle(image, {10, 10}, {40, 30}, cv::Scalar(0, 220, 0), cv::FILLED);
  return image;
}

MissionMetadata testMetadata() {
  MissionMetadata metadata;
  metadata.vehicle = {{"name", "test vehicle"}};
  foxglove::CameraCalibration c;
  c.set_frame_id(kForwardCameraFrame);
  c.set_width(640);
  c.set_height(480);
  c.set_distortion_model("plumb_bob");
  for (double k : {560.0, 0.0, 319.5, 0.0, 560.0, 239.5, 0.0, 0.0, 1.0}) c.add_k(k);
  for (double d : {0.1, -0.05, 0.0, 0.0, 0.0}) c.add_d(d);
  metadata.calibrations.push_back(c);
  metadata.parameters = {{"laser.threshold", "40"}, {"ekf.gate_m", "0.3"}};
  return metadata;
}

TEST(MissionLog, EveryEventKindRoundTrips) {
  TempDir dir;
  LandmarkSightings sightings{at(1.5, 3)};
  sightings.sightings = {{2.0, 0.1, 7}, {3.3, -0.3, std::nullopt}};
  TranslationOdometry vo{at(1.0, 4)};
  vo.delta_m = {0.1 / 3.0, -1e-7};
  vo.covariance_m2 << 1e-4, 2e-6, 2e-6, 3e-4;
  vo.rotation_rad = -0.0123;
  vo.rotation_variance_rad2 = 4e-8;
  TranslationOdometry vo_without_turn{at(1.05, 11)};
  vo_without_turn.delta_m = {0.002, 0.0};
  GroundTruthLandmark truth_lm{at(0.0)};
  truth_lm.id = 12;
  truth_lm.position_m = {1.25, -3.5};
  std::vector<SensorEvent> events = {
      ForwardFrame{at(0.1, 1), testImage(CV_8UC3)},
      DownwardFrame{at(0.2, 2), testImage(CV_8UC1)},
      HeadingMeasurement{at(0.3, 5), -2.5, 0.01},
      VelocityOdometry{at(0.4, 6), 0.3, -0.123456789012345},
      PoseDeltaOdometry{at(0.5, 7), Pose2(0.01, -0.002, 0.3)},
      vo,
      vo_without_turn,
      sightings,
      RangeScanEvent{at(2.0, 8), RangeScan::fromEvenBeams(-0.5, 0.25, 8.0, {1.0, 0.0, 7.5})},
      PilotCommand{at(2.1, 9), 0.5, -0.25, 1.0},
      GroundTruthPose{at(2.2, 10), Pose2(0.1, 0.2, 3.0)},
      truth_lm};
  {
    MissionRecorderOptions options;
    options.images.format = "png";  // lossless, so pixels compare exactly
    MissionRecorder recorder(dir.file("m.mcap"), testMetadata(), options);
    for (const SensorEvent& e : events) ASSERT_TRUE(recorder.record(e).written);
  }
  const McapReader reader = McapReader::open(dir.file("m.mcap"));
  std::vector<SensorEvent> read;
  const MissionReadReport report = readSensorEvents(reader, {}, [&](SensorEvent&& e) {
    read.push_back(std::move(e));
    return true;
  });
  EXPECT_TRUE(report.problems.empty());
  EXPECT_EQ(report.other_messages, 1u);  // the calibration
  std::stable_sort(events.begin(), events.end(), [](const auto& a, const auto& b) {
    return headerOf(a).receive < headerOf(b).receive;
  });
  ASSERT_EQ(read.size(), events.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    SCOPED_TRACE(eventKindName(events[i]));
    ASSERT_EQ(read[i].index(), events[i].index());
    EXPECT_EQ(headerOf(read[i]).capture, headerOf(events[i]).capture);
    EXPECT_EQ(headerOf(read[i]).receive, headerOf(events[i]).receive);
    EXPECT_EQ(headerOf(read[i]).sequence, headerOf(events[i]).sequence);
    std::visit(
        [&](const auto& got) {
          using T = std::decay_t<decltype(got)>;
          const T& want = std::get<T>(events[i]);
          if constexpr (std::is_same_v<T, ForwardFrame>) {
            EXPECT_EQ(cv::norm(got.image_bgr, want.image_bgr, cv::NORM_INF), 0.0);
          } else if constexpr (std::is_same_v<T, DownwardFrame>) {
            EXPECT_EQ(got.image.type(), CV_8UC1);
            EXPECT_EQ(cv::norm(got.image, want.image, cv::NORM_INF), 0.0);
          } else if constexpr (std::is_same_v<T, HeadingMeasurement>) {
            EXPECT_EQ(got.heading_rad, want.heading_rad);
            EXPECT_EQ(got.sigma_rad, want.sigma_rad);
          } else if constexpr (std::is_same_v<T, VelocityOdometry>) {
            EXPECT_EQ(got.forward_mps, want.forward_mps);
            EXPECT_EQ(got.yaw_rate_radps, want.yaw_rate_radps);
          } else if constexpr (std::is_same_v<T, PoseDeltaOdometry>) {
            EXPECT_TRUE(got.previous_from_current.isApprox(want.previous_from_current, 0.0));
          } else if constexpr (std::is_same_v<T, TranslationOdometry>) {
            EXPECT_EQ(got.delta_m, want.delta_m);
            EXPECT_EQ(got.covariance_m2, want.covariance_m2);
            EXPECT_EQ(got.rotation_rad, want.rotation_rad);
            EXPECT_EQ(got.rotation_variance_rad2, want.rotation_variance_rad2);
          } else if constexpr (std::is_same_v<T, LandmarkSightings>) {
            ASSERT_EQ(got.sightings.size(), 2u);
            EXPECT_EQ(got.sightings[0].id, 7);
            EXPECT_FALSE(got.sightings[1].id.has_value());
            EXPECT_EQ(got.sightings[1].range_m, 3.3);
          } else if constexpr (std::is_same_v<T, RangeScanEvent>) {
            ASSERT_EQ(got.scan.readings.size(), 3u);
            EXPECT_EQ(got.scan.max_range_m, 8.0);
            EXPECT_FALSE(got.scan.readings[1].valid);
            EXPECT_EQ(got.scan.readings[2].bearing_rad, want.scan.readings[2].bearing_rad);
          } else if constexpr (std::is_same_v<T, PilotCommand>) {
            EXPECT_EQ(got.surge, want.surge);
            EXPECT_EQ(got.sway, want.sway);
            EXPECT_EQ(got.yaw_rate, want.yaw_rate);
          } else if constexpr (std::is_same_v<T, GroundTruthPose>) {
            EXPECT_TRUE(got.world_from_body.isApprox(want.world_from_body, 0.0));
          } else if constexpr (std::is_same_v<T, GroundTruthLandmark>) {
            EXPECT_EQ(got.id, want.id);
            EXPECT_EQ(got.position_m, want.position_m);
          }
        },
        read[i]);
  }
}

TEST(MissionLog, MetadataDescribesTheMissionAndStationRecordsAreMessages) {
  TempDir dir;
  {
    MissionRecorder recorder(dir.file("m.mcap"), testMetadata());
    ASSERT_TRUE(recorder.record(HeadingMeasurement{at(1.0), 0.5, 0.0}).written);
    ASSERT_TRUE(recorder.recordParameterChange(Stamp::fromSeconds(1.5), "laser.threshold", "55",
                                               "panel")
                    .written);
    ASSERT_TRUE(recorder.recordBookmark(Stamp::fromSeconds(2.0), "corner", "lost lock").written);
    Snapshot snapshot;
    snapshot.stamp = Stamp::fromSeconds(2.5);
    snapshot.step = 3;
    snapshot.filter = "ekf";
    snapshot.pose_covariance = Eigen::Matrix3d::Identity() * 0.01;
    snapshot.landmarks.push_back({4, {1.0, 2.0}, Eigen::Matrix2d::Identity(), 5, true});
    ASSERT_TRUE(recorder.recordSnapshot(snapshot, Stamp::fromSeconds(2.6)).written);
    tankside::LinkStatistics link;
    link.set_messages_received(100);
    ASSERT_TRUE(recorder
                    .recordMessage(kLinkStatisticsTopic, link, Stamp::fromSeconds(3.0),
                                   Stamp::fromSeconds(3.0), 0)
                    .written);
  }
  const McapReader reader = McapReader::open(dir.file("m.mcap"));
  EXPECT_EQ(reader.index().header.profile, kMissionLogProfile);
  std::map<std::string, StringMap> metadata;
  for (const McapMetadata& m : reader.readMetadata()) metadata[m.name] = m.metadata;
  EXPECT_EQ(metadata.at("tankside.software").at("name"), "tankside");
  EXPECT_EQ(metadata.at("tankside.vehicle").at("name"), "test vehicle");
  EXPECT_EQ(metadata.at("tankside.parameters").at("laser.threshold"), "40");
  EXPECT_EQ(metadata.at("tankside.camera_calibration.forward_camera").at("width"), "640");

  std::vector<std::string> topics;
  tankside::ParameterChange change;
  tankside::SlamEstimate estimate;
  reader.readMessages({}, [&](const McapMessageView& m) {
    topics.push_back(m.channel->topic);
    if (m.channel->topic == kParameterChangeTopic) change.ParseFromArray(m.data, static_cast<int>(m.size));
    if (m.channel->topic == kSlamEstimateTopic) estimate.ParseFromArray(m.data, static_cast<int>(m.size));
    return true;
  });
  const std::vector<std::string> expected = {kForwardCalibrationTopic, kHeadingTopic,
                                             kParameterChangeTopic,    kBookmarkTopic,
                                             kSlamEstimateTopic,       kLinkStatisticsTopic};
  EXPECT_EQ(topics, expected);
  EXPECT_EQ(change.name(), "laser.threshold");
  EXPECT_EQ(change.value(), "55");
  EXPECT_EQ(change.source(), "panel");
  EXPECT_EQ(estimate.step(), 3u);
  ASSERT_EQ(estimate.landmarks_size(), 1);
  EXPECT_EQ(estimate.landmarks(0).sightings(), 5);
  EXPECT_EQ(estimate.pose_covariance_size(), 9);
}

TEST(MissionRecorder, SplitsBySizeAndEachFileStandsAlone) {
  TempDir dir;
  std::vector<std::string> files;
  {
    MissionRecorderOptions options;
    options.writer.compression = McapCompression::kNone;  // file size = payload size
    options.writer.chunk_size_bytes = 16 * 1024;
    options.split_size_bytes = 64 * 1024;
    MissionRecorder recorder(dir.file("m.mcap"), testMetadata(), options);
    const std::string blob(2000, 'j');
    for (int i = 0; i < 200; ++i) {
      EventHeader h = at(1.0 + 0.033 * i, static_cast<std::uint64_t>(i));
      if (i == 100) recorder.recordParameterChange(h.receive, "laser.threshold", "60", "panel");
      ASSERT_TRUE(recorder.recordCompressedImage(true, h, "jpeg", blob.data(), blob.size()).written);
    }
    files = recorder.files();
  }
  ASSERT_GE(files.size(), 4u);
  EXPECT_EQ(files[1], dir.file("m_001.mcap"));
  std::uint64_t total = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const McapReader reader = McapReader::open(files[i]);
    EXPECT_TRUE(reader.hasSummary());
    EXPECT_TRUE(reader.problems().empty());
    EXPECT_LT(reader.fileSize(), 64u * 1024 + 20 * 1024);
    const McapChannel* images = reader.channelByTopic(kForwardImageTopic);
    ASSERT_NE(images, nullptr);
    total += reader.statistics().channel_message_counts.at(images->id);
    EXPECT_NE(reader.channelByTopic(kForwardCalibrationTopic), nullptr) << files[i];
    std::map<std::string, StringMap> metadata;
    for (const McapMetadata& m : reader.readMetadata()) metadata[m.name] = m.metadata;
    EXPECT_EQ(metadata.at("tankside.software").at("file_index"), std::to_string(i));
  }
  EXPECT_EQ(total, 200u);
  // The last file starts with the parameter set that was in force when it began.
  std::map<std::string, StringMap> last;
  for (const McapMetadata& m : McapReader::open(files.back()).readMetadata()) last[m.name] = m.metadata;
  EXPECT_EQ(last.at("tankside.parameters").at("laser.threshold"), "60");
}

TEST(MissionRecorder, SplitsByDuration) {
  TempDir dir;
  MissionRecorderOptions options;
  options.split_duration_ns = 10'000'000'000;  // 10 s
  MissionRecorder recorder(dir.file("m.mcap"), {}, options);
  for (int i = 0; i < 35; ++i) {
    ASSERT_TRUE(recorder.record(HeadingMeasurement{at(1.0 * i), 0.1 * i, 0.0}).written);
  }
  recorder.close();
  ASSERT_EQ(recorder.files().size(), 4u);
  EXPECT_EQ(McapReader::open(recorder.files()[0]).statistics().message_count, 10u);
  EXPECT_EQ(McapReader::open(recorder.files()[3]).statistics().message_count, 5u);
}

TEST(MissionRecorder, DiskGuardEndsTheFileCleanlyAndRefusesTheRest) {
  TempDir dir;
  std::uint64_t free_bytes = 10ull << 30;
  MissionRecorderOptions options;
  options.writer.chunk_size_bytes = 64 * 1024;
  options.min_free_bytes = 1ull << 30;
  options.free_bytes = [&](const std::string&) { return free_bytes; };
  MissionRecorder recorder(dir.file("m.mcap"), testMetadata(), options);
  const std::string blob(50'000, 'k');
  int written = 0;
  for (int i = 0; i < 200; ++i) {
    if (i == 100) free_bytes = 1ull << 29;  // the disk fills up
    const RecordResult r = recorder.recordCompressedImage(false, at(0.1 * i), "jpeg", blob.data(),
                                                          blob.size());
    if (!r.written) {
      EXPECT_NE(r.why.find("MiB free"), std::string::npos) << r.why;
      break;
    }
    ++written;
  }
  EXPECT_TRUE(recorder.stopped());
  EXPECT_GE(written, 100);
  EXPECT_LT(written, 125);  // the guard looks at least once per MiB written
  EXPECT_FALSE(recorder.recordBookmark(Stamp::fromSeconds(30), "late", "").written);
  const McapReader reader = McapReader::open(dir.file("m.mcap"));
  EXPECT_TRUE(reader.hasSummary());
  EXPECT_TRUE(reader.problems().empty());
  EXPECT_EQ(reader.statistics().message_count, static_cast<std::uint64_t>(written) + 1);
}

TEST(MissionRecorder, RefusesBadOptions) {
  TempDir dir;
  MissionRecorderOptions options;
  options.images.jpeg_quality = 0;
  EXPECT_THROW(MissionRecorder(dir.file("m.mcap"), {}, options), std::invalid_argument);
  options = {};
  options.split_size_bytes = 10;
  EXPECT_THROW(MissionRecorder(dir.file("m.mcap"), {}, options), std::invalid_argument);
}

}  // namespace
}  // namespace tankside::core::log
