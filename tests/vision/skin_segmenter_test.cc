// Skin segmentation (eq. 1-2 of 004): chrominance by eq. 1 computed here by hand, the
// default box of SkinParams, luminance invariance, morphology radii, and the adaptive
// chrominance model following a slow colour drift.
#include "vision/skin_segmenter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <opencv2/imgproc.hpp>
#include <string>

#include "core/errors.h"

namespace handar {
namespace {

struct Chroma {
  double cb, cr;
};

// Eq. 1 with the +128 offset, in real numbers.
Chroma Eq1(const cv::Vec3b& bgr) {
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  return {128 - 0.16874 * r - 0.33126 * g + 0.5 * b, 128 + 0.5 * r - 0.41869 * g - 0.081313 * b};
}

// The segmenter works on 8-bit chrominance (one 256x256 table): eq. 1 rounded.
bool InDefaultBox(const Chroma& c) {
  const SkinParams p;
  const long cb = std::lround(c.cb), cr = std::lround(c.cr);
  return cb >= p.cb_min && cb <= p.cb_max && cr >= p.cr_min && cr <= p.cr_max;
}

SkinParams NoMorphology() {
  SkinParams params;
  params.open_radius = 0;
  params.close_radius = 0;
  return params;
}

// Fraction of skin pixels when a whole frame has one colour.
double SkinFraction(SkinSegmenter* segmenter, const cv::Vec3b& bgr, cv::Size size = {64, 48}) {
  const cv::Mat frame(size, CV_8UC3, cv::Scalar(bgr[0], bgr[1], bgr[2]));
  cv::Mat mask;
  segmenter->Process(frame, &mask);
  EXPECT_EQ(mask.type(), CV_8UC1);
  EXPECT_EQ(mask.size(), size);
  return cv::countNonZero(mask) / static_cast<double>(mask.total());
}

struct KnownColour {
  const char* name;
  cv::Vec3b bgr;
  double cb, cr;  // eq. 1 by hand
  bool skin;
};

// Cb and Cr worked out by hand from eq. 1; the default box is Cb 77..127, Cr 134..173.
const KnownColour kKnownColours[] = {
    // Cb = 128 - 0.16874*196 - 0.33126*140 + 0.5*105 = 101.051; Cr = 128 + 98 - 58.617 - 8.538
    {"light skin", {105, 140, 196}, 101.051, 158.846, true},
    {"dark skin", {60, 90, 140}, 104.563, 155.439, true},
    {"pale skin", {150, 170, 230}, 107.876, 159.626, true},
    {"beige", {120, 160, 180}, 104.625, 141.252, true},
    {"grey", {128, 128, 128}, 128.000, 128.000, false},    // Cb > 127, Cr < 134
    {"sky blue", {230, 160, 90}, 174.812, 87.308, false},  // Cb far above the box
    {"foliage", {40, 180, 60}, 78.249, 79.383, false},     // Cr far below
    {"red", {30, 30, 220}, 95.939, 223.000, false},        // Cr far above
    {"ruddy", {90, 120, 210}, 97.813, 175.439, false},     // Cr above 173
};

// Colours within a level of a box edge: the class depends on eq. 1 being rounded to
// the nearest level (the 8-bit chrominance the segmenter works on).
const KnownColour kEdgeColours[] = {
    {"Cr 133.81 -> 134", {140, 150, 160}, 121.313, 133.813, true},   // rounds onto cr_min
    {"Cr 173.81 -> 174", {100, 110, 200}, 107.813, 173.813, false},  // rounds past cr_max
};

void CheckKnownColours(const KnownColour* begin, const KnownColour* end) {
  SkinSegmenter segmenter{SkinParams{}};
  for (const KnownColour* c = begin; c != end; ++c) {
    SCOPED_TRACE(c->name);
    const Chroma chroma = Eq1(c->bgr);
    ASSERT_NEAR(chroma.cb, c->cb, 1e-3);
    ASSERT_NEAR(chroma.cr, c->cr, 1e-3);
    ASSERT_EQ(InDefaultBox(chroma), c->skin);
    EXPECT_EQ(SkinFraction(&segmenter, c->bgr), c->skin ? 1.0 : 0.0);
  }
}

TEST(SkinSegmenter, KnownColoursByEquation1) {
  CheckKnownColours(std::begin(kKnownColours), std::end(kKnownColours));
}

TEST(SkinSegmenter, EdgeColoursByRoundedEquation1) {
  CheckKnownColours(std::begin(kEdgeColours), std::end(kEdgeColours));
}

// Bright skin: Cr a few levels below the box counts only where the pixel is bright.
// (210, 222, 228): Cb 128 - 38.473 - 73.540 + 105 = 120.99, Cr 128 + 114 - 92.949 - 17.076
// = 131.98, Y 68.17 + 130.31 + 23.94 = 222.4; 100 levels darker, the same chrominance
// (every coefficient set sums to 0) at Y 122.4. (214, 222, 224): Cr 129.65, Y 221.4.
TEST(SkinSegmenter, BrightPixelsTakeTheLowerCrOnlyWhenOn) {
  const cv::Vec3b bright(210, 222, 228), dark(110, 122, 128), paler(214, 222, 224);
  ASSERT_NEAR(Eq1(bright).cr, 131.98, 0.01);
  ASSERT_NEAR(Eq1(dark).cr, 131.98, 0.01);
  ASSERT_NEAR(Eq1(paler).cr, 129.65, 0.01);
  SkinParams params = NoMorphology();
  params.bright_pale_fraction = 0;  // in every frame, not only in those with a pale hand
  params.bright_extension = 0;
  SkinSegmenter off{params};
  EXPECT_EQ(SkinFraction(&off, bright), 0.0);  // below cr_min 134
  params.bright_extension = 3;                 // Cr from 131 where Y >= 210
  SkinSegmenter on{params};
  EXPECT_EQ(SkinFraction(&on, bright), 1.0);
  EXPECT_EQ(SkinFraction(&on, dark), 0.0);   // too dark for the lower bound
  EXPECT_EQ(SkinFraction(&on, paler), 0.0);  // Cr 130 is below even the lowered bound
  params.bright_luma = 223;                  // Y 222.4 rounds to 222
  SkinSegmenter higher{params};
  EXPECT_EQ(SkinFraction(&higher, bright), 0.0);
  // Box colours are skin at every luminance, with or without it.
  EXPECT_EQ(SkinFraction(&on, cv::Vec3b(105, 140, 196)), 1.0);
}

// 40000 colours, one per pixel: half uniform, half near skin so that both sides of
// every box edge are well sampled.
cv::Mat RandomColours() {
  cv::Mat frame(200, 200, CV_8UC3);
  cv::RNG rng(7);
  rng.fill(frame.rowRange(0, 100), cv::RNG::UNIFORM, 0, 256);
  rng.fill(frame.rowRange(100, 200), cv::RNG::NORMAL, cv::Scalar(110, 140, 190),
           cv::Scalar(40, 40, 40));
  return frame;
}

// Levels from the real-valued chrominance to the nearest box edge (an edge lies half a
// level outside the inclusive integer bounds).
double EdgeDistance(const Chroma& c) {
  const SkinParams p;
  return std::min({std::abs(c.cb - (p.cb_min - 0.5)), std::abs(c.cb - (p.cb_max + 0.5)),
                   std::abs(c.cr - (p.cr_min - 0.5)), std::abs(c.cr - (p.cr_max + 0.5))});
}

// Segments RandomColours() without morphology and checks each pixel whose distance to
// a box edge is in [min_edge, max_edge) (never a rounding tie); returns how many.
int CheckRandomColours(double min_edge, double max_edge) {
  const cv::Mat frame = RandomColours();
  SkinSegmenter segmenter{NoMorphology()};
  cv::Mat mask;
  segmenter.Process(frame, &mask);
  int checked = 0, skin = 0, wrong = 0;
  for (int y = 0; y < frame.rows; ++y)
    for (int x = 0; x < frame.cols; ++x) {
      const Chroma c = Eq1(frame.at<cv::Vec3b>(y, x));
      const double edge = EdgeDistance(c);
      if (edge < std::max(min_edge, 0.01) || edge >= max_edge) continue;
      ++checked;
      const bool expected = InDefaultBox(c);
      skin += expected;
      if (mask.at<uint8_t>(y, x) == (expected ? 255 : 0)) continue;
      if (++wrong <= 5)
        ADD_FAILURE() << "pixel " << frame.at<cv::Vec3b>(y, x) << " (Cb " << c.cb << ", Cr " << c.cr
                      << ") should be " << (expected ? "skin" : "background");
    }
  EXPECT_EQ(wrong, 0) << "of " << checked;
  EXPECT_GT(skin, 100) << "the sample covers both classes";
  EXPECT_GT(checked - skin, 100);
  return checked;
}

TEST(SkinSegmenter, EveryPixelMatchesEquation1AndTheBox) {
  // Colours a level or more from an edge: their class does not depend on rounding.
  EXPECT_GT(CheckRandomColours(1.0, 1e9), 30000);
}

TEST(SkinSegmenter, PixelsNearTheBoxEdgesFollowRoundedEquation1) {
  EXPECT_GT(CheckRandomColours(0.0, 1.0), 500);
}

TEST(SkinSegmenter, ClassDoesNotDependOnTheColumn) {
  // Colours within a level of a box edge, each filling a frame whose width is not a
  // multiple of the vector width: vector blocks and the scalar tail must agree.
  const cv::Vec3b colours[] = {{65, 37, 123},  {0, 92, 88},     {18, 116, 111}, {59, 108, 111},
                               {56, 111, 193}, {140, 150, 160}, {100, 110, 200}};
  SkinSegmenter segmenter{NoMorphology()};
  for (const cv::Vec3b& c : colours)
    for (int width : {1, 15, 17, 37}) {
      const double fraction = SkinFraction(&segmenter, c, {width, 4});
      EXPECT_TRUE(fraction == 0.0 || fraction == 1.0)
          << c << ", width " << width << ": " << fraction << " skin";
    }
}

// Explicit radii, so the morphology tests do not move with the tuned defaults.
SkinParams Morphology(double open_radius, double close_radius) {
  SkinParams params;
  params.open_radius = open_radius;
  params.close_radius = close_radius;
  return params;
}

TEST(SkinSegmenter, MorphologyRemovesSpecksAndFillsHoles) {
  // 480 lines: opening radius 1.5 px, closing radius 3 px.
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(128, 128, 128));
  const cv::Scalar skin(105, 140, 196);
  frame(cv::Rect(100, 100, 2, 2)).setTo(skin);                       // a speck
  frame(cv::Rect(300, 100, 200, 200)).setTo(skin);                   // a region...
  frame(cv::Rect(380, 180, 4, 4)).setTo(cv::Scalar(128, 128, 128));  // ...with a small hole
  SkinSegmenter segmenter{Morphology(1.5, 3)};
  cv::Mat mask;
  segmenter.Process(frame, &mask);
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(90, 90, 20, 20))), 0) << "speck kept";
  EXPECT_EQ(cv::countNonZero(mask(cv::Rect(370, 170, 24, 24))), 24 * 24) << "hole kept";
  // The region keeps its shape (an opening may round its corners by a pixel or two).
  const cv::Rect inner(302, 102, 196, 196);
  EXPECT_EQ(cv::countNonZero(mask(inner)), inner.area());
  const int region = cv::countNonZero(mask(cv::Rect(300, 100, 200, 200)));
  EXPECT_GE(region, 200 * 200 - 4 * 6);
  EXPECT_EQ(cv::countNonZero(mask), region) << "skin outside the region";
}

