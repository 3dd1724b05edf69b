#include "synth/hand_composite.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "io/image_io.h"
#include "synth/background_pool.h"
#include "synth/scene_random.h"

namespace handar {

using synth_random::Hash;
using synth_random::Uniform;

namespace {

// Streams of the composite's draws.
enum CompositeStream : uint64_t { kCompositePhoto = 0x70686f746fu, kCompositeHand = 0x68616e64u };

// The median of a channel's values over some pixels.
double MedianOf(std::vector<uint8_t> values) {
  auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

cv::Mat CutOutHandMask(const cv::Mat& bgr, double chroma_distance) {
  cv::Mat ycrcb;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
  // The wall: the top rows and, above the forearm, the side columns.
  const int band = std::max(1, bgr.rows / 30);
  std::vector<uint8_t> cr, cb;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const bool border = y < band || (y < bgr.rows * 6 / 10 && (x < band || x >= bgr.cols - band));
      if (!border) continue;
      const cv::Vec3b& p = ycrcb.at<cv::Vec3b>(y, x);
      cr.push_back(p[1]);
      cb.push_back(p[2]);
    }
  const double wall_cr = MedianOf(cr), wall_cb = MedianOf(cb);
  cv::Mat mask(bgr.size(), CV_8U, cv::Scalar(0));
  const double limit = chroma_distance * chroma_distance;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x < bgr.cols; ++x) {
      const cv::Vec3b& p = ycrcb.at<cv::Vec3b>(y, x);
      const double dcr = p[1] - wall_cr, dcb = p[2] - wall_cb;
      if (dcr * dcr + dcb * dcb > limit) mask.at<uint8_t>(y, x) = 255;
    }
  const cv::Mat square = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  cv::morphologyEx(mask, mask, cv::MORPH_OPEN, square);
  cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, square, cv::Point(-1, -1), 2);

  // The largest region that reaches the bottom edge.
  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8);
  int best = 0, best_area = 0;
  for (int i = 1; i < count; ++i) {
    const bool bottom = stats.at<int>(i, cv::CC_STAT_TOP) + stats.at<int>(i, cv::CC_STAT_HEIGHT) ==
                        bgr.rows;
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (bottom && area > best_area) best = i, best_area = area;
  }
  cv::Mat hand(bgr.size(), CV_8U, cv::Scalar(0));
  if (best == 0 || best_area > 0.7 * static_cast<double>(mask.total())) return hand;
  hand.setTo(255, labels == best);
  // Small holes are speckle of the skin (a crease, a highlight); a large one is the wall
  // seen through a closed finger ring and stays.
  cv::Mat holes = ~hand;
  const int hole_count = cv::connectedComponentsWithStats(holes, labels, stats, centroids, 4);
  const int small = std::max(4, static_cast<int>(0.004 * static_cast<double>(mask.total())));
  for (int i = 1; i < hole_count; ++i) {
    const cv::Rect box(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                       stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    const bool inner = box.x > 0 && box.y > 0 && box.br().x < hand.cols && box.br().y < hand.rows;
    if (inner && stats.at<int>(i, cv::CC_STAT_AREA) <= small) hand.setTo(255, labels == i);
  }
  return hand;
}

std::vector<HandCutout> LoadSignDigitHands(const std::string& root) {
  namespace fs = std::filesystem;
  std::vector<HandCutout> hands;
  int photos = 0;
  for (int digit = 0; digit <= 9; ++digit) {
    const fs::path folder = fs::path(root) / std::to_string(digit);
    std::error_code error;
    if (!fs::is_directory(folder, error)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(folder))
      if (entry.is_regular_file()) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      ++photos;
      HandCutout hand;
      hand.name = file.string();
      hand.bgr = LoadBgrImage(hand.name);
      hand.mask = CutOutHandMask(hand.bgr);
      hand.fingers = ExtendedFingersOfDigit(digit);
      const cv::Mat bottom = hand.mask.row(hand.mask.rows - 1);
      std::vector<cv::Point> exit;
      cv::findNonZero(bottom, exit);
      if (exit.empty()) continue;
      hand.arm_left = exit.front().x;
      hand.arm_right = exit.back().x;
      hands.push_back(std::move(hand));
    }
  }
  if (photos == 0) throw InputError(root + ": no sign-digit photos under <digit>/ folders");
  return hands;
}

