#include "bench/sign_digits_eval.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "io/image_io.h"

namespace handar {
namespace {

std::vector<std::string> ImagesOfDigit(const std::string& root, int digit) {
  std::vector<std::string> files;
  const std::filesystem::path dir = std::filesystem::path(root) / std::to_string(digit);
  if (!std::filesystem::is_directory(dir)) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.is_regular_file()) files.push_back(entry.path().string());
  std::sort(files.begin(), files.end());
  return files;
}

// Eq. 1 in real numbers, with the +128 offset.
void Chroma(const cv::Vec3b& bgr, double* cb, double* cr) {
  const double b = bgr[0], g = bgr[1], r = bgr[2];
  *cb = 128 - 0.16874 * r - 0.33126 * g + 0.5 * b;
  *cr = 128 + 0.5 * r - 0.41869 * g - 0.081313 * b;
}

std::array<double, 5> Percentiles(std::vector<double>* values,
                                  const std::array<double, 5>& levels) {
  std::array<double, 5> out{};
  if (values->empty()) return out;
  std::sort(values->begin(), values->end());
  for (size_t i = 0; i < levels.size(); ++i)
    out[i] =
        (*values)[std::min(values->size() - 1, static_cast<size_t>(levels[i] * values->size()))];
  return out;
}

}  // namespace

int FingerCountResult::total_images() const {
  int n = 0;
  for (int v : images) n += v;
  return n;
}

int FingerCountResult::total_exact() const {
  int n = 0;
  for (int v : exact) n += v;
  return n;
}

double FingerCountResult::overall_rate() const {
  return total_images() ? double(total_exact()) / total_images() : 0;
}

FingerCountResult EvaluateFingerCounts(const std::string& root, const HandFeatureParams& params) {
  FingerCountResult result;
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  for (int digit = 0; digit < 10; ++digit) {
    for (const std::string& path : ImagesOfDigit(root, digit)) {
      extractor.Process(LoadBgrImage(path), &hands);
      const int found = hands.empty() ? -1 : ExtendedFingers(hands[0]);
      const int expected = ExtendedFingersOfDigit(digit);
      ++result.images[digit];
      ++result.counts[digit][found < 0 ? 7 : std::min(found, 6)];
      if (found == expected) {
        ++result.exact[digit];
      } else {
        result.misses.push_back(path + ": expected " + std::to_string(expected) + ", found " +
                                (found < 0 ? std::string("no hand") : std::to_string(found)));
      }
    }
  }
  return result;
}

ChromaPercentiles MeasureChroma(const std::string& root, const HandFeatureParams& params) {
  ChromaPercentiles out;
  HandFeatureExtractor extractor(params);
  std::vector<Hand> hands;
  std::vector<double> skin_cb, skin_cr, back_cb, back_cr;
  const SkinParams& box = params.skin;
  auto in_box = [&](double cb, double cr) {
    return std::lround(cb) >= box.cb_min && std::lround(cb) <= box.cb_max &&
           std::lround(cr) >= box.cr_min && std::lround(cr) <= box.cr_max;
  };
  double skin_inside = 0, back_inside = 0;
  cv::Mat hand_mask, distance, grown;
  for (int digit = 0; digit < 10; ++digit) {
    for (const std::string& path : ImagesOfDigit(root, digit)) {
      const cv::Mat image = LoadBgrImage(path);
      extractor.Process(image, &hands);
      if (hands.empty()) continue;
      hand_mask = cv::Mat::zeros(image.size(), CV_8UC1);
      cv::drawContours(hand_mask, std::vector<std::vector<cv::Point>>{hands[0].contour}, 0, 255,
                       cv::FILLED);
      cv::distanceTransform(hand_mask, distance, cv::DIST_L2, cv::DIST_MASK_5);
      const int grow = std::max(1, static_cast<int>(hands[0].palm_radius));
      cv::dilate(
          hand_mask, grown,
          cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow + 1, 2 * grow + 1)));
      for (int y = 0; y < image.rows; ++y)
        for (int x = 0; x < image.cols; ++x) {
          double cb, cr;
          Chroma(image.at<cv::Vec3b>(y, x), &cb, &cr);
          if (distance.at<float>(y, x) > 0.5f * hands[0].palm_radius) {
            skin_cb.push_back(cb), skin_cr.push_back(cr);
            skin_inside += in_box(cb, cr);
          } else if (!grown.at<uint8_t>(y, x)) {
            back_cb.push_back(cb), back_cr.push_back(cr);
            back_inside += in_box(cb, cr);
          }
        }
    }
  }
  out.skin_in_box = skin_cb.empty() ? 0 : skin_inside / skin_cb.size();
  out.background_in_box = back_cb.empty() ? 0 : back_inside / back_cb.size();
  out.skin_cb = Percentiles(&skin_cb, out.levels);
  out.skin_cr = Percentiles(&skin_cr, out.levels);
  out.background_cb = Percentiles(&back_cb, out.levels);
  out.background_cr = Percentiles(&back_cr, out.levels);
  return out;
}

}  // namespace handar