// A frame with skin bars of the given widths (px) and two skin blocks separated by
// gaps of the given widths; returns which bars survive and which gaps stay open.
struct Features {
  std::vector<bool> bar_kept, gap_open;
};
Features SegmentFeatures(const SkinParams& params, int rows, const std::vector<int>& bars,
                         const std::vector<int>& gaps) {
  const cv::Scalar skin(105, 140, 196), grey(128, 128, 128);
  cv::Mat frame(rows, rows * 4 / 3, CV_8UC3, grey);
  const int h = rows / 4;
  int x = 10;
  std::vector<cv::Rect> bar_rects;
  for (int w : bars) {
    bar_rects.emplace_back(x, 10, w, h);
    frame(bar_rects.back()).setTo(skin);
    x += w + 20;
  }
  std::vector<cv::Rect> gap_rects;
  x = 10;
  for (int w : gaps) {
    frame(cv::Rect(x, rows / 2, 20, h)).setTo(skin);
    frame(cv::Rect(x + 20 + w, rows / 2, 20, h)).setTo(skin);
    gap_rects.emplace_back(x + 20, rows / 2 + h / 4, w, h / 2);
    x += 60 + w;
  }
  SkinSegmenter segmenter{params};
  cv::Mat mask;
  segmenter.Process(frame, &mask);
  Features out;
  for (const cv::Rect& r : bar_rects) out.bar_kept.push_back(cv::countNonZero(mask(r)) > 0);
  for (const cv::Rect& r : gap_rects) out.gap_open.push_back(cv::countNonZero(mask(r)) == 0);
  return out;
}