HandComposite ComposeHand(const HandCutout& hand, const cv::Mat& photo,
                          const std::vector<cv::Rect>& faces, const CompositeParams& params,
                          uint64_t seed) {
  const auto draw = [seed](uint64_t stream, uint64_t i, double lo, double hi) {
    return Uniform(Hash(seed, stream, i), lo, hi);
  };
  const PhotoView view = ViewPhoto(
      photo, params.frame, draw(kCompositePhoto, 0, 1.0, 1.6), draw(kCompositePhoto, 1, 0, 1),
      draw(kCompositePhoto, 2, 0, 1), (Hash(seed, kCompositePhoto, 3) & 1) != 0);
  HandComposite out;
  out.fingers = hand.fingers;
  out.mirrored = (Hash(seed, kCompositeHand, 0) & 1) != 0;

  // The cutout, shrunk by a pixel so no wall shows at its rim, as a weight in [0, 1].
  cv::Mat bgr = hand.bgr, weight;
  cv::erode(hand.mask, weight, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3)));
  weight.convertTo(weight, CV_32F, 1.0 / 255);
  double arm_x = 0.5 * (hand.arm_left + hand.arm_right);
  if (out.mirrored) {
    cv::flip(bgr, bgr, 1);
    cv::flip(weight, weight, 1);
    arm_x = hand.bgr.cols - 1 - arm_x;
  }
  cv::Mat gained;
  bgr.convertTo(gained, CV_32FC3, draw(kCompositeHand, 1, params.min_gain, params.max_gain));

  // Scale, roll about the forearm's exit, and the exit moved below the frame's bottom edge
  // far enough that the rolled cut stays out of view.
  std::vector<cv::Point> points;
  cv::findNonZero(hand.mask, points);
  const int top = cv::boundingRect(points).y;
  const double height = draw(kCompositeHand, 2, params.min_height, params.max_height);
  const double scale = height * params.frame.height / (hand.bgr.rows - top);
  const double roll = draw(kCompositeHand, 3, -params.max_roll_deg, params.max_roll_deg);
  const double half_arm = 0.5 * scale * (hand.arm_right - hand.arm_left + 1);
  const cv::Point2d exit(arm_x, hand.bgr.rows);
  const cv::Point2d to(draw(kCompositeHand, 4, 0.25, 0.75) * params.frame.width,
                       params.frame.height + half_arm * std::abs(std::sin(roll * CV_PI / 180)) + 2);
  cv::Mat warp = cv::getRotationMatrix2D(exit, roll, scale);
  warp.at<double>(0, 2) += to.x - exit.x;
  warp.at<double>(1, 2) += to.y - exit.y;
  cv::Mat hand_frame, weight_frame;
  cv::warpAffine(gained, hand_frame, warp, params.frame, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::warpAffine(weight, weight_frame, warp, params.frame, cv::INTER_LINEAR,
                 cv::BORDER_CONSTANT, cv::Scalar(0));

  cv::Mat room;
  view.image.convertTo(room, CV_32FC3);
  cv::Mat weight3;
  cv::merge(std::vector<cv::Mat>(3, weight_frame), weight3);
  cv::Mat blended = hand_frame.mul(weight3) + room.mul(cv::Scalar::all(1) - weight3);
  blended.convertTo(out.bgr, CV_8UC3);
  out.mask = weight_frame >= 0.5f;

  out.faces = view.BoxesInView(faces);
  return out;
}

}  // namespace handar
