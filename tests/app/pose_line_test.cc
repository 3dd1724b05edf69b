// The pose line is written in two places: `handar pose --json` (PoseJson) and the "pose"
// event of run, replay and demo (PoseEventLine, allocation-free). Both must carry the same
// fields with the same values (docs/architecture.md, "JSON lines").
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "app/events.h"
#include "app/pose_pipeline.h"

namespace handar {
namespace {

void ExpectSameLine(const HandPose& pose, const Hand* hand) {
  Frame frame;
  frame.t = 12.345678;
  frame.index = 371;
  nlohmann::json event = nlohmann::json::parse(PoseEventLine(pose, hand, frame));
  EXPECT_EQ(event["event"], "pose");
  event.erase("event");
  const nlohmann::json line = nlohmann::json::parse(PoseJson(frame.index, frame.t, pose, hand).dump());
  EXPECT_EQ(event, line) << "event: " << event.dump() << "\npose:  " << line.dump();
}

TEST(PoseLine, TheEventAndThePoseCommandWriteTheSameFields) {
  HandPose pose;
  pose.state = PoseState::kTracked;
  pose.status = PoseStatus::kTracked;
  pose.rvec = {0.1234567, -2.7654321, 0.5};
  pose.tvec = {-12.3456, 45.6789, 412.0049};
  pose.reproj_px = 1.23456;
  pose.inliers = 5;
  pose.palm_faces_camera = true;
  Hand hand;
  for (const cv::Point2f p : {cv::Point2f(101.234f, 55.555f), cv::Point2f(3.0f, 479.996f)}) {
    Fingertip tip;
    tip.position = p;
    hand.fingertips.push_back(tip);
  }
  ExpectSameLine(pose, &hand);
  ExpectSameLine(pose, nullptr);

  HandPose lost;
  lost.status = PoseStatus::kPoorFit;
  lost.inliers = 3;
  ExpectSameLine(lost, &hand);
}

}  // namespace
}  // namespace handar
