// HandPoseEstimator against exact synthetic correspondences (tests/vision/pose_test_util.h):
// accuracy with noise, outliers, the palm/back flip, unnamed tips, too few points, random
// garbage, the filter's jitter and lag, and loss and re-acquisition.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "tests/vision/pose_test_util.h"

namespace handar {
namespace {

using testing::DefaultModel;
using testing::Observe;
using testing::RandomPose;
using testing::RotationErrorDeg;
using testing::TestCamera;

HandPoseParams Unsmoothed() {
  HandPoseParams params;
  params.smooth = false;
  return params;
}

// One frame's solution alone: no filter, and no gate (which draws no pose from four
// points, or from an ambiguous view, without a track to follow).
HandPoseParams SolverAlone() {
  HandPoseParams params = Unsmoothed();
  params.gate = false;
  return params;
}

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(HandPose, ExactCorrespondencesGiveTheExactPose) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(1);
  const HandPoseParams gated = Unsmoothed();
  for (int i = 0; i < 100; ++i) {
    HandPoseEstimator estimator(SolverAlone(), model, camera);
    HandPoseEstimator gated_estimator(gated, model, camera);
    cv::Vec3d rvec, tvec;
    RandomPose(&rng, 50, 300 + 4 * i, i % 3 != 0, &rvec, &tvec);
    const PoseObservation observation = Observe(model, camera, rvec, tvec, 0, &rng);
    // With the gate, a start is refused only where the mirrored solution fits within the
    // acquisition ratio (pose 92 of the bundled model: cost ratio 0.12), and is exact else.
    HandPose gated_pose;
    gated_estimator.Process(0, observation, &gated_pose);
    if (gated_pose.tracked())
      EXPECT_LT(RotationErrorDeg(gated_pose.rvec, rvec), 1e-3) << i;
    else
      EXPECT_GT(gated_pose.mirror_ratio, gated.acquire_mirror_ratio) << i;
    // The solver alone is exact on every view.
    HandPose pose;
    estimator.Process(0, observation, &pose);
    ASSERT_TRUE(pose.tracked()) << i;
    EXPECT_LT(RotationErrorDeg(pose.rvec, rvec), 1e-3) << i;
    EXPECT_LT(cv::norm(pose.tvec - tvec), 1e-3) << i;
    EXPECT_EQ(pose.inliers, 5);  // five tips: the palm centre is not needed
    EXPECT_EQ(pose.palm_faces_camera, i % 3 != 0) << i;
  }
}

TEST(HandPose, OnePixelNoiseStaysWithinTwoDegreesAndTwoPercent) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(2);
  std::vector<double> rotation, translation;
  for (int i = 0; i < 300; ++i) {
    HandPoseEstimator estimator(SolverAlone(), model, camera);
    cv::Vec3d rvec, tvec;
    RandomPose(&rng, 45, 400, true, &rvec, &tvec);
    HandPose pose;
    estimator.Process(0, Observe(model, camera, rvec, tvec, 1.0, &rng), &pose);
    ASSERT_TRUE(pose.tracked());
    rotation.push_back(RotationErrorDeg(pose.rvec, rvec));
    translation.push_back(cv::norm(pose.tvec - tvec) / cv::norm(tvec));
  }
  EXPECT_LT(Median(rotation), 2.0);
  EXPECT_LT(Median(translation), 0.02);
}

