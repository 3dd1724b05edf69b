// Gesture templates, the store and the Pearson classifier, against hand-computed
// values and the real sign-digit photos.
#include <gtest/gtest.h>

#include <map>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "app/config.h"
#include "bench/gesture_eval.h"
#include "core/errors.h"
#include "core/paths.h"
#include "gesture/gesture_classifier.h"
#include "gesture/gesture_hand.h"
#include "gesture/hand_template.h"
#include "gesture/template_store.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

cv::Mat Image(std::initializer_list<float> values) {
  return cv::Mat(std::vector<float>(values), true).reshape(1, 2);
}

TEST(Pearson, HandComputedCorrelations) {
  cv::Mat a, b;
  ASSERT_TRUE(PearsonForm(Image({1, 2, 3, 4}), &a));
  ASSERT_TRUE(PearsonForm(Image({2, 4, 6, 8}), &b));
  EXPECT_NEAR(a.dot(b), 1.0, 1e-6);
  ASSERT_TRUE(PearsonForm(Image({4, 3, 2, 1}), &b));
  EXPECT_NEAR(a.dot(b), -1.0, 1e-6);
  // Deviations (-1.5, -0.5, 0.5, 1.5) and (0.5, -0.5, -0.5, 0.5): products sum to 0.
  ASSERT_TRUE(PearsonForm(Image({1, 0, 0, 1}), &b));
  EXPECT_NEAR(a.dot(b), 0.0, 1e-6);
  // (1, 2, 3, 4) against (1, 3, 2, 4): sum of products 4, both norms sqrt(5).
  ASSERT_TRUE(PearsonForm(Image({1, 3, 2, 4}), &b));
  EXPECT_NEAR(a.dot(b), 0.8, 1e-6);
  EXPECT_FALSE(PearsonForm(Image({5, 5, 5, 5}), &b));
}

TEST(SeparableBlur, MatchesOpenCvsGaussianBlur) {
  cv::Mat image(80, 80, CV_32F), expected, rows;
  cv::randu(image, 0, 1);
  image(cv::Rect(0, 30, 25, 20)).setTo(1);  // an edge at the border
  for (double sigma : {0.5, 1.0, 2.5}) {
    cv::GaussianBlur(image, expected, cv::Size(), sigma);
    cv::Mat blurred = image.clone();
    const int taps = cvRound(sigma * 4 * 2 + 1) | 1;
    SeparableBlur(cv::getGaussianKernel(taps, sigma, CV_32F), &blurred, &rows);
    EXPECT_LT(cv::norm(blurred, expected, cv::NORM_INF), 1e-5) << "sigma " << sigma;
  }
}

// The outline of a blob of discs and strokes (as a hand is), turned, scaled and moved into
// an 80x80 image with 4 fractional bits, as the normaliser draws a hand's outline; some
// reach past the image's edges.
std::vector<cv::Point> RandomOutline(cv::RNG* rng) {
  cv::Mat blob = cv::Mat::zeros(200, 200, CV_8UC1);
  for (int i = 0; i < 6; ++i)
    cv::circle(blob, {rng->uniform(60, 140), rng->uniform(60, 140)}, rng->uniform(5, 40), 255,
               cv::FILLED);
  for (int i = 0; i < 4; ++i)
    cv::line(blob, {100, 100}, {rng->uniform(0, 200), rng->uniform(0, 200)}, 255,
             rng->uniform(2, 12));
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(blob, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_NONE);
  const double scale = rng->uniform(0.3, 1.2), angle = rng->uniform(0.0, 2 * CV_PI);
  const cv::Point2d at(rng->uniform(20.0, 60.0), rng->uniform(20.0, 60.0));
  const double c = scale * std::cos(angle), s = scale * std::sin(angle);
  std::vector<cv::Point> outline;
  for (const cv::Point& p : contours[0]) {
    const double x = p.x - 100, y = p.y - 100;
    outline.emplace_back(cvRound(16 * (at.x + c * x - s * y)),
                         cvRound(16 * (at.y + s * x + c * y)));
  }
  return outline;
}