TEST(SkinSegmenter, MorphologyAtTheReferenceFrame) {
  // 480 lines: a closing of radius 3 px bridges gaps up to 6 px, not 8 px; an opening of
  // radius 1.5 px removes a 2 px bar and keeps a 6 px one.
  const Features f = SegmentFeatures(Morphology(1.5, 3), 480, {2, 6}, {4, 8});
  EXPECT_FALSE(f.bar_kept[0]);
  EXPECT_TRUE(f.bar_kept[1]);
  EXPECT_FALSE(f.gap_open[0]);
  EXPECT_TRUE(f.gap_open[1]);
}

TEST(SkinSegmenter, MorphologyRadiiScaleWithTheFrame) {
  // Radii are px at 480 lines, scaled to the frame. An opening of radius 1.5 px at 480
  // lines cannot remove a 4 px bar (a 3 px structuring element fits in it); at 240 lines
  // a closing of radius 3 * 0.5 = 1.5 px cannot bridge a 4 px gap, as at 480 lines a
  // closing of 3 px cannot bridge its 8 px twin.
  const Features reference = SegmentFeatures(Morphology(1.5, 3), 480, {4}, {8});
  EXPECT_TRUE(reference.bar_kept[0]) << "4 px bar removed by a 1.5 px opening at 480 lines";
  EXPECT_TRUE(reference.gap_open[0]);
  const Features half = SegmentFeatures(Morphology(1.5, 3), 240, {4}, {4});
  EXPECT_TRUE(half.bar_kept[0]);
  EXPECT_TRUE(half.gap_open[0]) << "4 px gap bridged at 240 lines (closing radius 1.5 px)";
  // The default closing (1 px at 480 lines) is half a pixel at 240 lines: no 1 px
  // dilation, which would bridge a 2 px gap.
  const Features defaults = SegmentFeatures(SkinParams{}, 240, {}, {2});
  EXPECT_TRUE(defaults.gap_open[0]) << "2 px gap bridged at 240 lines by the default closing";
}