// One wrong finger or palm point among five tips and the palm centre. (A wrong thumb, the
// one tip far off the palm plane, can be absorbed by a tilted pose; and the four points
// left after dropping the wrong one are nearly planar, so without a previous pose the
// mirrored planar solution sometimes wins: figures in docs/pose.md.)
TEST(HandPose, AWrongFingertipIsLeftOut) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(3);
  int left_out = 0, accurate = 0;
  const int trials = 60;
  for (int i = 0; i < trials; ++i) {
    HandPoseEstimator estimator(SolverAlone(), model, camera);
    cv::Vec3d rvec, tvec;
    RandomPose(&rng, 40, 450, true, &rvec, &tvec);
    PoseObservation obs = Observe(model, camera, rvec, tvec, 0.5, &rng);
    const int wrong = 1 + i % 5;
    obs.points[wrong] += cv::Point2f(35.f, -30.f);
    HandPose pose;
    estimator.Process(0, obs, &pose);
    if (!pose.tracked()) continue;
    left_out += !pose.inlier[wrong];
    accurate += RotationErrorDeg(pose.rvec, rvec) < 8.0 &&
                cv::norm(pose.tvec - tvec) < 0.03 * cv::norm(tvec);
  }
  EXPECT_GE(left_out, trials * 9 / 10);
  EXPECT_GE(accurate, trials * 8 / 10);
}

// Four tips (the thumb hidden) and the palm centre, one of them wrong.
TEST(HandPose, AWrongPointAmongFourTipsAndThePalmIsLeftOut) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(4);
  int good = 0;
  for (int i = 0; i < 30; ++i) {
    HandPoseEstimator estimator(SolverAlone(), model, camera);
    cv::Vec3d rvec, tvec;
    RandomPose(&rng, 30, 450, true, &rvec, &tvec);
    PoseObservation obs = Observe(model, camera, rvec, tvec, 0.3, &rng);
    obs.present[0] = false;
    const int wrong = 1 + i % 5;
    obs.points[wrong] += cv::Point2f(30.f, 25.f);
    HandPose pose;
    estimator.Process(0, obs, &pose);
    good += pose.tracked() && pose.inliers == 4 && !pose.inlier[wrong] &&
            RotationErrorDeg(pose.rvec, rvec) < 8;
  }
  EXPECT_GE(good, 27);
}

TEST(HandPose, FewerThanFourPointsAreNotTracked) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(5);
  HandPoseEstimator estimator(HandPoseParams{}, model, camera);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 20, 400, true, &rvec, &tvec);
  PoseObservation obs = Observe(model, camera, rvec, tvec, 0, &rng);
  obs.present = {true, false, true, false, false, true};
  HandPose pose;
  estimator.Process(0, obs, &pose);
  EXPECT_FALSE(pose.tracked());
  EXPECT_EQ(pose.status, PoseStatus::kTooFewPoints);
}

TEST(HandPose, RandomPointsAreNeverAWildPose) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> x(0, 640), y(0, 480);
  HandPoseParams params = SolverAlone();
  int tracked = 0;
  for (int i = 0; i < 300; ++i) {
    HandPoseEstimator estimator(params, model, camera);
    PoseObservation obs;
    for (int k = 0; k < kPosePoints; ++k) obs.points[k] = {x(rng), y(rng)}, obs.present[k] = true;
    HandPose pose;
    estimator.Process(0, obs, &pose);
    if (!pose.tracked()) continue;
    ++tracked;
    EXPECT_LE(pose.reproj_px, params.max_rms_px);
    EXPECT_GE(pose.inliers, 4);
    EXPECT_GT(pose.tvec[2], 0);
    EXPECT_LE(cv::norm(pose.tvec), params.max_distance_mm);
  }
  EXPECT_LT(tracked, 300 / 10);
}