TEST(FillPolygon, CoversWhatFillPolyCoversUpToBoundaryPixels) {
  cv::RNG rng(5);
  std::vector<cv::Point2d> crossings;
  int64_t filled = 0, differing = 0, deep = 0;
  for (int i = 0; i < 500; ++i) {
    const std::vector<cv::Point> outline = RandomOutline(&rng);
    cv::Mat ours = cv::Mat::zeros(80, 80, CV_8UC1), expected = ours.clone();
    FillPolygon(outline, 4, &ours, &crossings);
    const cv::Point* points = outline.data();
    const int count = static_cast<int>(outline.size());
    cv::fillPoly(expected, &points, &count, 1, 255, cv::LINE_8, 4);
    // The pixels on which the two differ lie on the boundary of OpenCV's fill (all but
    // single pixels at the tips of thin spikes, which the two round differently).
    cv::Mat inner, outer;
    cv::erode(expected, inner, cv::Mat(), cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
    cv::dilate(expected, outer, cv::Mat());
    const cv::Mat diff = ours != expected;
    deep += cv::countNonZero(diff & (inner | ~outer));
    filled += cv::countNonZero(expected);
    differing += cv::countNonZero(diff);
  }
  std::printf("  %lld of %lld filled pixels differ, %lld off the boundary\n",
              static_cast<long long>(differing), static_cast<long long>(filled),
              static_cast<long long>(deep));
  EXPECT_LT(differing, filled / 500);  // 0.2 %
  EXPECT_LT(deep, filled / 100000);
  // Edge cases: a point, a horizontal line, a polygon wholly outside the image.
  cv::Mat mask = cv::Mat::zeros(10, 10, CV_8UC1);
  FillPolygon({{16 * 4, 16 * 5}}, 4, &mask, &crossings);
  EXPECT_EQ(mask.at<uint8_t>(5, 4), 255);
  EXPECT_EQ(cv::countNonZero(mask), 1);
  mask.setTo(0);
  FillPolygon({{16, 48}, {16 * 8, 48}}, 4, &mask, &crossings);
  EXPECT_EQ(cv::countNonZero(mask.row(3)), 8);
  EXPECT_EQ(cv::countNonZero(mask), 8);
  mask.setTo(0);
  FillPolygon({{-500, -500}, {-100, -500}, {-100, -100}}, 4, &mask, &crossings);
  EXPECT_EQ(cv::countNonZero(mask), 0);
}

TEST(ConvexHullArea, MatchesOpenCvsHull) {
  cv::RNG rng(6);
  std::vector<cv::Point> sorted, hull, expected;
  for (int i = 0; i < 500; ++i) {
    std::vector<cv::Point> points(rng.uniform(1, 200));
    for (cv::Point& p : points) p = {rng.uniform(-50, 50), rng.uniform(-30, 30)};
    if (i % 5 == 0) points.insert(points.end(), points.begin(), points.end());  // repeats
    const double area = ConvexHullArea(points, &sorted, &hull);
    if (points.size() < 3) {
      EXPECT_EQ(area, 0);
      continue;
    }
    cv::convexHull(points, expected);
    EXPECT_DOUBLE_EQ(area, cv::contourArea(expected)) << i;
  }
  // Collinear points have no area; an L's hull (as in the Solidity test) is hand-computed.
  EXPECT_EQ(ConvexHullArea({{0, 0}, {5, 5}, {10, 10}}, &sorted, &hull), 0);
  EXPECT_EQ(
      ConvexHullArea({{0, 0}, {0, 40}, {40, 40}, {40, 20}, {20, 20}, {20, 0}}, &sorted, &hull),
      1400);
}

class Store : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("handar_store_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Store, AddingANameTwiceKeepsBothAndRoundTrips) {
  HandTemplateParams params;
  params.size = 16;
  TemplateStore store = TemplateStore::Empty(dir_.string(), params);
  cv::Mat open(16, 16, CV_32F, cv::Scalar(0)), fist(16, 16, CV_32F, cv::Scalar(0));
  open(cv::Rect(2, 2, 8, 12)).setTo(1);
  fist(cv::Rect(4, 6, 8, 6)).setTo(1);
  EXPECT_EQ(store.Add("zoom_in", open, 6), "zoom_in_1.png");
  EXPECT_EQ(store.Add("zoom_in", open, 3), "zoom_in_2.png");
  EXPECT_EQ(store.Add("zoom_out", fist, 6), "zoom_out_1.png");
  const TemplateStore loaded = TemplateStore::Load(dir_.string());
  ASSERT_EQ(loaded.templates().size(), 3u);
  EXPECT_EQ(loaded.templates()[1].frames, 3);
  EXPECT_EQ(loaded.params().size, 16);

  GestureClassifier classifier(GestureClassifierParams{}, loaded);
  GestureScores scores;
  classifier.Classify(fist, -1, &scores);
  ASSERT_TRUE(scores.label.has_value());
  EXPECT_EQ(*scores.label, "zoom_out");
  EXPECT_NEAR(scores.score, 1.0, 1e-4);
  ASSERT_EQ(scores.by_command.size(), 2u);  // one score per command, not per template
  cv::Mat noise(16, 16, CV_32F);
  cv::randu(noise, 0, 1);
  classifier.Classify(noise, -1, &scores);
  EXPECT_FALSE(scores.label.has_value()) << "r = " << scores.score;
}

TEST_F(Store, FingerCountsRoundTripAndAreChecked) {
  HandTemplateParams params;
  params.size = 16;
  TemplateStore store = TemplateStore::Empty(dir_.string(), params);
  cv::Mat image(16, 16, CV_32F, cv::Scalar(0));
  image(cv::Rect(2, 2, 8, 12)).setTo(1);
  store.Add("rotate_y", image, 6, 2);
  store.Add("zoom_out", image, 6);
  store.Add(GestureTemplate{kNoGestureName, {}, 6, image, 1, 1, 0.6184});
  const TemplateStore loaded = TemplateStore::Load(dir_.string());
  EXPECT_EQ(loaded.templates()[0].solidity, -1);
  EXPECT_DOUBLE_EQ(loaded.templates()[2].solidity, 0.618);  // kept to three decimals
  EXPECT_EQ(loaded.templates()[0].fingers, 2);
  EXPECT_EQ(loaded.templates()[0].thumb, -1);
  EXPECT_EQ(loaded.templates()[1].fingers, -1);
  EXPECT_EQ(loaded.templates()[2].file, "none_1.png");
  EXPECT_EQ(loaded.templates()[2].thumb, 1);
  std::ofstream(dir_ / "index.json")
      << "{\"templates\": [{\"name\": \"a\", \"file\": \"rotate_y_1.png\", \"frames\": 1, "
         "\"fingers\": 99}]}";
  EXPECT_THROW(TemplateStore::Load(dir_.string()), Error);
  std::ofstream(dir_ / "index.json")
      << "{\"templates\": [{\"name\": \"a\", \"file\": \"rotate_y_1.png\", \"frames\": 1, "
         "\"thumb\": 3}]}";
  EXPECT_THROW(TemplateStore::Load(dir_.string()), Error);
  std::ofstream(dir_ / "index.json")
      << "{\"templates\": [{\"name\": \"a\", \"file\": \"rotate_y_1.png\", \"frames\": 1, "
         "\"solidity\": 1.5}]}";
  try {
    TemplateStore::Load(dir_.string());
    FAIL() << "accepted a solidity above 1";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("index.json"), std::string::npos) << e.what();
  }
}