TEST(SkinSegmenter, FrameScaleIsRelativeTo480Lines) {
  EXPECT_DOUBLE_EQ(FrameScale(480), 1.0);
  EXPECT_DOUBLE_EQ(FrameScale(240), 0.5);
  EXPECT_DOUBLE_EQ(FrameScale(720), 1.5);
}

TEST(SkinSegmenter, InconsistentBoxIsAnInputError) {
  SkinParams params;
  params.cb_min = 130;
  params.cb_max = 120;
  try {
    SkinSegmenter segmenter{params};
    FAIL() << "accepted cb_min > cb_max";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("skin.cb_min"), std::string::npos) << e.what();
  }
  params = SkinParams{};
  params.cr_max = 300;
  EXPECT_THROW(SkinSegmenter{params}, Error);
}

// --- Adaptive chrominance model --------------------------------------------------

// A grey frame with a skin patch (with a little per-pixel noise) in the middle.
const cv::Rect kPatch(50, 30, 60, 60);
cv::Mat PatchFrame(const cv::Vec3d& skin_bgr, uint64_t seed) {
  cv::Mat frame(120, 160, CV_8UC3, cv::Scalar(128, 128, 128));
  frame(kPatch).setTo(cv::Scalar(skin_bgr[0], skin_bgr[1], skin_bgr[2]));
  cv::Mat noise(frame.size(), CV_16SC3), wide;
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0, 1.5);
  frame.convertTo(wide, CV_16SC3);
  wide += noise;
  wide.convertTo(frame, CV_8UC3);
  return frame;
}