TEST(HandPose, UnnamedTipsOfABackFacingHandGetTheTruePose) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(7);
  int close = 0;
  for (int i = 0; i < 200; ++i) {
    HandPoseEstimator estimator(SolverAlone(), model, camera);
    cv::Vec3d rvec, tvec;
    const bool palm = i % 2 == 0;
    RandomPose(&rng, 35, 450, palm, &rvec, &tvec);
    PoseObservation obs = Observe(model, camera, rvec, tvec, 0.5, &rng);
    // Tips listed in the image's angular order for a palm-facing hand: reversed for a back.
    if (!palm) {
      std::swap(obs.points[0], obs.points[4]);
      std::swap(obs.points[1], obs.points[3]);
    }
    obs.order_known = false;
    HandPose pose;
    estimator.Process(0, obs, &pose);
    ASSERT_TRUE(pose.tracked()) << i;
    EXPECT_EQ(pose.palm_faces_camera, palm) << i;
    // The true pose, not its mirror: a mirrored solution is off by 20° and more, a single
    // unsmoothed frame with 0.5 px noise on five near-coplanar points by up to ~7°.
    close += RotationErrorDeg(pose.rvec, rvec) < 10.0;
  }
  // Single frames, no prior: the planar ambiguity may win rarely. Measured 197/200 (198
  // with the bundled model before its refit to the border-run wrist; at 40 poses 37 and
  // 38, one pose apart, so the floor of 95 % is held over 200).
  EXPECT_GE(close, 190);
}

// A still hand: the filtered anchor moves far less than the raw one.
TEST(HandPose, FilterHoldsAStillHandWithinHalfAPixel) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(8);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 20, 450, true, &rvec, &tvec);
  HandPoseEstimator estimator(HandPoseParams{}, model, camera);
  std::vector<cv::Point2f> filtered, raw;
  for (int f = 0; f < 150; ++f) {
    HandPose pose;
    estimator.Process(f / 30.0, Observe(model, camera, rvec, tvec, 0.7, &rng), &pose);
    // Settling; the start may also wait a few frames: with the bundled model this view's
    // mirrored solution fits within the acquisition ratio on the first noisy frame (0.11).
    if (f < 30) continue;
    ASSERT_TRUE(pose.tracked()) << f;
    std::array<cv::Point2f, kPosePoints> px;
    estimator.Project(pose.rvec, pose.tvec, &px);
    filtered.push_back(px[kPalmPoint]);
    estimator.Project(pose.raw_rvec, pose.raw_tvec, &px);
    raw.push_back(px[kPalmPoint]);
  }
  const auto rms_motion = [](const std::vector<cv::Point2f>& p) {
    cv::Point2f mean(0, 0);
    for (const auto& q : p) mean += q;
    mean *= 1.0f / p.size();
    double sum = 0;
    for (const auto& q : p) sum += (q - mean).dot(q - mean);
    return std::sqrt(sum / p.size());
  };
  EXPECT_LT(rms_motion(filtered), 0.5);
  EXPECT_LT(rms_motion(filtered), 0.6 * rms_motion(raw));
}

// A hand moving at 300 mm/s: the filter trails by little once it has caught up.
TEST(HandPose, FilterLagsAMovingHandByLittle) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(9);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 10, 500, true, &rvec, &tvec);
  HandPoseEstimator estimator(HandPoseParams{}, model, camera);
  double worst = 0;
  for (int f = 0; f < 40; ++f) {
    const cv::Vec3d moving = tvec + cv::Vec3d(-200 + 300.0 * f / 30.0, 0, 0);
    HandPose pose;
    estimator.Process(f / 30.0, Observe(model, camera, rvec, moving, 0.3, &rng), &pose);
    ASSERT_TRUE(pose.tracked());
    if (f >= 15) worst = std::max(worst, cv::norm(pose.tvec - moving));
  }
  EXPECT_LT(worst, 12.0);  // mm: 10 mm of motion per frame
}