TEST(FingerTerm, ScoresAreCorrelationLessThePenaltyPerFinger) {
  // Templates (1, 2, 3, 4) and (1, 3, 2, 4); the frame is (1, 2, 3, 4): r = 1 and 0.8.
  const std::vector<GestureTemplate> templates = {
      {"two", "two.png", 1, Image({1, 2, 3, 4}), 2},
      {"three", "three.png", 1, Image({1, 3, 2, 4}), 3}};
  GestureClassifierParams params;
  params.finger_penalty = 0.25;
  GestureClassifier classifier(params, templates);
  GestureScores scores;
  classifier.Classify(Image({1, 2, 3, 4}), -1, &scores);  // count unknown: r alone
  EXPECT_EQ(*scores.label, "two");
  EXPECT_NEAR(scores.by_command[1].second, 0.8, 1e-5);
  classifier.Classify(Image({1, 2, 3, 4}), 2, &scores);  // 1 - 0 against 0.8 - 0.25
  EXPECT_EQ(*scores.label, "two");
  EXPECT_NEAR(scores.by_command[1].second, 0.55, 1e-5);
  classifier.Classify(Image({1, 2, 3, 4}), 3, &scores);  // 1 - 0.25 against 0.8 - 0
  EXPECT_EQ(*scores.label, "three");
  EXPECT_NEAR(scores.score, 0.8, 1e-5);
  EXPECT_NEAR(scores.by_command[0].second, 0.75, 1e-5);
}

