// Binary test masks for the pixel-exact replacements of OpenCV calls: random discs (many
// touching the border) with salt and pepper noise (one-pixel regions and holes), and the
// edge cases every replacement must get right.
#pragma once

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

namespace handar {

inline cv::Mat RandomMask(cv::Size size, uint64_t seed, int discs = 12, int noise_level = 12) {
  cv::RNG rng(seed);
  cv::Mat mask(size, CV_8UC1, cv::Scalar(0));
  for (int i = 0; i < discs; ++i)
    cv::circle(mask, {rng.uniform(-10, size.width + 10), rng.uniform(-10, size.height + 10)},
               rng.uniform(3, 40), cv::Scalar(255), cv::FILLED);
  cv::Mat noise(size, CV_8UC1);
  rng.fill(noise, cv::RNG::UNIFORM, 0, 256);
  mask.setTo(0, noise < noise_level);
  mask.setTo(255, noise > 255 - noise_level);
  return mask;
}

// Empty, full, single pixels in the corners and the middle, one-pixel lines, a ring with a
// region in its hole (and one in that region's hole), a thin ring, a checkerboard
// (regions joined only diagonally), a one-row and a one-column image.
inline std::vector<cv::Mat> EdgeCaseMasks() {
  std::vector<cv::Mat> masks;
  masks.push_back(cv::Mat::zeros(20, 30, CV_8UC1));
  masks.push_back(cv::Mat(20, 30, CV_8UC1, cv::Scalar(255)));
  cv::Mat dots = cv::Mat::zeros(9, 11, CV_8UC1);
  dots.at<uint8_t>(0, 0) = dots.at<uint8_t>(0, 10) = dots.at<uint8_t>(8, 0) =
      dots.at<uint8_t>(8, 10) = dots.at<uint8_t>(4, 5) = 255;
  masks.push_back(dots);
  cv::Mat lines = cv::Mat::zeros(40, 40, CV_8UC1);
  cv::line(lines, {0, 5}, {39, 5}, 255);
  cv::line(lines, {10, 0}, {10, 39}, 255);
  cv::line(lines, {15, 15}, {35, 35}, 255);
  cv::line(lines, {35, 10}, {20, 25}, 255);
  masks.push_back(lines);
  cv::Mat nested = cv::Mat::zeros(80, 80, CV_8UC1);
  cv::circle(nested, {40, 40}, 35, 255, cv::FILLED);
  cv::circle(nested, {40, 40}, 25, 0, cv::FILLED);
  cv::circle(nested, {40, 40}, 15, 255, cv::FILLED);
  cv::circle(nested, {40, 40}, 7, 0, cv::FILLED);
  cv::circle(nested, {40, 40}, 3, 255, cv::FILLED);
  masks.push_back(nested);
  cv::Mat thin = cv::Mat::zeros(30, 30, CV_8UC1);
  cv::rectangle(thin, {2, 2}, {27, 27}, 255, 1);
  cv::rectangle(thin, {10, 10}, {18, 18}, 255, cv::FILLED);
  thin.at<uint8_t>(14, 14) = 0;
  masks.push_back(thin);
  cv::Mat checker(16, 16, CV_8UC1);
  for (int y = 0; y < 16; ++y)
    for (int x = 0; x < 16; ++x) checker.at<uint8_t>(y, x) = (x + y) % 2 ? 255 : 0;
  masks.push_back(checker);
  cv::Mat row = cv::Mat::zeros(1, 25, CV_8UC1);
  row.colRange(3, 9).setTo(255);
  row.colRange(12, 13).setTo(255);
  row.colRange(20, 25).setTo(255);
  masks.push_back(row);
  masks.push_back(row.t());
  return masks;
}

}  // namespace handar