TEST(HandPose, LossAndReacquisition) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(10);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 20, 400, true, &rvec, &tvec);
  HandPoseParams params;
  params.max_lost_frames = 3;
  params.hold_s = 0.1;
  HandPoseEstimator estimator(params, model, camera);
  PoseObservation none;
  HandPose pose;
  estimator.Process(0.0, Observe(model, camera, rvec, tvec, 0, &rng), &pose);
  EXPECT_TRUE(pose.found);
  estimator.Process(0.033, Observe(model, camera, rvec, tvec, 0, &rng), &pose);
  EXPECT_TRUE(pose.tracked());
  EXPECT_FALSE(pose.found);
  const cv::Vec3d drawn = pose.tvec;
  // The hand vanishes: its last pose is held for hold_s, fading, then let go.
  estimator.Process(0.066, none, &pose);
  EXPECT_FALSE(pose.tracked());
  EXPECT_EQ(pose.state, PoseState::kHeld);
  EXPECT_FALSE(pose.lost);
  EXPECT_EQ(pose.tvec, drawn);
  EXPECT_NEAR(pose.opacity, 1 - 0.033 / 0.1, 1e-9);
  estimator.Process(0.099, none, &pose);
  EXPECT_EQ(pose.state, PoseState::kHeld);
  EXPECT_LT(pose.opacity, 0.4);
  estimator.Process(0.15, none, &pose);
  EXPECT_EQ(pose.state, PoseState::kLost);
  EXPECT_TRUE(pose.lost);
  EXPECT_EQ(pose.confidence, 0);
  for (int f = 5; f < 10; ++f) {
    estimator.Process(f * 0.033, none, &pose);
    EXPECT_FALSE(pose.lost);
    EXPECT_FALSE(pose.drawn());
  }
  // Back after a long loss at a new place: the filter starts afresh there, no drift from
  // the old pose, and five tips are drawn in the first frame.
  const cv::Vec3d moved = tvec + cv::Vec3d(120, -40, 100);
  estimator.Process(0.33, Observe(model, camera, rvec, moved, 0, &rng), &pose);
  EXPECT_TRUE(pose.tracked());
  EXPECT_TRUE(pose.found);
  EXPECT_LT(cv::norm(pose.tvec - moved), 1e-3);
}

// The pose of rvec turned by `deg` about the hand's finger axis (its y).
cv::Vec3d TurnedAboutFingers(const cv::Vec3d& rvec, double deg) {
  cv::Matx33d r, turn;
  cv::Rodrigues(rvec, r);
  cv::Rodrigues(cv::Vec3d(0, deg * M_PI / 180, 0), turn);
  cv::Vec3d turned;
  cv::Rodrigues(r * turn, turned);
  return turned;
}

// The gate: the pose of a frame that turns further from the drawn one than a hand can
// turn is not drawn; the drawn pose is held, and the track goes on when the tips agree
// with it again (without the restart, which would take the turned pose in the second
// frame, below).
TEST(HandPoseGate, ATurnNoHandMakesIsHeldNotDrawn) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(11);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 20, 420, true, &rvec, &tvec);
  HandPoseParams params;
  params.gate_restart = false;
  HandPoseEstimator estimator(params, model, camera);
  HandPose pose;
  for (int f = 0; f < 10; ++f)
    estimator.Process(f / 30.0, Observe(model, camera, rvec, tvec, 0.3, &rng), &pose);
  ASSERT_TRUE(pose.tracked());
  const cv::Vec3d drawn = pose.rvec;
  // The same hand turned by 60 degrees about its finger axis in one frame.
  const cv::Vec3d turned = TurnedAboutFingers(rvec, 60);
  for (int f = 10; f < 13; ++f) {
    estimator.Process(f / 30.0, Observe(model, camera, turned, tvec, 0.3, &rng), &pose);
    EXPECT_FALSE(pose.tracked()) << f;
    EXPECT_EQ(pose.state, PoseState::kHeld) << f;
    EXPECT_EQ(pose.status, PoseStatus::kTooFast) << f;
    EXPECT_EQ(pose.rvec, drawn) << f;
    EXPECT_LT(pose.confidence, 1.0);
  }
  estimator.Process(13 / 30.0, Observe(model, camera, rvec, tvec, 0.3, &rng), &pose);
  EXPECT_TRUE(pose.tracked());
  EXPECT_LT(RotationErrorDeg(pose.rvec, rvec), 2.0);
}