TEST(FingerTerm, TheThumbTermAndRejectionTemplates) {
  // Frame (1, 2, 3, 4): r = 1 with "two", 0.8 with "three" and with the "none" template.
  const std::vector<GestureTemplate> templates = {
      {"two", "two.png", 1, Image({1, 2, 3, 4}), 2, 1},
      {"three", "three.png", 1, Image({1, 3, 2, 4}), 2, 0},
      {kNoGestureName, "none.png", 1, Image({1, 3, 2, 4}), 2, 0}};
  GestureClassifierParams params;
  params.thumb_penalty = 0.3;
  params.reject_margin = 0;
  GestureClassifier classifier(params, templates);
  GestureScores scores;
  classifier.Classify(Image({1, 2, 3, 4}), 2, &scores, 1);  // thumb out, as "two"
  EXPECT_EQ(*scores.label, "two");
  ASSERT_EQ(scores.by_command.size(), 2u);  // "none" is no command
  EXPECT_NEAR(scores.none_score, 0.5, 1e-5);
  // No thumb: 1 - 0.3 against 0.8, which ties with "none" (reject_margin 0 lets it pass).
  params.reject_margin = 0;
  GestureClassifier lenient(params, templates);
  lenient.Classify(Image({1, 2, 3, 4}), 2, &scores, 0);
  EXPECT_EQ(*scores.label, "three");
  EXPECT_NEAR(scores.score, 0.8, 1e-5);
  params.reject_margin = 0.01;
  GestureClassifier strict(params, templates);
  strict.Classify(Image({1, 2, 3, 4}), 2, &scores, 0);
  EXPECT_FALSE(scores.label.has_value());
  EXPECT_NEAR(scores.none_score, 0.8, 1e-5);
  strict.Classify(Image({1, 2, 3, 4}), 2, &scores, 1);
  EXPECT_EQ(*scores.label, "two");
  GestureInput no_hand;  // no usable hand: no label, every score -1
  strict.Classify(no_hand, &scores);
  EXPECT_FALSE(scores.label.has_value());
  EXPECT_EQ(scores.score, -1);
  EXPECT_THROW(GestureClassifier(params, {templates[2]}), Error);  // only "none"
}