// The mean rounded chrominance of the patch pixels.
Chroma PatchChroma(const cv::Mat& frame) {
  double cb = 0, cr = 0;
  for (int y = kPatch.y; y < kPatch.br().y; ++y)
    for (int x = kPatch.x; x < kPatch.br().x; ++x) {
      const Chroma c = Eq1(frame.at<cv::Vec3b>(y, x));
      cb += std::lround(c.cb);
      cr += std::lround(c.cr);
    }
  return {cb / kPatch.area(), cr / kPatch.area()};
}

double PatchCoverage(const cv::Mat& mask) {
  return cv::countNonZero(mask(kPatch)) / static_cast<double>(kPatch.area());
}
int SkinOutsidePatch(const cv::Mat& mask) {
  return cv::countNonZero(mask) - cv::countNonZero(mask(kPatch));
}

SkinParams Adaptive() {
  SkinParams params;
  params.adaptive = true;
  return params;
}

TEST(SkinSegmenter, AdaptiveLearnsTheMeanOfAUniformPatch) {
  SkinSegmenter segmenter{Adaptive()};
  EXPECT_FALSE(segmenter.model_learned());
  const cv::Mat frame = PatchFrame({105, 140, 196}, 1);
  cv::Mat mask;
  segmenter.Process(frame, &mask);
  ASSERT_EQ(PatchCoverage(mask), 1.0);
  ASSERT_EQ(SkinOutsidePatch(mask), 0);
  // The core as an ROI of the frame, at its offset.
  const cv::Mat core = mask(kPatch).clone();
  segmenter.Adapt(frame, core, kPatch.tl());
  ASSERT_TRUE(segmenter.model_learned());
  const Chroma expected = PatchChroma(frame);
  EXPECT_NEAR(expected.cb, 101.05, 0.3);  // eq. 1 of the noiseless colour
  EXPECT_NEAR(expected.cr, 158.85, 0.3);
  EXPECT_NEAR(segmenter.model_mean()[0], expected.cb, 0.05);
  EXPECT_NEAR(segmenter.model_mean()[1], expected.cr, 0.05);
  // The learned model still finds the patch and nothing else.
  segmenter.Process(PatchFrame({105, 140, 196}, 2), &mask);
  EXPECT_GT(PatchCoverage(mask), 0.99);
  EXPECT_EQ(SkinOutsidePatch(mask), 0);
}

TEST(SkinSegmenter, AdaptiveFollowsAGradualDriftOutOfTheBox) {
  // From light skin to a ruddy tone whose Cr (181.7) is outside the static box
  // (cr_max 173) but inside the box grown by adaptive_margin (185).
  const cv::Vec3d start(105, 140, 196), target(110, 125, 230);
  const Chroma target_chroma = Eq1(cv::Vec3b(110, 125, 230));
  ASSERT_GT(target_chroma.cr, SkinParams{}.cr_max + 5);
  ASSERT_LT(target_chroma.cr, SkinParams{}.cr_max + SkinParams{}.adaptive_margin - 2);

  SkinSegmenter fixed{SkinParams{}};
  cv::Mat mask;
  fixed.Process(PatchFrame(target, 1), &mask);
  ASSERT_LT(PatchCoverage(mask), 0.01) << "the static box already accepts the target";

  SkinSegmenter segmenter{Adaptive()};
  const int steps = 300, hold = 60;
  for (int i = 0; i <= steps + hold; ++i) {
    const double a = std::min(1.0, static_cast<double>(i) / steps);
    const cv::Mat frame = PatchFrame(start + a * (target - start), 100 + i);
    segmenter.Process(frame, &mask);
    ASSERT_GT(PatchCoverage(mask), 0.9) << "lost the patch at step " << i;
    ASSERT_EQ(SkinOutsidePatch(mask), 0) << "background became skin at step " << i;
    segmenter.Adapt(frame, mask, {0, 0});
  }
  const cv::Mat final_frame = PatchFrame(target, 9999);
  EXPECT_NEAR(segmenter.model_mean()[0], PatchChroma(final_frame).cb, 1.0);
  EXPECT_NEAR(segmenter.model_mean()[1], PatchChroma(final_frame).cr, 1.0);
  segmenter.Process(final_frame, &mask);
  EXPECT_GT(PatchCoverage(mask), 0.97);
  EXPECT_EQ(SkinOutsidePatch(mask), 0);
  // The original colour is now far from the model: no longer skin.
  segmenter.Process(PatchFrame(start, 3), &mask);
  EXPECT_LT(PatchCoverage(mask), 0.05);
}