// The restart: a turned pose that could start a track by itself (five points, a clear
// mirror) and that the next frame measures again is the hand: it is drawn from the second
// frame, and the track goes on from it. One frame of it alone is held; one that cannot
// start a track (four tips and no palm centre) is held however long it lasts.
TEST(HandPoseGate, ATurnMeasuredTwiceStartsTheTrackAfresh) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(11);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 20, 420, true, &rvec, &tvec);
  const cv::Vec3d turned = TurnedAboutFingers(rvec, 60);
  for (const bool four : {false, true}) {
    HandPoseEstimator estimator(HandPoseParams{}, model, camera);
    HandPose pose;
    int f = 0;
    for (; f < 10; ++f)
      estimator.Process(f / 30.0, Observe(model, camera, rvec, tvec, 0.3, &rng), &pose);
    ASSERT_TRUE(pose.tracked());
    const cv::Vec3d drawn = pose.rvec;
    // One frame turned, one back, then the turned pose frame after frame.
    const auto observe = [&](const cv::Vec3d& r) {
      PoseObservation obs = Observe(model, camera, r, tvec, 0.3, &rng);
      if (four && r == turned) obs.present[4] = obs.present[kPalmPoint] = false;
      return obs;
    };
    estimator.Process(f++ / 30.0, observe(turned), &pose);
    EXPECT_EQ(pose.status, PoseStatus::kTooFast) << four;
    estimator.Process(f++ / 30.0, observe(rvec), &pose);
    EXPECT_TRUE(pose.tracked()) << four;
    estimator.Process(f++ / 30.0, observe(turned), &pose);
    EXPECT_EQ(pose.status, PoseStatus::kTooFast) << four;
    EXPECT_LT(RotationErrorDeg(pose.rvec, drawn), 2.0) << four;
    for (int k = 0; k < 4; ++k) {
      estimator.Process(f++ / 30.0, observe(turned), &pose);
      if (four) {
        EXPECT_EQ(pose.status, PoseStatus::kTooFast) << k;
      } else {
        EXPECT_TRUE(pose.tracked()) << k;
        EXPECT_LT(RotationErrorDeg(pose.rvec, turned), 2.0) << k;
      }
    }
  }
}

// A hand turning steadily at 150 deg/s (the synthetic flip sequence turns at up to 151) is
// followed frame by frame.
TEST(HandPoseGate, ASteadyTurnIsFollowed) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(12);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 10, 450, true, &rvec, &tvec);
  cv::Matx33d start;
  cv::Rodrigues(rvec, start);
  HandPoseParams params;
  params.smooth = false;
  HandPoseEstimator estimator(params, model, camera);
  for (int f = 0; f < 12; ++f) {
    cv::Matx33d turn;
    cv::Rodrigues(cv::Vec3d(0, 150.0 / 30 * f * M_PI / 180, 0), turn);
    cv::Vec3d now;
    cv::Rodrigues(start * turn, now);
    HandPose pose;
    estimator.Process(f / 30.0, Observe(model, camera, now, tvec, 0.3, &rng), &pose);
    ASSERT_TRUE(pose.tracked()) << f << " " << PoseStatusName(pose.status);
    EXPECT_LT(RotationErrorDeg(pose.rvec, now), 3.0) << f;
  }
}