TEST(SolidityTerm, ScoresLoseThePenaltyTimesTheSolidityDifference) {
  // Frame (1, 2, 3, 4): r = 1 with "o", 0.8 with "none"; solidities 0.8 and 0.6.
  std::vector<GestureTemplate> templates = {{"o", "o.png", 1, Image({1, 2, 3, 4})},
                                            {kNoGestureName, "none.png", 1, Image({1, 3, 2, 4})}};
  templates[0].solidity = 0.8;
  templates[1].solidity = 0.6;
  GestureClassifierParams params;
  params.solidity_penalty = 2;
  GestureClassifier classifier(params, templates);
  GestureScores scores;
  classifier.Classify(Image({1, 2, 3, 4}), -1, &scores, -1, 0.8);  // 1 - 0 against 0.8 - 0.4
  EXPECT_EQ(*scores.label, "o");
  EXPECT_NEAR(scores.none_score, 0.4, 1e-5);
  classifier.Classify(Image({1, 2, 3, 4}), -1, &scores, -1, 0.65);  // 1 - 0.3 against 0.8 - 0.1
  EXPECT_FALSE(scores.label.has_value());
  EXPECT_NEAR(scores.score, 0.7, 1e-5);
  EXPECT_NEAR(scores.none_score, 0.7, 1e-5);
  classifier.Classify(Image({1, 2, 3, 4}), -1, &scores);  // solidity unknown: r alone
  EXPECT_NEAR(scores.score, 1.0, 1e-5);
}

TEST(Solidity, AreaOverConvexHullOfTheOutline) {
  HandNormalizer normalizer{HandTemplateParams{}};
  Hand hand;
  // An L of three 20 px squares: area 1200; its hull adds half of the fourth square.
  hand.contour = {{0, 0}, {0, 40}, {40, 40}, {40, 20}, {20, 20}, {20, 0}};
  EXPECT_NEAR(normalizer.Solidity(hand), 1200.0 / 1400.0, 1e-9);
  hand.contour = {{0, 0}, {0, 40}, {40, 40}, {40, 0}};
  EXPECT_NEAR(normalizer.Solidity(hand), 1.0, 1e-9);
  hand.contour.resize(2);
  EXPECT_EQ(normalizer.Solidity(hand), -1);
}

TEST(PoorSegmentation, AHandReachingAcrossTheFrameIsUsable) {
  const cv::Size frame(640, 480);
  EXPECT_EQ(PoorSegmentation(nullptr, frame), "no hand found");
  // An open hand seen from close by: arm in one corner, fingers over the other three
  // borders, a third of the frame skin (seed 20000 of the synthetic zoom_in).
  Hand hand;
  hand.bbox = cv::Rect(0, 0, 640, 480);
  hand.area = 100000;
  hand.palm_radius = 100;
  EXPECT_EQ(PoorSegmentation(&hand, frame), std::nullopt);
  hand.area = 0.61 * frame.area();
  EXPECT_EQ(PoorSegmentation(&hand, frame), "skin covers most of the frame");
  hand.area = 2000;
  hand.palm_radius = 0.029 * 480;
  EXPECT_EQ(PoorSegmentation(&hand, frame), "the hand is too small");
}

TEST(TemplateAverager, MeanImageMedianCountAndMostFramesThumb) {
  TemplateAverager averager;
  const int counts[] = {2, 3, 3};
  const int thumbs[] = {1, 0, 1};
  for (int k = 0; k < 3; ++k) {
    GestureInput input;
    input.normalized = cv::Mat(2, 2, CV_32F, cv::Scalar(k));
    input.fingers = counts[k];
    input.thumb = thumbs[k];
    input.solidity = 0.6 + 0.1 * k;
    averager.Add(input);
  }
  averager.Add(GestureInput{});  // no usable hand: not counted
  const GestureTemplate t = averager.Make("rotate_z");
  EXPECT_EQ(t.frames, 3);
  EXPECT_EQ(t.fingers, 3);
  EXPECT_EQ(t.thumb, 1);
  EXPECT_NEAR(t.solidity, 0.7, 1e-9);              // (0.6 + 0.7 + 0.8) / 3
  EXPECT_FLOAT_EQ(t.image.at<float>(1, 1), 1.0f);  // (0 + 1 + 2) / 3
  EXPECT_THROW(TemplateAverager().Make("x"), Error);
}

