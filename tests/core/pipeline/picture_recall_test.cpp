#include "tankside/core/pipeline/picture_recall.h"

#include <fstream>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "pipeline_test_log.h"
#include "tankside/core/pipeline/mission_log_source.h"

namespace tankside::core {
namespace {

using namespace std::chrono_literals;

// Every camera frame of the log, as the replay hands them to the pipeline.
struct Frames {
  std::vector<ForwardFrame> forward;
  std::vector<DownwardFrame> downward;
};

Frames framesOf(const std::string& path) {
  MissionLogSourceOptions unpaced;
  unpaced.paced = false;
  auto source = MissionLogSource::open(path, unpaced);
  Frames frames;
  while (true) {
    SourceItem item = source->next(100ms);
    if (item.kind == SourceItem::Kind::kEnd) break;
    if (item.kind != SourceItem::Kind::kEvent) continue;
    if (auto* f = std::get_if<ForwardFrame>(&*item.event)) frames.forward.push_back(std::move(*f));
    if (auto* d = std::get_if<DownwardFrame>(&*item.event)) frames.downward.push_back(std::move(*d));
  }
  return frames;
}

double largestDifference(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return -1.0;
  return cv::norm(a, b, cv::NORM_INF);
}

TEST(PictureRecall, ReadsTheFramesOfAStateBackFromTheLogAtTheirStamps) {
  const std::string path = test::simulatedMissionLog("recall-read", 2.0, 17);
  const Frames frames = framesOf(path);
  ASSERT_GT(frames.forward.size(), 55u);
  ASSERT_GT(frames.downward.size(), 55u);
  const ForwardFrame& forward = frames.forward[37];
  const DownwardFrame& downward = frames.downward[52];

  const PictureRecall recall(path);
  const RecalledPictures back = recall.read({forward.header.capture, downward.header.capture});
  EXPECT_TRUE(back.problems.empty()) << back.problems.front();
  ASSERT_TRUE(back.forward);
  ASSERT_TRUE(back.downward);
  EXPECT_EQ(back.forward->header.capture, forward.header.capture);
  EXPECT_EQ(back.forward->header.sequence, forward.header.sequence);
  EXPECT_EQ(back.downward->header.capture, downward.header.capture);
  // The very pixels the pipeline was given.
  EXPECT_EQ(largestDifference(back.forward->image_bgr, forward.image_bgr), 0.0);
  EXPECT_EQ(largestDifference(back.downward->image, downward.image), 0.0);

  // Only what is asked for.
  const RecalledPictures only_forward = recall.read({frames.forward.back().header.capture, std::nullopt});
  ASSERT_TRUE(only_forward.forward);
  EXPECT_EQ(only_forward.forward->header.capture, frames.forward.back().header.capture);
  EXPECT_FALSE(only_forward.downward);
}

TEST(PictureRecall, OnItsThreadAnswersTheNewestRequest) {
  const std::string path = test::simulatedMissionLog("recall-thread", 1.0, 17);
  const Frames frames = framesOf(path);
  PictureRecall recall(path);
  const PictureRequest wanted{frames.forward[10].header.capture, frames.downward[10].header.capture};
  recall.request(wanted);
  std::optional<RecalledPictures> got;
  for (int i = 0; i < 500 && !got; ++i) {
    got = recall.take();
    if (!got) std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(got->request, wanted);
  ASSERT_TRUE(got->forward);
  EXPECT_EQ(got->forward->header.capture, frames.forward[10].header.capture);
  EXPECT_EQ(largestDifference(got->forward->image_bgr, frames.forward[10].image_bgr), 0.0);
  EXPECT_FALSE(recall.take());  // taken once
}

TEST(PictureRecall, AStampWithoutAFrameIsSaidNamingTheFileAndTheStamp) {
  const std::string path = test::simulatedMissionLog("recall-missing", 1.0, 17);
  const Frames frames = framesOf(path);
  const PictureRecall recall(path);
  const Stamp between = frames.forward[5].header.capture + 1;
  const RecalledPictures back = recall.read({between, std::nullopt});
  EXPECT_FALSE(back.forward);
  ASSERT_EQ(back.problems.size(), 1u);
  EXPECT_NE(back.problems[0].find(path), std::string::npos) << back.problems[0];
  EXPECT_NE(back.problems[0].find("no frame captured at " + between.toString()), std::string::npos)
      << back.problems[0];

  const std::string foreign = path + ".foreign.mcap";
  std::ofstream(foreign) << "not a log";
  try {
    PictureRecall refused(foreign);
    FAIL() << "a file that is no MCAP log was opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(foreign), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tankside::core