// Four points start no track (their pose is the wrong one about as often as the right one
// on the pool's frames, docs/pose.md); once five have started it, four carry it on.
TEST(HandPoseGate, FourPointsCarryATrackButStartNone) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(13);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 25, 450, true, &rvec, &tvec);
  HandPoseEstimator estimator(HandPoseParams{}, model, camera);
  const auto four = [&] {
    PoseObservation obs = Observe(model, camera, rvec, tvec, 0.3, &rng);
    obs.present[0] = false;  // the thumb hidden
    obs.present[kPalmPoint] = false;
    return obs;
  };
  HandPose pose;
  estimator.Process(0, four(), &pose);
  EXPECT_EQ(pose.status, PoseStatus::kUnconfirmed);
  EXPECT_FALSE(pose.drawn());
  estimator.Process(1 / 30.0, Observe(model, camera, rvec, tvec, 0.3, &rng), &pose);
  EXPECT_TRUE(pose.tracked());
  for (int f = 2; f < 6; ++f) {
    estimator.Process(f / 30.0, four(), &pose);
    EXPECT_TRUE(pose.tracked()) << f;
    EXPECT_EQ(pose.inliers, 4);
    EXPECT_LT(pose.confidence, 0.8);
  }
}

// Four points of one frame start no track, but frames that agree add their fits' lead over
// the mirror (acquire_frames): a still hand seen with four tips starts one within that many
// frames, at its pose. Frames that do not agree (the hand seen turned by 60 degrees every
// other frame) add nothing, and a single frame decides alone with acquire_frames 1.
TEST(HandPoseGate, FourPointsStartATrackWhenAgreeingFramesAddUp) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  // A view (tilted by up to 40 degrees) whose four-point fit beats its mirror frame after
  // frame at 0.3 px of scatter; four points alone never start a track, however clear.
  std::mt19937 rng(14);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 40, 450, true, &rvec, &tvec);
  const cv::Vec3d turned = TurnedAboutFingers(rvec, 60);
  const auto four = [&](const cv::Vec3d& r) {
    PoseObservation obs = Observe(model, camera, r, tvec, 0.3, &rng);
    obs.present[0] = false;  // the thumb hidden
    obs.present[kPalmPoint] = false;
    return obs;
  };
  for (const int frames : {1, 5}) {
    HandPoseParams params;
    params.acquire_frames = frames;
    for (const bool alternate : {false, true}) {
      HandPoseEstimator estimator(params, model, camera);
      HandPose pose;
      int first = -1;
      for (int f = 0; f < 8 && first < 0; ++f) {
        estimator.Process(f / 30.0, four(alternate && f % 2 ? turned : rvec), &pose);
        if (pose.tracked())
          first = f;
        else
          EXPECT_EQ(pose.status, PoseStatus::kUnconfirmed) << frames << " " << f;
      }
      if (frames == 1 || alternate) {
        EXPECT_EQ(first, -1) << frames << " " << alternate;
      } else {
        EXPECT_GE(first, 1);  // never the first frame alone
        EXPECT_LT(first, frames);
        EXPECT_LT(RotationErrorDeg(pose.raw_rvec, rvec), 3.0);
      }
    }
  }
}

// The palm check: tips that fit a pose putting the palm centre a palm radius away from
// the seen palm are no pose.
TEST(HandPoseGate, APalmAwayFromTheFittedOneIsNoPose) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(14);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 20, 450, true, &rvec, &tvec);
  PoseObservation obs = Observe(model, camera, rvec, tvec, 0.3, &rng);
  obs.palm_radius_px = 30;
  HandPoseEstimator estimator(HandPoseParams{}, model, camera);
  HandPose pose;
  estimator.Process(0, obs, &pose);
  EXPECT_TRUE(pose.tracked());
  obs.points[kPalmPoint] += cv::Point2f(30, 0);
  estimator.Reset();
  estimator.Process(0, obs, &pose);
  EXPECT_EQ(pose.status, PoseStatus::kOffPalm);
  EXPECT_FALSE(pose.drawn());
}