TEST(DefaultGestures, PaperProtocolAndLeaveOneOutOnTheDevPhotos) {
  const Config config;
  const auto samples = LoadGestureSamples(std::string(HANDAR_TEST_DATA) + "/sign-digits",
                                          config.features, config.hand_template);
  ASSERT_EQ(samples.size(), 156u);
  // The floors: 90 % by the paper's protocol, 95 % leave-one-out (measured: 121/126
  // and 151/156 with the defaults).
  const Confusion paper = PaperProtocol(samples, 6, config.classifier);
  EXPECT_EQ(paper.total(), 126);
  EXPECT_GE(paper.rate(), 0.90) << paper.Table();
  const Confusion loo = LeaveOneOut(samples, 6, config.classifier);
  EXPECT_EQ(loo.total(), 156);
  EXPECT_GE(loo.rate(), 0.95) << loo.Table();
}

TEST(DefaultGestures, TheShippedStoreKnowsEveryCommand) {
  const TemplateStore store = TemplateStore::Load(DataPath("templates"));
  const Config config;
  // By make-default-templates.sh: per command five of the photos and 30 of synthetic runs;
  // "none": 25 of the photos of digits 4, 6-9 (no command) and 80 of synthetic shapes.
  ASSERT_EQ(store.templates().size(), 280u);
  std::map<std::string, int> per_name;
  for (const GestureTemplate& t : store.templates()) ++per_name[t.name];
  for (const DefaultGesture& g : DefaultGestures()) EXPECT_EQ(per_name[g.command], 35) << g.command;
  EXPECT_EQ(per_name["none"], 105);
  GestureClassifier classifier(config.classifier, store);
  const auto samples = LoadGestureSamples(std::string(HANDAR_TEST_DATA) + "/sign-digits",
                                          config.features, store.params());
  int correct = 0;
  GestureScores scores;
  for (const GestureSample& s : samples) {
    if (s.input.normalized.empty()) continue;
    classifier.Classify(s.input, &scores);
    correct += scores.label && *scores.label == DefaultGestures()[s.command].command;
  }
  // These photos made part of the store (measured 149/156; 150 with their templates
  // alone), so this checks the store, not the method.
  EXPECT_GE(correct, 149);
}