TEST(SkinSegmenter, AdaptiveStaysInsideTheGrownBox) {
  // Drifting on past cr_max + adaptive_margin (185) the model may follow, but the
  // colours it accepts are clipped to the grown box: Cr 196 is never skin.
  const cv::Vec3d start(105, 140, 196), beyond(100, 110, 250);
  ASSERT_GT(Eq1(cv::Vec3b(100, 110, 250)).cr, 195);
  SkinSegmenter segmenter{Adaptive()};
  cv::Mat mask;
  for (int i = 0; i <= 400; ++i) {
    const double a = std::min(1.0, i / 300.0);
    const cv::Mat frame = PatchFrame(start + a * (beyond - start), 500 + i);
    segmenter.Process(frame, &mask);
    segmenter.Adapt(frame, mask, {0, 0});
  }
  segmenter.Process(PatchFrame(beyond, 1), &mask);
  EXPECT_EQ(PatchCoverage(mask), 0.0);
}

TEST(SkinSegmenter, AdaptNeedsEnoughPixelsAndTheAdaptiveMode) {
  const cv::Mat frame = PatchFrame({105, 140, 196}, 1);
  cv::Mat core = cv::Mat::zeros(frame.size(), CV_8UC1);
  core(cv::Rect(60, 40, 10, 10)).setTo(255);  // 100 pixels < adaptive_min_pixels (200)
  SkinSegmenter few{Adaptive()};
  few.Adapt(frame, core, {0, 0});
  EXPECT_FALSE(few.model_learned());

  core(kPatch).setTo(255);
  SkinSegmenter off{SkinParams{}};
  off.Adapt(frame, core, {0, 0});
  EXPECT_FALSE(off.model_learned());
  SkinSegmenter on{Adaptive()};
  on.Adapt(frame, core, {0, 0});
  EXPECT_TRUE(on.model_learned());
}

// A colour of luminance about `y` whose rounded eq. 1 chrominance is exactly (cb, cr).
cv::Vec3b ColourWith(int y, int cb, int cr) {
  for (int db = -3; db <= 3; ++db)
    for (int dg = -3; dg <= 3; ++dg)
      for (int dr = -3; dr <= 3; ++dr) {
        const auto channel = [](double v) { return cv::saturate_cast<uint8_t>(v); };
        const cv::Vec3b bgr(channel(y + 1.772 * (cb - 128) + db),
                            channel(y - 0.344 * (cb - 128) - 0.714 * (cr - 128) + dg),
                            channel(y + 1.402 * (cr - 128) + dr));
        const Chroma c = Eq1(bgr);
        if (std::lround(c.cb) == cb && std::lround(c.cr) == cr) return bgr;
      }
  ADD_FAILURE() << "no colour with Cb " << cb << " Cr " << cr;
  return {};
}

