// Fingertips, palm centre, finger names and handedness on synthetic silhouettes whose
// fingertips are known exactly (synth/silhouette.h), through the mask-level stages
// (HandExtractor + FingertipDetector + FingerIdentifier) and through the whole colour
// chain (HandFeatureExtractor on the silhouette painted over a real photo).
//
// Detection (right count, every finger found, names, side) and precision (every tip
// within 2 px) are separate tests, so a precision defect does not hide detection ones.
#include "vision/fingertips.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <initializer_list>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/paths.h"
#include "synth/silhouette.h"
#include "vision/finger_identity.h"
#include "vision/hand_extractor.h"
#include "vision/hand_features.h"

namespace handar {
namespace {

constexpr double kTipPrecisionPx = 2.0;
const cv::Scalar kSkinBgr(105, 140, 196);  // eq. 1: Cb 101.1, Cr 158.8, inside the default box

using Extended = std::array<bool, 5>;
constexpr Extended kOpen = {true, true, true, true, true};
// Subsets of extended fingers (thumb→little) and the fist.
constexpr Extended kSubsets[] = {
    {false, true, false, false, false},   // index: pointing
    {false, true, true, false, false},    // index + middle: V
    {false, true, true, true, false},     // three fingers
    {true, true, false, false, false},    // thumb + index: L
    {true, true, true, false, false},     // thumb, index, middle
    {false, false, false, false, false},  // fist
};

// Palm radius r on a frame scaled with it, from a 160x120 thumbnail (which the colour
// chain upsamples) to 720p.
struct Scale {
  cv::Size size;
  double palm_radius;
};
const Scale kScales[] = {{{160, 120}, 15}, {{320, 240}, 30}, {{640, 480}, 60}, {{1280, 720}, 120}};
const Scale kReferenceScale = {{640, 480}, 50};

enum class Chain { kMask, kColour };

double Distance(cv::Point2d a, cv::Point2d b) { return std::hypot(a.x - b.x, a.y - b.y); }

// A tip counts as found within a tenth of the palm radius (neighbouring tips are half a
// radius apart or more), the palm centre within a few pixels: the distance-transform
// maximum lies on a ridge of the elongated palm, a little off the ellipse centre.
double FoundTolerance(double palm_radius) { return std::max(3.0, 0.1 * palm_radius); }
double PalmTolerance(double palm_radius) { return std::max(3.0, 0.06 * palm_radius); }

// The sky of assets/backgrounds/home.jpg. The rest of that photo is a yellow facade
// whose chrominance is skin under eq. 1-2 (a limit of any colour model, not a bug), so
// the chain tests paint their hands over the sky: clouds and birds, no skin.
const cv::Mat& Background() {
  static const cv::Mat background = [] {
    const cv::Mat photo = cv::imread(DataPath("assets/backgrounds/home.jpg"));
    return photo.empty() ? photo : cv::Mat(photo(cv::Rect(0, 0, 256, 160)).clone());
  }();
  return background;
}

SilhouetteSpec Spec(const Scale& scale, double rotation_deg, HandSide side,
                    const Extended& extended = kOpen) {
  SilhouetteSpec spec;
  spec.size = scale.size;
  spec.palm_radius = scale.palm_radius;
  // Room for the fingers above the palm: the middle tip is ~3.1 radii from the centre.
  const double r = scale.palm_radius;
  spec.palm_center =
      cv::Point2d(scale.size.width * 0.5,
                  std::min(scale.size.height - 1.2 * r, 3.5 * r + 0.1 * scale.size.height));
  spec.rotation_deg = rotation_deg;
  spec.side = side;
  spec.extended = extended;
  return spec;
}

std::string Describe(const SilhouetteSpec& spec, Chain chain) {
  std::ostringstream out;
  out << (chain == Chain::kMask ? "mask chain: " : "colour chain: ")
      << (spec.side == HandSide::kRight ? "right" : "left") << " hand, " << spec.size << ", palm "
      << spec.palm_center << " r=" << spec.palm_radius << ", rotation " << spec.rotation_deg
      << " deg, extended ";
  for (bool e : spec.extended) out << e;
  return out.str();
}

std::string DescribeTips(const Hand& hand) {
  std::ostringstream out;
  for (const Fingertip& tip : hand.fingertips) out << tip.position << " ";
  return out.str();
}

std::vector<Hand> DetectOnMask(const cv::Mat& mask,
                               const FingertipParams& params = FingertipParams{}) {
  HandExtractor extractor{HandExtractorParams{}};
  FingertipDetector detector{params};
  std::vector<Hand> hands;
  extractor.Process(mask, &hands);
  for (size_t i = 0; i < hands.size(); ++i)
    detector.Process(extractor.region(static_cast<int>(i)), mask.size(), hands[i],
                     &hands[i].fingertips);
  FingerIdentifier{FingerIdentityParams{}}.Process(&hands);
  return hands;
}

std::vector<Hand> DetectOnFrame(const cv::Mat& mask, uint64_t seed) {
  const cv::Mat frame = PaintSkin(mask, Background(), kSkinBgr, 2.0, seed);
  HandFeatureExtractor extractor{HandFeatureParams{}};
  std::vector<Hand> hands;
  extractor.Process(frame, &hands);
  return hands;
}

std::vector<Hand> Detect(Chain chain, const cv::Mat& mask, uint64_t seed = 1) {
  return chain == Chain::kMask ? DetectOnMask(mask) : DetectOnFrame(mask, seed);
}

double NearestTip(const Hand& hand, cv::Point2d p) {
  double nearest = 1e9;
  for (const Fingertip& tip : hand.fingertips)
    nearest = std::min(nearest, Distance(tip.position, p));
  return nearest;
}

// As many tips as extended fingers, each truth tip with a detected one near it
// (matched by nearest), palm centre and radius near the truth.
void ExpectDetected(const Hand& hand, const SilhouetteTruth& truth, double palm_radius) {
  ASSERT_EQ(hand.fingertips.size(), truth.fingertips.size()) << "detected: " << DescribeTips(hand);
  for (size_t f = 0; f < truth.fingertips.size(); ++f)
    EXPECT_LE(NearestTip(hand, truth.fingertips[f]), FoundTolerance(palm_radius))
        << "truth tip " << f << " at " << truth.fingertips[f]
        << "; detected: " << DescribeTips(hand);
  EXPECT_LE(Distance(hand.palm_center, truth.palm_center), PalmTolerance(palm_radius))
      << "palm " << hand.palm_center << ", truth " << truth.palm_center;
  EXPECT_NEAR(hand.palm_radius, palm_radius, 0.1 * palm_radius + 1);
}

// Tips ordered thumb→little, each carrying its truth finger's name.
void ExpectNamedInOrder(const Hand& hand, const SilhouetteTruth& truth, double palm_radius) {
  ASSERT_EQ(hand.fingertips.size(), truth.fingertips.size());
  for (size_t k = 0; k < truth.fingertips.size(); ++k) {
    EXPECT_LE(Distance(hand.fingertips[k].position, truth.fingertips[k]),
              FoundTolerance(palm_radius))
        << "tip " << k << " is not the " << kFingerNames[static_cast<int>(truth.fingers[k])]
        << " (thumb→little order); detected: " << DescribeTips(hand);
    EXPECT_EQ(static_cast<int>(hand.fingertips[k].finger), static_cast<int>(truth.fingers[k]))
        << "tip " << k << " should be the " << kFingerNames[static_cast<int>(truth.fingers[k])];
  }
}

// One hand in the frame: detected, and when the thumb is out, named and sided.
void CheckOneHand(Chain chain, const SilhouetteSpec& spec, uint64_t seed = 1) {
  SCOPED_TRACE(Describe(spec, chain));
  cv::Mat mask;
  const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
  const std::vector<Hand> hands = Detect(chain, mask, seed);
  ASSERT_EQ(hands.size(), 1u);
  ASSERT_NO_FATAL_FAILURE(ExpectDetected(hands[0], truth, spec.palm_radius));
  if (!spec.extended[0]) return;  // without the thumb neither names nor side are defined
  ExpectNamedInOrder(hands[0], truth, spec.palm_radius);
  EXPECT_EQ(HandSideName(hands[0].side), HandSideName(spec.side));
}

// Checks every truth tip is within kTipPrecisionPx of its nearest detected tip.
void ExpectTipsPrecise(Chain chain, const SilhouetteSpec& spec) {
  cv::Mat mask;
  const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
  const std::vector<Hand> hands = Detect(chain, mask);
  if (hands.size() != 1 || hands[0].fingertips.size() != truth.fingertips.size()) {
    ADD_FAILURE() << Describe(spec, chain) << ": wrong count";
    return;
  }
  for (size_t f = 0; f < truth.fingertips.size(); ++f) {
    const double error = NearestTip(hands[0], truth.fingertips[f]);
    EXPECT_LE(error, kTipPrecisionPx)
        << Describe(spec, chain) << ": " << kFingerNames[static_cast<int>(truth.fingers[f])];
  }
}

void CheckTipPrecision(Chain chain) {
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    for (double rotation = -60; rotation <= 60; rotation += 20)
      ExpectTipsPrecise(chain, Spec(kReferenceScale, rotation, side));
    for (const Scale& scale : kScales) ExpectTipsPrecise(chain, Spec(scale, 10, side));
    for (const Extended& extended : kSubsets)
      ExpectTipsPrecise(chain, Spec(kReferenceScale, 20, side, extended));
  }
}

TEST(Fingertips, BackgroundHasNoSkin) {
  ASSERT_FALSE(Background().empty()) << DataPath("assets/backgrounds/home.jpg");
  for (const Scale& scale : kScales) {
    const cv::Mat empty = cv::Mat::zeros(scale.size, CV_8UC1);
    EXPECT_TRUE(DetectOnFrame(empty, 1).empty()) << scale.size;
  }
}

TEST(Fingertips, OpenHandSilhouette) {
  SilhouetteSpec spec;
  cv::Mat mask;
  const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
  HandExtractor extractor{HandExtractorParams{}};
  std::vector<Hand> hands;
  extractor.Process(mask, &hands);
  ASSERT_EQ(hands.size(), 1u);
  FingertipDetector detector{FingertipParams{}};
  detector.Process(extractor.region(0), mask.size(), hands[0], &hands[0].fingertips);
  EXPECT_EQ(hands[0].fingertips.size(), 5u);
  ExpectDetected(hands[0], truth, spec.palm_radius);
  // The wrist is where the arm leaves the image: straight down.
  EXPECT_NEAR(hands[0].wrist_direction.x, 0, 0.05);
  EXPECT_NEAR(hands[0].wrist_direction.y, 1, 0.05);
}

TEST(Fingertips, OpenHandRotationsOnMask) {
  for (HandSide side : {HandSide::kRight, HandSide::kLeft})
    for (double rotation = -60; rotation <= 60; rotation += 15)
      CheckOneHand(Chain::kMask, Spec(kReferenceScale, rotation, side));
}

TEST(Fingertips, OpenHandRotationsThroughColourChain) {
  for (HandSide side : {HandSide::kRight, HandSide::kLeft})
    for (double rotation = -60; rotation <= 60; rotation += 15)
      CheckOneHand(Chain::kColour, Spec(kReferenceScale, rotation, side),
                   static_cast<uint64_t>(rotation + 100));
}

TEST(Fingertips, PalmRadiiOnMask) {
  for (const Scale& scale : kScales)
    for (HandSide side : {HandSide::kRight, HandSide::kLeft})
      for (double rotation : {-10.0, 25.0}) CheckOneHand(Chain::kMask, Spec(scale, rotation, side));
}

void CheckScalesThroughColourChain(bool small) {
  for (const Scale& scale : kScales) {
    if ((scale.size.height < 480) != small) continue;
    for (HandSide side : {HandSide::kRight, HandSide::kLeft})
      for (double rotation : {-10.0, 25.0})
        CheckOneHand(Chain::kColour, Spec(scale, rotation, side));
  }
}

TEST(Fingertips, PalmRadiiThroughColourChain) { CheckScalesThroughColourChain(false); }

TEST(Fingertips, SmallFramesThroughColourChain) { CheckScalesThroughColourChain(true); }

TEST(Fingertips, FingerSubsetsOnMask) {
  for (const Extended& extended : kSubsets)
    for (HandSide side : {HandSide::kRight, HandSide::kLeft})
      for (double rotation : {-30.0, 0.0, 30.0})
        CheckOneHand(Chain::kMask, Spec(kReferenceScale, rotation, side, extended));
}

TEST(Fingertips, FingerSubsetsThroughColourChain) {
  for (const Extended& extended : kSubsets)
    for (HandSide side : {HandSide::kRight, HandSide::kLeft})
      for (double rotation : {-30.0, 0.0, 30.0})
        CheckOneHand(Chain::kColour, Spec(kReferenceScale, rotation, side, extended));
}

TEST(Fingertips, TipsWithin2PxOnMask) { CheckTipPrecision(Chain::kMask); }

TEST(Fingertips, TipsWithin2PxThroughColourChain) { CheckTipPrecision(Chain::kColour); }

TEST(Fingertips, SideFollowsPalmAndMirrorConventions) {
  // A right hand showing its palm, fingers up, has its thumb on the image right; the
  // back of the hand or a mirrored image flips the side, both together flip it back.
  cv::Mat mask;
  DrawHandSilhouette(Spec(kReferenceScale, 0, HandSide::kRight), &mask);
  const std::vector<Hand> hands = DetectOnMask(mask);
  ASSERT_EQ(hands.size(), 1u);
  ASSERT_EQ(hands[0].fingertips.size(), 5u);
  EXPECT_EQ(hands[0].fingertips[0].finger, Finger::kThumb);
  EXPECT_GT(hands[0].fingertips[0].position.x,
            hands[0].palm_center.x + kReferenceScale.palm_radius);
  EXPECT_EQ(hands[0].side, HandSide::kRight);
  EXPECT_EQ(hands[0].side_confidence, 1.0f);
  struct Case {
    bool palm_faces_camera, mirrored;
    HandSide expected;
  };
  for (const Case& c : {Case{true, false, HandSide::kRight}, Case{false, false, HandSide::kLeft},
                        Case{true, true, HandSide::kLeft}, Case{false, true, HandSide::kRight}}) {
    FingerIdentityParams params;
    params.palm_faces_camera = c.palm_faces_camera;
    params.mirrored = c.mirrored;
    std::vector<Hand> one = {hands[0]};
    FingerIdentifier{params}.Process(&one);
    EXPECT_EQ(one[0].side, c.expected)
        << "palm_faces_camera=" << c.palm_faces_camera << " mirrored=" << c.mirrored;
  }
}

TEST(Fingertips, IdentifierOrdersShuffledTips) {
  // The identifier's order does not depend on the detector's: reversed and rotated
  // input orders give thumb→little.
  for (HandSide side : {HandSide::kRight, HandSide::kLeft}) {
    const SilhouetteSpec spec = Spec(kReferenceScale, 20, side);
    SCOPED_TRACE(Describe(spec, Chain::kMask));
    cv::Mat mask;
    const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
    std::vector<Hand> hands = DetectOnMask(mask);
    ASSERT_EQ(hands.size(), 1u);
    ASSERT_EQ(hands[0].fingertips.size(), 5u);
    for (int shuffle = 0; shuffle < 3; ++shuffle) {
      std::vector<Hand> one = {hands[0]};
      std::vector<Fingertip>& tips = one[0].fingertips;
      if (shuffle == 0) std::reverse(tips.begin(), tips.end());
      if (shuffle == 1) std::rotate(tips.begin(), tips.begin() + 2, tips.end());
      if (shuffle == 2) std::swap(tips[0], tips[4]);
      for (Fingertip& tip : tips) tip.finger = Finger::kUnknown;
      FingerIdentifier{FingerIdentityParams{}}.Process(&one);
      ExpectNamedInOrder(one[0], truth, spec.palm_radius);
      EXPECT_EQ(one[0].side, side);
    }
  }
}

TEST(Fingertips, FiveTipsNameTheThumbByItsGapNotItsHeight) {
  // Five tips as the marker hand shows them when it tilts about its axis (measured on
  // FoundationOnSynth.TrackerKeepsFingertipIds' frame 0): angles about the palm centre
  // from the hand's up direction, positive to the image right, and heights above the
  // palm centre. The thumb (at -49.4 deg, 34.6 deg from the index) rises higher than the
  // little finger (at 52.2 deg, 24.2 deg from the ring finger); with all five out, no
  // folded finger opens a gap, so the wider gap names the thumb: a left hand.
  const std::array<std::pair<double, double>, 5> angle_height = {
      {{52.2, 93}, {28.0, 145}, {3.2, 179}, {-14.8, 183}, {-49.4, 130}}};
  Hand hand;
  hand.palm_center = {320, 300};
  hand.palm_radius = 60;
  hand.wrist_direction = {0, 1};  // up is image-up, right is image-right
  for (const auto& [deg, height] : angle_height) {
    const double a = deg * M_PI / 180, reach = height / std::cos(a);
    Fingertip tip;
    tip.position = hand.palm_center + cv::Point2f(static_cast<float>(reach * std::sin(a)),
                                                  static_cast<float>(-height));
    hand.fingertips.push_back(tip);
  }
  std::vector<Hand> hands = {hand};
  FingerIdentifier{FingerIdentityParams{}}.Process(&hands);
  const std::vector<Fingertip>& tips = hands[0].fingertips;
  ASSERT_EQ(tips.size(), 5u);
  EXPECT_EQ(tips[0].finger, Finger::kThumb);
  EXPECT_LT(tips[0].position.x, hand.palm_center.x - 100);  // the tip at -49.4 deg
  EXPECT_EQ(tips[4].finger, Finger::kLittle);
  EXPECT_GT(tips[4].position.x, hand.palm_center.x + 100);
  EXPECT_EQ(hands[0].side, HandSide::kLeft);
}

TEST(Fingertips, FiveTipsNameTheWiderEndTheThumb) {
  // A foreshortened hand, fingers up: the little finger (at +60 deg) stands
  // 35 deg from the ring finger, the thumb (at -40 deg) 26 deg from the index. By the gaps
  // alone the little finger would be the thumb (a right hand); its width, 11 px against
  // the thumb's 18 (ratio 1.64, above thumb_width_ratio 1.15), names the thumb.
  const std::array<std::pair<double, double>, 5> angle_height = {
      {{60, 90}, {25, 145}, {3, 179}, {-14, 183}, {-40, 130}}};
  const std::array<float, 5> widths = {11, 14, 15, 14, 18};
  auto identify = [&](bool with_widths, float thumb_width) {
    Hand hand;
    hand.palm_center = {320, 300};
    hand.palm_radius = 60;
    hand.wrist_direction = {0, 1};
    for (size_t i = 0; i < 5; ++i) {
      const double a = angle_height[i].first * M_PI / 180, height = angle_height[i].second;
      Fingertip tip;
      tip.position = hand.palm_center + cv::Point2f(static_cast<float>(height * std::tan(a)),
                                                    static_cast<float>(-height));
      tip.width = with_widths ? (i == 4 ? thumb_width : widths[i]) : 0;
      hand.fingertips.push_back(tip);
    }
    std::vector<Hand> hands = {hand};
    FingerIdentifier{FingerIdentityParams{}}.Process(&hands);
    return hands[0];
  };
  const Hand by_width = identify(true, 18);
  ASSERT_EQ(by_width.fingertips.size(), 5u);
  EXPECT_EQ(by_width.fingertips[0].finger, Finger::kThumb);
  EXPECT_LT(by_width.fingertips[0].position.x, 320 - 100);  // the tip at -40 deg
  EXPECT_EQ(by_width.side, HandSide::kLeft);
  // Without widths, or with ends of about one width (12 against 11), the gap decides.
  EXPECT_EQ(identify(false, 0).side, HandSide::kRight);
  EXPECT_EQ(identify(true, 12).side, HandSide::kRight);
}

void CheckTwoHands(std::initializer_list<double> rotations) {
  for (Chain chain : {Chain::kMask, Chain::kColour})
    for (double rotation : rotations) {
      // The left hand on the image left (its thumb points left), the right on the right,
      // leaning toward each other so their forearms part (arms that touch are one region).
      SilhouetteSpec left = Spec({{640, 480}, 40}, rotation, HandSide::kLeft);
      SilhouetteSpec right = Spec({{640, 480}, 40}, -rotation, HandSide::kRight);
      left.palm_center.x = 170;
      right.palm_center.x = 470;
      SCOPED_TRACE(Describe(left, chain) + " + " + Describe(right, chain));
      cv::Mat mask;
      const SilhouetteTruth left_truth = DrawHandSilhouette(left, &mask);
      const SilhouetteTruth right_truth = DrawHandSilhouette(right, &mask);
      const std::vector<Hand> hands = Detect(chain, mask);
      ASSERT_EQ(hands.size(), 2u);
      const int l = hands[0].palm_center.x < hands[1].palm_center.x ? 0 : 1;
      EXPECT_EQ(HandSideName(hands[l].side), "left");
      EXPECT_EQ(HandSideName(hands[1 - l].side), "right");
      ASSERT_NO_FATAL_FAILURE(ExpectDetected(hands[l], left_truth, left.palm_radius));
      ASSERT_NO_FATAL_FAILURE(ExpectDetected(hands[1 - l], right_truth, right.palm_radius));
      ExpectNamedInOrder(hands[l], left_truth, left.palm_radius);
      ExpectNamedInOrder(hands[1 - l], right_truth, right.palm_radius);
    }
}

TEST(Fingertips, OfSixTipsTheFiveOfLeastSpanAreKeptAndNamed) {
  // The five tips of FiveTipsNameTheThumbByItsGapNotItsHeight and a sixth beyond the
  // little finger, far out to the side and low: the corner of a skin-coloured wall
  // joined to the hand. The five of least angular span are the hand's, named as before.
  const std::array<std::pair<double, double>, 6> angle_height = {
      {{95.0, -10}, {52.2, 93}, {28.0, 145}, {3.2, 179}, {-14.8, 183}, {-49.4, 130}}};
  Hand hand;
  hand.palm_center = {320, 300};
  hand.palm_radius = 60;
  hand.wrist_direction = {0, 1};
  for (const auto& [deg, height] : angle_height) {
    const double a = deg * M_PI / 180;
    const double reach = std::abs(std::cos(a)) > 0.2 ? height / std::cos(a) : 200.0;
    Fingertip tip;
    tip.position = hand.palm_center + cv::Point2f(static_cast<float>(reach * std::sin(a)),
                                                  static_cast<float>(-reach * std::cos(a)));
    hand.fingertips.push_back(tip);
  }
  const cv::Point2f spurious = hand.fingertips[0].position;
  std::vector<Hand> hands = {hand};
  FingerIdentifier{FingerIdentityParams{}}.Process(&hands);
  const std::vector<Fingertip>& tips = hands[0].fingertips;
  ASSERT_EQ(tips.size(), 5u);
  for (const Fingertip& tip : tips) EXPECT_GT(cv::norm(tip.position - spurious), 1.0);
  EXPECT_EQ(tips[0].finger, Finger::kThumb);
  EXPECT_EQ(tips[4].finger, Finger::kLittle);
  EXPECT_EQ(hands[0].side, HandSide::kLeft);
}

TEST(Fingertips, TwoHandsInOneFrame) { CheckTwoHands({0.0, 15.0}); }

TEST(Fingertips, TwoHandsWithArmsFromTheCorners) { CheckTwoHands({30.0}); }

TEST(Fingertips, ArmLeavingThroughACorner) {
  // A hand leaning 30 deg whose forearm leaves the frame through the bottom-left corner.
  for (Chain chain : {Chain::kMask, Chain::kColour}) {
    SilhouetteSpec spec = Spec({{640, 480}, 40}, 30, HandSide::kLeft);
    spec.palm_center = {(479 - 188) * std::tan(30 * M_PI / 180), 188};
    CheckOneHand(chain, spec);
  }
}

TEST(Fingertips, ArmEndingInsideTheFrame) {
  // A sleeve ends the arm in view: the region touches no border. The hand at the frame's
  // centre, its forearm `length` palm radii long: the wrist within 15 deg, every tip found.
  auto check = [](double rotation, const Extended& extended, double length) {
    SilhouetteSpec spec = Spec({{640, 480}, 30}, rotation, HandSide::kRight, extended);
    spec.palm_center = {320, 240};
    spec.forearm_length = length;
    SCOPED_TRACE(Describe(spec, Chain::kMask) + ", forearm " + std::to_string(length));
    cv::Mat mask;
    const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
    const std::vector<Hand> hands = DetectOnMask(mask);
    ASSERT_EQ(hands.size(), 1u);
    ASSERT_TRUE((hands[0].bbox & cv::Rect(1, 1, 638, 478)) == hands[0].bbox);
    const double cosine = hands[0].wrist_direction.dot(cv::Point2f(truth.wrist_direction));
    EXPECT_GT(cosine, std::cos(15 * M_PI / 180));
    ExpectDetected(hands[0], truth, spec.palm_radius);
  };
  // A forearm longer than the fingers (more contour far from the palm than they have):
  // open hands, three fingers and fists, turned all the way round.
  for (const Extended& extended : {kOpen, Extended{false, true, true, true, false}, Extended{}})
    for (double rotation = 0; rotation < 360; rotation += 30) check(rotation, extended, 4.5);
  // A cuff at the wrist: no arm branch reaches beyond the fingers, and the wrist lies
  // opposite the fingers' mass (two fingers touching are no arm).
  for (double rotation = 0; rotation < 360; rotation += 45) check(rotation, kOpen, 0.3);
}

TEST(Fingertips, FingersCutOffByTheTopBorder) {
  // A hand near the camera, its fingers cut off by the top border and its arm leaving
  // through the bottom: the wrist points at the arm. The fingers' border runs (each about
  // a finger wide) hold more contour points than the arm's and lie nearer the palm; with
  // them in the mean the wrist was up to 20 deg off, without them it is within 0.3.
  for (double y : {200.0, 230.0})
    for (double rotation : {-20.0, -10.0, 0.0, 10.0, 20.0}) {
      SilhouetteSpec spec = Spec({{640, 480}, 90}, rotation, HandSide::kRight);
      spec.palm_center = {320, y};
      SCOPED_TRACE(Describe(spec, Chain::kMask));
      cv::Mat mask;
      const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
      const auto cut = std::count_if(truth.fingertips.begin(), truth.fingertips.end(),
                                     [](const cv::Point2d& tip) { return tip.y < 0; });
      ASSERT_GE(cut, 2);  // the scene is the one described
      const std::vector<Hand> hands = DetectOnMask(mask);
      ASSERT_EQ(hands.size(), 1u);
      const double cosine = hands[0].wrist_direction.dot(cv::Point2f(truth.wrist_direction));
      EXPECT_GT(cosine, std::cos(5 * M_PI / 180));
    }
}

TEST(Fingertips, AFingerTheBorderCutsIsCountedButGivesNoTip) {
  // The same hands: a finger that leaves the frame shows where it meets the border, not
  // its tip. The marker's tips are the fingers in view, each at its true tip, and the cut
  // ones are counted apart; the gesture's tips, which count fingers, keep them all.
  int scenes = 0;
  for (double y : {200.0, 230.0})
    for (double rotation : {-20.0, 0.0, 20.0}) {
      SilhouetteSpec spec = Spec({{640, 480}, 90}, rotation, HandSide::kRight);
      spec.palm_center = {320, y};
      SCOPED_TRACE(Describe(spec, Chain::kColour));
      cv::Mat mask;
      const SilhouetteTruth truth = DrawHandSilhouette(spec, &mask);
      int cut = 0;
      std::vector<cv::Point2d> seen;
      for (const cv::Point2d& tip : truth.fingertips) {
        if (tip.y < 0) ++cut;
        if (tip.y > 10) seen.push_back(tip);
      }
      if (cut + seen.size() != 5u) continue;  // a tip just at the border: either is right
      ++scenes;
      const std::vector<Hand> hands = DetectOnFrame(mask, 3);
      ASSERT_EQ(hands.size(), 1u);
      const Hand& hand = hands[0];
      EXPECT_EQ(hand.cut_fingers, cut) << DescribeTips(hand);
      ASSERT_EQ(hand.fingertips.size(), seen.size()) << DescribeTips(hand);
      for (const cv::Point2d& tip : seen)
        EXPECT_LT(NearestTip(hand, tip), FoundTolerance(spec.palm_radius)) << tip;
      for (int i = 0; i < hand.cut_fingers; ++i) EXPECT_LT(hand.cut_finger_ends[i].y, 4.0f);
      EXPECT_EQ(ExtendedFingers(hand), 5);
      EXPECT_EQ(hand.gesture_fingertips.size(), 5u);
    }
  EXPECT_GE(scenes, 4);
}

TEST(Fingertips, TwoHandsOneWithoutThumb) {
  // The hand whose thumb is folded takes the side opposite the one that shows it.
  SilhouetteSpec left = Spec({{640, 480}, 40}, 0, HandSide::kLeft);
  SilhouetteSpec right =
      Spec({{640, 480}, 40}, 0, HandSide::kRight, {false, true, true, false, false});
  left.palm_center.x = 180;
  right.palm_center.x = 460;
  cv::Mat mask;
  DrawHandSilhouette(left, &mask);
  DrawHandSilhouette(right, &mask);
  const std::vector<Hand> hands = DetectOnMask(mask);
  ASSERT_EQ(hands.size(), 2u);
  const int l = hands[0].palm_center.x < hands[1].palm_center.x ? 0 : 1;
  EXPECT_EQ(hands[l].side, HandSide::kLeft);
  EXPECT_EQ(hands[1 - l].side, HandSide::kRight);
  EXPECT_EQ(hands[1 - l].side_confidence, 0.5f);
}

TEST(Fingertips, TwoFistsAreSidedByImagePosition) {
  // No thumb to tell: the configured image side of the left hand decides.
  SilhouetteSpec left = Spec({{640, 480}, 40}, 0, HandSide::kLeft, {});
  SilhouetteSpec right = Spec({{640, 480}, 40}, 0, HandSide::kRight, {});
  left.palm_center.x = 460;  // identity.left_hand_image_side defaults to "right"
  right.palm_center.x = 180;
  cv::Mat mask;
  DrawHandSilhouette(left, &mask);
  DrawHandSilhouette(right, &mask);
  const std::vector<Hand> hands = DetectOnMask(mask);
  ASSERT_EQ(hands.size(), 2u);
  const int l = hands[0].palm_center.x > hands[1].palm_center.x ? 0 : 1;
  EXPECT_TRUE(hands[l].fingertips.empty());
  EXPECT_TRUE(hands[1 - l].fingertips.empty());
  EXPECT_EQ(hands[l].side, HandSide::kLeft);
  EXPECT_EQ(hands[1 - l].side, HandSide::kRight);
}

// A round palm of radius 60 px at (320, 300) on a forearm 80 px wide that leaves through
// the bottom border (the wrist straight down), with rounded bars for fingers.
class PalmOnForearm {
 public:
  static constexpr float kRadius = 60, kWidth = 0.38f * kRadius;  // finger_width
  PalmOnForearm() : mask_(480, 640, CV_8UC1, cv::Scalar(0)) {
    cv::circle(mask_, centre_, static_cast<int>(kRadius), cv::Scalar(255), cv::FILLED, cv::LINE_8);
    cv::rectangle(mask_, cv::Point(280, 300), cv::Point(360, 479), cv::Scalar(255), cv::FILLED);
  }
  // A bar from the palm centre along `angle` (degrees from image up, clockwise) whose far
  // end lies `reach` palm radii from the centre; returns that end.
  cv::Point2f Bar(double angle, double reach) {
    const double a = angle * M_PI / 180;
    const cv::Point2f dir(static_cast<float>(std::sin(a)), static_cast<float>(-std::cos(a)));
    const cv::Point2f end = centre_ + dir * static_cast<float>(reach * kRadius - kWidth / 2);
    cv::line(mask_, centre_, end, cv::Scalar(255), static_cast<int>(kWidth), cv::LINE_8);
    cv::circle(mask_, end, static_cast<int>(kWidth / 2), cv::Scalar(255), cv::FILLED, cv::LINE_8);
    return centre_ + dir * static_cast<float>(reach * kRadius);
  }
  const cv::Mat& mask() const { return mask_; }