TEST_F(Store, MalformedIndexNamesTheFile) {
  fs::create_directories(dir_);
  std::ofstream(dir_ / "index.json") << "{\"templates\": [{\"name\": \"zoom_in\"}]}";
  try {
    TemplateStore::Load(dir_.string());
    FAIL() << "accepted an entry without a file";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find("index.json"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ / "index.json")
      << "{\"templates\": [{\"name\": \"a\", \"file\": \"a.png\", \"frames\": 1}]}";
  EXPECT_THROW(TemplateStore::Load(dir_.string()), Error);  // the PNG is missing
  std::ofstream(dir_ / "index.json") << "not json";
  EXPECT_THROW(TemplateStore::Load(dir_.string()), Error);
}

TEST(Debouncer, CommandsStartAfterKStableFramesAndEndCleanly) {
  GestureDebouncer debounce(3, 3);
  const std::optional<std::string> none, open = "zoom_in", fist = "zoom_out";
  EXPECT_FALSE(debounce.Process(open).started);
  EXPECT_FALSE(debounce.Process(open).started);
  const auto third = debounce.Process(open);
  ASSERT_TRUE(third.started.has_value());
  EXPECT_EQ(*third.started, "zoom_in");
  EXPECT_FALSE(debounce.Process(fist).ended);  // one odd frame does not end it
  EXPECT_FALSE(debounce.Process(open).ended);
  debounce.Process(none);
  debounce.Process(none);
  const auto gone = debounce.Process(none);
  ASSERT_TRUE(gone.ended.has_value());
  EXPECT_EQ(*gone.ended, "zoom_in");
  EXPECT_FALSE(gone.started.has_value());
  EXPECT_FALSE(debounce.active().has_value());
}

TEST(Debouncer, NoLabelEndsTheCommandAfterTheReleaseFrames) {
  GestureDebouncer debounce(3, 1);
  const std::optional<std::string> none, open = "zoom_in", fist = "zoom_out";
  for (int i = 0; i < 3; ++i) debounce.Process(open);
  ASSERT_EQ(debounce.active(), open);
  // Another command still needs its three frames to take over ...
  EXPECT_FALSE(debounce.Process(fist).started);
  EXPECT_FALSE(debounce.Process(fist).started);
  const auto swap = debounce.Process(fist);
  EXPECT_EQ(swap.ended, open);
  EXPECT_EQ(swap.started, fist);
  // ... but one frame without a label ends it.
  const auto gone = debounce.Process(none);
  EXPECT_EQ(gone.ended, fist);
  EXPECT_FALSE(gone.started.has_value());
  EXPECT_FALSE(debounce.active().has_value());
}

TEST(Debouncer, ASmoothedLabelStartsACommandOnlyOnFramesThatConfirmIt) {
  GestureDebouncer debounce(3, 1);
  const std::optional<std::string> none, open = "zoom_in", fist = "zoom_out";
  // The smoothed label holds zoom_in while the frames themselves show something else.
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(debounce.Process(open, fist).started);
  EXPECT_FALSE(debounce.Process(open, none).started);
  EXPECT_FALSE(debounce.Process(open, open).started);
  EXPECT_FALSE(debounce.Process(open, open).started);
  EXPECT_FALSE(debounce.Process(open, fist).started);  // three in a row are needed
  EXPECT_FALSE(debounce.Process(open, open).started);
  EXPECT_FALSE(debounce.Process(open, open).started);
  EXPECT_EQ(debounce.Process(open, open).started, open);
  // Once it runs, frames of its own smoothed label keep it, confirmed or not ...
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(debounce.Process(open, fist).ended);
  EXPECT_EQ(debounce.active(), open);
  // ... and another smoothed label that the frame does not confirm is no label: it ends.
  const auto gone = debounce.Process(fist, open);
  EXPECT_EQ(gone.ended, open);
  EXPECT_FALSE(gone.started.has_value());
  EXPECT_FALSE(debounce.active().has_value());
}

// One frame's scores as the classifier gives them: zoom_in, zoom_out, then "none".
GestureScores FrameScores(double zoom_in, double zoom_out, double none) {
  GestureScores scores;
  scores.by_command = {{"zoom_in", zoom_in}, {"zoom_out", zoom_out}};
  scores.none_score = none;
  scores.hand = true;
  return scores;
}

TEST(Smoother, AveragesScoresOverAHandsFramesAndStartsAfreshWithoutIt) {
  GestureClassifierParams params;
  params.smoothing = 0.75;
  params.min_score = 0.5;
  GestureSmoother smoother(params);
  GestureScores s = FrameScores(0.9, 0.2, 0.1);
  smoother.Process(&s);  // the first frame is its own average
  EXPECT_DOUBLE_EQ(s.by_command[0].second, 0.9);
  EXPECT_EQ(s.label, "zoom_in");
  s = FrameScores(0.3, 0.8, 0.1);  // one frame that looks like zoom_out
  smoother.Process(&s);
  EXPECT_DOUBLE_EQ(s.by_command[0].second, 0.75 * 0.9 + 0.25 * 0.3);  // 0.75
  EXPECT_DOUBLE_EQ(s.by_command[1].second, 0.75 * 0.2 + 0.25 * 0.8);  // 0.35
  EXPECT_DOUBLE_EQ(s.score, 0.75);
  EXPECT_EQ(s.label, "zoom_in");
  s = FrameScores(0.2, 0.2, 0.9);  // the rejection score is smoothed too
  smoother.Process(&s);
  EXPECT_DOUBLE_EQ(s.none_score, 0.75 * 0.1 + 0.25 * 0.9);  // 0.3
  EXPECT_DOUBLE_EQ(s.score, 0.75 * 0.75 + 0.25 * 0.2);      // 0.6125: still above none
  EXPECT_EQ(s.label, "zoom_in");
  for (int i = 0; i < 3; ++i) {
    s = FrameScores(0.2, 0.2, 0.9);
    smoother.Process(&s);
  }
  // zoom_in 0.6125 -> 0.509 -> 0.432 -> 0.374, under min_score after the second.
  EXPECT_NEAR(s.by_command[0].second, 0.3740, 1e-4);
  EXPECT_FALSE(s.label.has_value());
  GestureScores lost;  // a frame without a usable hand passes untouched ...
  smoother.Process(&lost);
  EXPECT_FALSE(lost.label.has_value());
  s = FrameScores(0.2, 0.8, 0.1);  // ... and the next frame is its own average again
  smoother.Process(&s);
  EXPECT_DOUBLE_EQ(s.by_command[1].second, 0.8);
  EXPECT_EQ(s.label, "zoom_out");
}

TEST(Smoother, NoSmoothingLeavesTheClassifiersDecision) {
  GestureClassifierParams params;
  params.smoothing = 0;
  params.reject_margin = 0.05;
  GestureSmoother smoother(params);
  GestureScores s = FrameScores(0.9, 0.2, 0.1);
  smoother.Process(&s);
  s = FrameScores(0.7, 0.6, 0.68);  // zoom_in, but not 0.05 above none
  smoother.Process(&s);
  EXPECT_DOUBLE_EQ(s.score, 0.7);
  EXPECT_FALSE(s.label.has_value());
  s = FrameScores(0.7, 0.8, 0.1);
  smoother.Process(&s);
  EXPECT_EQ(s.label, "zoom_out");
}

// The tool end to end: record templates from photos with the binary, classify others.
TEST(RecordAndClassify, HeldOutPhotosGetTheirGesture) {
  const fs::path dir = fs::temp_directory_path() / "handar_record_classify";
  fs::remove_all(dir);
  const std::string digits = std::string(HANDAR_TEST_DATA) + "/sign-digits/";
  auto photos = [&](int digit, int first, int count) {
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(digits + std::to_string(digit)))
      files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    std::string list;
    for (int i = first; i < first + count && i < static_cast<int>(files.size()); ++i)
      list += " " + files[i];
    return list;
  };
  const std::string handar = HANDAR_BINARY;
  for (const auto& [digit, name] : {std::pair{5, "zoom_in"}, std::pair{0, "zoom_out"}}) {
    const std::string record = handar + " record-templates --name " + name + " --out " +
                               dir.string() + " --images" + photos(digit, 0, 6) + " > /dev/null";
    ASSERT_EQ(std::system(record.c_str()), 0) << record;
  }
  const fs::path out = dir / "labels.jsonl";
  const std::string classify = handar + " classify --json --templates " + dir.string() +
                               photos(5, 6, 5) + photos(0, 6, 5) + " > " + out.string();
  ASSERT_EQ(std::system(classify.c_str()), 0) << classify;
  std::ifstream in(out);
  std::string line;
  int lines = 0, zoom_in = 0, zoom_out = 0;
  while (std::getline(in, line)) {
    ++lines;
    zoom_in += line.find("\"label\":\"zoom_in\"") != std::string::npos && lines <= 5;
    zoom_out += line.find("\"label\":\"zoom_out\"") != std::string::npos && lines > 5;
  }
  EXPECT_EQ(lines, 10);
  EXPECT_GE(zoom_in, 4);
  EXPECT_GE(zoom_out, 4);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace handar