// A palm of Cr `palm_cr` with a finger of the same colour whose lit side lies just below
// the box (Cr 132, within pale_extension 3 of cr_min 134, brighter than the palm); a patch
// of that colour that does not touch the hand and a spur of it that reaches 40 px away
// from the hand; touching it a strip too far below the box (Cr 129) and a shadow of Cr
// 132 darker than the palm; on a grey (Cr 128) background.
struct PaleScene {
  static inline const cv::Rect kPalm{200, 200, 100, 100}, kFinger{240, 100, 20, 100},
      kLitSide{260, 100, 8, 100}, kLoose{350, 120, 40, 40}, kSpur{300, 250, 40, 10},
      kTooLow{200, 300, 100, 20}, kShadow{170, 220, 30, 40};
  static constexpr int kNear = 12;  // px the hand may grow by
  cv::Mat frame;
  explicit PaleScene(int palm_cr) : frame(480, 640, CV_8UC3, cv::Scalar(128, 128, 128)) {
    const cv::Scalar lit(ColourWith(220, 110, 132));
    frame(kPalm).setTo(cv::Scalar(ColourWith(200, 110, palm_cr)));
    frame(kFinger).setTo(cv::Scalar(ColourWith(200, 110, palm_cr)));
    frame(kLitSide).setTo(lit);
    frame(kLoose).setTo(lit);
    frame(kSpur).setTo(lit);
    frame(kTooLow).setTo(cv::Scalar(ColourWith(220, 110, 129)));
    frame(kShadow).setTo(cv::Scalar(ColourWith(150, 110, 132)));
  }
  // The box's pixels (the hand) as the region, GrowPaleHand with a reach around everything.
  bool Grow(SkinSegmenter* segmenter, cv::Mat* mask) const {
    segmenter->Process(frame, mask);
    const cv::Mat region = mask->clone();
    return segmenter->GrowPaleHand(frame, region, {0, 0}, {250, 250}, {150, 50, 300, 320}, kNear,
                                   mask);
  }
};

// The pale-hand growth on (off by default, docs/hand-features.md, "Pale and bright skin"): 3 levels below cr_min.
SkinParams PaleGrowth() {
  SkinParams params;
  params.pale_extension = 3;
  return params;
}

TEST(SkinSegmenter, APaleHandGrowsIntoTheLevelsBelowTheBoxWhereConnectedAndNear) {
  SkinSegmenter segmenter{PaleGrowth()};
  const PaleScene scene(135);  // the palm within pale_band 2 of cr_min: pale
  cv::Mat mask;
  segmenter.Process(scene.frame, &mask);
  const int hand = PaleScene::kPalm.area() + PaleScene::kFinger.area();
  ASSERT_EQ(cv::countNonZero(mask), hand) << "the box holds the palm and finger only";
  ASSERT_TRUE(scene.Grow(&segmenter, &mask));
  EXPECT_EQ(cv::countNonZero(mask(PaleScene::kLitSide)), PaleScene::kLitSide.area());
  EXPECT_EQ(cv::countNonZero(mask(PaleScene::kLoose)), 0) << "not connected to the hand";
  EXPECT_EQ(cv::countNonZero(mask(PaleScene::kSpur)), PaleScene::kNear * PaleScene::kSpur.height)
      << "only the spur's first kNear columns are near the hand";
  EXPECT_EQ(cv::countNonZero(mask(PaleScene::kTooLow)), 0) << "below cr_min - pale_extension";
  EXPECT_EQ(cv::countNonZero(mask(PaleScene::kShadow)), 0) << "below the box and darker";
  EXPECT_EQ(cv::countNonZero(mask),
            hand + PaleScene::kLitSide.area() + PaleScene::kNear * PaleScene::kSpur.height);
}

TEST(SkinSegmenter, APaleHandGrowsOnlyWithinItsReach) {
  SkinSegmenter segmenter{PaleGrowth()};
  const PaleScene scene(135);
  cv::Mat mask;
  segmenter.Process(scene.frame, &mask);
  const cv::Mat region = mask.clone();
  // The reach starts 60 rows below the finger's top: its lit side's upper 60 rows stay out.
  ASSERT_TRUE(segmenter.GrowPaleHand(scene.frame, region, {0, 0}, {250, 250}, {150, 160, 300, 200},
                                     PaleScene::kNear, &mask));
  EXPECT_EQ(cv::countNonZero(mask(PaleScene::kLitSide)), 40 * PaleScene::kLitSide.width);
}