 private:
  const cv::Point2f centre_{320, 300};
  cv::Mat mask_;
};

// A palm of radius R with the arm down to the border, a finger standing 1.2 R beyond the
// palm circle (its tip 2.2 R from the centre) and a stub standing 0.7 R beyond it (tip
// 1.7 R), both 0.38 R wide (finger_width). With tips nearer than free_distance 2.5 R
// required to stay one finger wide for min_free_length 0.9 R below them, the stub (whose
// section meets the palm 0.7 R below its tip) is no fingertip and the finger is; with the
// test off (free_distance 0) both are.
TEST(Fingertips, AStubNearThePalmIsNoFingertipWhereAFreeFingerIs) {
  PalmOnForearm hand;
  const cv::Point2f finger = hand.Bar(-30, 2.2), stub = hand.Bar(40, 1.7);

  FingertipParams params;
  params.free_distance = 0;
  const std::vector<Hand> without = DetectOnMask(hand.mask(), params);
  ASSERT_EQ(without.size(), 1u);
  ASSERT_EQ(without[0].fingertips.size(), 2u) << DescribeTips(without[0]);
  EXPECT_LT(NearestTip(without[0], finger), 4.0) << DescribeTips(without[0]);
  EXPECT_LT(NearestTip(without[0], stub), 4.0) << DescribeTips(without[0]);

  params.free_distance = 2.5;
  params.min_free_length = 0.9;
  const std::vector<Hand> with = DetectOnMask(hand.mask(), params);
  ASSERT_EQ(with.size(), 1u);
  ASSERT_EQ(with[0].fingertips.size(), 1u) << DescribeTips(with[0]);
  EXPECT_LT(NearestTip(with[0], finger), 4.0) << DescribeTips(with[0]);
}

// A fist whose thumb is held out 50 degrees from the wrist direction (as a thumb up beside
// the rising forearm is seen): inside the marker hand's 75-degree cone, so no fingertip
// there, but outside the gesture's 45.
TEST(Fingertips, AThumbBesideTheForearmIsOnlyAGestureFingertip) {
  PalmOnForearm fist;
  const cv::Point2f thumb = fist.Bar(180 - 50, 2.2);  // the wrist at 180

  const std::vector<Hand> hands = DetectOnFrame(fist.mask(), 1);
  ASSERT_EQ(hands.size(), 1u);
  const Hand& hand = hands[0];
  EXPECT_GT(hand.wrist_direction.y, 0.95f);
  EXPECT_TRUE(hand.fingertips.empty()) << DescribeTips(hand);
  ASSERT_EQ(hand.gesture_fingertips.size(), 1u);
  const Fingertip& tip = hand.gesture_fingertips[0];
  EXPECT_LT(Distance(tip.position, thumb), 4.0) << tip.position;
  EXPECT_EQ(tip.finger, Finger::kThumb);
}

TEST(Fingertips, CurvatureIsOnePerContourPoint) {
  cv::Mat mask;
  DrawHandSilhouette(Spec(kReferenceScale, 0, HandSide::kRight), &mask);
  HandExtractor extractor{HandExtractorParams{}};
  std::vector<Hand> hands;
  extractor.Process(mask, &hands);
  ASSERT_EQ(hands.size(), 1u);
  FingertipDetector detector{FingertipParams{}};
  detector.Process(extractor.region(0), mask.size(), hands[0], &hands[0].fingertips);
  ASSERT_EQ(detector.curvature().size(), hands[0].contour.size());
  // At a fingertip the contour turns sharply: the angle there is below max_angle_deg.
  ASSERT_FALSE(hands[0].fingertips.empty());
  for (const Fingertip& tip : hands[0].fingertips) {
    ASSERT_LT(tip.contour_index, static_cast<int>(detector.curvature().size()));
    EXPECT_GT(detector.curvature()[tip.contour_index],
              std::cos(FingertipParams{}.max_angle_deg * M_PI / 180));
  }
}

}  // namespace
}  // namespace handar