// A hand region joined to a wall of skin's colour: its deepest point, the seen palm
// centre, lies in the wall, far from the hand's palm. A fit whose projected palm lies deep
// in the region (at least palm_depth_share of the fit's own palm radius) passes the palm
// check; one whose palm falls outside the region does not, nor does any without the
// region's depth.
TEST(HandPoseGate, AFitWhosePalmLiesDeepInAJoinedRegionIsAPose) {
  const HandModel model = DefaultModel();
  const CameraModel camera = TestCamera();
  std::mt19937 rng(14);
  cv::Vec3d rvec, tvec;
  RandomPose(&rng, 20, 450, true, &rvec, &tvec);
  PoseObservation obs = Observe(model, camera, rvec, tvec, 0.3, &rng);
  const cv::Point2f palm = obs.points[kPalmPoint];
  const float radius =
      0.35f * static_cast<float>(cv::norm(obs.points[static_cast<int>(Finger::kMiddle)] - palm));
  // The palm disc, and a wall beyond it that is deeper: the seen palm centre moves there.
  cv::Mat region(camera.image_size, CV_8UC1, cv::Scalar(0));
  cv::circle(region, palm, cvRound(radius), 255, cv::FILLED);
  const cv::Rect wall(cvRound(palm.x + 0.5f * radius), cvRound(palm.y - 2 * radius),
                      cvRound(4 * radius), cvRound(4 * radius));
  cv::rectangle(region, wall, 255, cv::FILLED);
  obs.points[kPalmPoint] = cv::Point2f(wall.x + 2 * radius, wall.y + 2 * radius);
  obs.palm_radius_px = 2 * radius;
  cv::Mat distance;
  cv::distanceTransform(region, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  const cv::Point seen(cvRound(obs.points[kPalmPoint].x), cvRound(obs.points[kPalmPoint].y));
  ASSERT_NEAR(distance.at<float>(seen), 2 * radius, 1.5);
  HandPoseEstimator estimator(HandPoseParams{}, model, camera);
  HandPose pose;
  estimator.Process(0, obs, &pose);  // no depth: the palm check alone refuses it
  EXPECT_EQ(pose.status, PoseStatus::kOffPalm);
  obs.depth.distance = distance;
  estimator.Reset();
  estimator.Process(0, obs, &pose);
  ASSERT_TRUE(pose.tracked()) << PoseStatusName(pose.status);
  EXPECT_LT(RotationErrorDeg(pose.rvec, rvec), 2.0);
  // The hand's palm cut out of the region: the fit's palm lies outside it.
  cv::circle(region, palm, cvRound(radius), 0, cv::FILLED);
  cv::rectangle(region, wall, 255, cv::FILLED);
  cv::distanceTransform(region, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  obs.depth.distance = distance;
  estimator.Reset();
  estimator.Process(0, obs, &pose);
  EXPECT_EQ(pose.status, PoseStatus::kOffPalm);
  // And with the depth test turned off.
  HandPoseParams off;
  off.palm_depth_share = 0;
  cv::circle(region, palm, cvRound(radius), 255, cv::FILLED);
  cv::distanceTransform(region, distance, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  obs.depth.distance = distance;
  HandPoseEstimator without(off, model, camera);
  without.Process(0, obs, &pose);
  EXPECT_EQ(pose.status, PoseStatus::kOffPalm);
}

TEST(HandPose, ParamsAreValidated) {
  HandPoseParams params;
  params.min_distance_mm = 900;
  params.max_distance_mm = 800;
  EXPECT_THROW(HandPoseEstimator(params, DefaultModel(), TestCamera()), Error);
}

}  // namespace
}  // namespace handar

namespace handar {
namespace {

// Exact normalised projections of the model's points under (rotation, translation).
void ProjectNormalized(const std::array<Eigen::Vector3d, kPosePoints>& object,
                       const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation,
                       std::array<Eigen::Vector2d, kPosePoints>* image) {
  for (int i = 0; i < kPosePoints; ++i) {
    const Eigen::Vector3d x = rotation * object[i] + translation;
    (*image)[i] = x.head<2>() / x.z();
  }
}

std::array<Eigen::Vector3d, kPosePoints> ModelPoints(const HandModel& model) {
  std::array<Eigen::Vector3d, kPosePoints> object;
  for (int i = 0; i < 5; ++i) object[i] = model.fingertips[i];
  object[kPalmPoint] = model.palm_center;
  return object;
}

Eigen::Matrix3d ToEigen(const cv::Vec3d& rvec) {
  cv::Matx33d r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d out;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) out(i, j) = r(i, j);
  return out;
}

TEST(RefinePoseLM, RecoversKnownPosesFromExactCorrespondences) {
  const std::array<Eigen::Vector3d, kPosePoints> object = ModelPoints(DefaultModel());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> axis(-1, 1), shift(-20, 20);
  for (int i = 0; i < 200; ++i) {
    cv::Vec3d rvec, tvec;
    RandomPose(&rng, 60, 250 + 5 * i, i % 2 == 0, &rvec, &tvec);
    const Eigen::Matrix3d rotation = ToEigen(rvec);
    const Eigen::Vector3d translation(tvec[0], tvec[1], tvec[2]);
    std::array<Eigen::Vector2d, kPosePoints> image;
    ProjectNormalized(object, rotation, translation, &image);
    // Start up to ~9 degrees and 20 mm (each axis) away.
    const Eigen::Vector3d w(axis(rng), axis(rng), axis(rng));
    Eigen::Matrix3d r = Eigen::AngleAxisd(0.15 * axis(rng), w.normalized()) * rotation;
    Eigen::Vector3d t = translation + Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
    const int n = i % 3 == 0 ? 4 : (i % 3 == 1 ? 5 : 6);  // 4, 5 and 6 points
    const double cost = RefinePoseLM(object.data(), image.data(), n, 50, &r, &t);
    EXPECT_LT(cost, 1e-20) << i;
    EXPECT_LT(Eigen::Quaterniond(r).angularDistance(Eigen::Quaterniond(rotation)), 1e-6) << i;
    EXPECT_LT((t - translation).norm(), 1e-6) << i;
  }
}

TEST(RefinePoseLM, ReachesTheSameMinimumAsOpenCVOnNoisyPoints) {
  const std::array<Eigen::Vector3d, kPosePoints> object = ModelPoints(DefaultModel());
  std::mt19937 rng(12);
  std::normal_distribution<double> noise(0, 1.0 / 600);  // one pixel at f = 600
  std::vector<cv::Point3d> object_cv;
  for (const auto& p : object) object_cv.emplace_back(p.x(), p.y(), p.z());
  for (int i = 0; i < 100; ++i) {
    cv::Vec3d rvec, tvec;
    RandomPose(&rng, 45, 400, true, &rvec, &tvec);
    const Eigen::Matrix3d rotation = ToEigen(rvec);
    const Eigen::Vector3d translation(tvec[0], tvec[1], tvec[2]);
    std::array<Eigen::Vector2d, kPosePoints> image;
    ProjectNormalized(object, rotation, translation, &image);
    std::vector<cv::Point2d> image_cv;
    for (auto& p : image) {
      p += Eigen::Vector2d(noise(rng), noise(rng));
      image_cv.emplace_back(p.x(), p.y());
    }
    Eigen::Matrix3d r = rotation;
    Eigen::Vector3d t = translation;
    RefinePoseLM(object.data(), image.data(), kPosePoints, 50, &r, &t);
    cv::Vec3d rvec_cv = rvec, tvec_cv = tvec;
    cv::solvePnPRefineLM(
        object_cv, image_cv, cv::Matx33d::eye(), cv::noArray(), rvec_cv, tvec_cv,
        cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-14));
    EXPECT_LT(Eigen::Quaterniond(r).angularDistance(Eigen::Quaterniond(ToEigen(rvec_cv))), 1e-6)
        << i;
    EXPECT_LT((t - Eigen::Vector3d(tvec_cv[0], tvec_cv[1], tvec_cv[2])).norm(), 1e-4) << i;
  }
}

}  // namespace
}  // namespace handar