TEST(SkinSegmenter, AHandWellInsideTheBoxOrTheExtensionOffDoesNotGrow) {
  cv::Mat mask;
  SkinSegmenter segmenter{PaleGrowth()};
  EXPECT_FALSE(PaleScene(140).Grow(&segmenter, &mask)) << "Cr 140 is not at the box's edge";
  EXPECT_EQ(cv::countNonZero(mask), PaleScene::kPalm.area() + PaleScene::kFinger.area());
  SkinSegmenter no_growth{SkinParams{}};  // off by default
  EXPECT_FALSE(PaleScene(135).Grow(&no_growth, &mask));
  EXPECT_EQ(cv::countNonZero(mask), PaleScene::kPalm.area() + PaleScene::kFinger.area());
}

// The bright bound as it is by default (3 levels where Y >= 210, once the largest hand has
// 0.1 of its pixels bright in the box's lowest 2 Cr levels): Process() leaves it out,
// ProcessBright() applies it to the whole frame, and BrightEdgeShare() tells the frames
// that want it.
TEST(SkinSegmenter, TheBrightBoundWaitsForAPaleHand) {
  SkinSegmenter segmenter{SkinParams{}};
  ASSERT_TRUE(segmenter.bright_gated());
  const int hand = PaleScene::kPalm.area() + PaleScene::kFinger.area();
  for (int palm_cr : {135, 140}) {
    SCOPED_TRACE(palm_cr);
    const PaleScene scene(palm_cr);
    cv::Mat mask;
    segmenter.Process(scene.frame, &mask);
    ASSERT_EQ(cv::countNonZero(mask), hand) << "the box alone: the palm and finger";
    // The hand with its lit side (Cr 132, Y 220) and the shadow (Cr 132, Y 150): only the
    // lit side's 800 of 14000 pixels are bright at the box's edge, whether the palm (Y 200)
    // has Cr 135 (in the band) or 140.
    cv::Mat region = mask.clone();
    region(PaleScene::kLitSide).setTo(255);
    region(PaleScene::kShadow).setTo(255);
    const double share = segmenter.BrightEdgeShare(scene.frame, region, {0, 0});
    EXPECT_NEAR(share, 800.0 / 14000, 1e-12);
    // A region whose margin reaches 100 px beyond the frame's left edge, all set there:
    // only the pixels inside the frame count.
    cv::Mat wider(480, 740, CV_8UC1, cv::Scalar(255));
    region.copyTo(wider.colRange(100, 740));
    EXPECT_EQ(segmenter.BrightEdgeShare(scene.frame, wider, {-100, 0}), share);
    // Of the lit side alone, all.
    EXPECT_EQ(segmenter.BrightEdgeShare(scene.frame, region(PaleScene::kLitSide),
                                        PaleScene::kLitSide.tl()),
              1.0);
    segmenter.ProcessBright(scene.frame, &mask);
    // Bright (Y 220) at Cr 132 anywhere in the frame; not the darker shadow, nor Cr 129.
    EXPECT_EQ(cv::countNonZero(mask(PaleScene::kLitSide)), PaleScene::kLitSide.area());
    EXPECT_EQ(cv::countNonZero(mask(PaleScene::kLoose)), PaleScene::kLoose.area());
    EXPECT_EQ(cv::countNonZero(mask(PaleScene::kSpur)), PaleScene::kSpur.area());
    EXPECT_EQ(cv::countNonZero(mask(PaleScene::kShadow)), 0);
    EXPECT_EQ(cv::countNonZero(mask(PaleScene::kTooLow)), 0);
  }
  SkinParams always;
  always.bright_pale_fraction = 0;
  EXPECT_FALSE(SkinSegmenter{always}.bright_gated()) << "on in every frame";
  SkinParams off;
  off.bright_extension = 0;
  EXPECT_FALSE(SkinSegmenter{off}.bright_gated()) << "off";
}

}  // namespace
}  // namespace handar
