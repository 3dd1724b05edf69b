// The learned skin colour (docs/vision.md, "Learned colour"): a table over BGR quantised
// to 32 levels a channel (32768 bins) holding the log ratio of how often a colour is seen
// on hands and in rooms, trained offline by tools/train_skin_model.cc and shipped in
// assets/skin/. A pixel is skin when its bin's log ratio reaches a threshold. The table is
// looked up straight from BGR, with no colour conversion; at a threshold it is a 32 KiB
// mask that stays in the first-level cache.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace handar {

class SkinModel {
 public:
  static constexpr int kLevels = 32, kBins = kLevels * kLevels * kLevels;
  static constexpr int Index(int b, int g, int r) { return (b >> 3) << 10 | (g >> 3) << 5 | r >> 3; }

  SkinModel() = default;
  // From the hand and room histograms (kBins each, any scale), each normalised to sum 1
  // and smoothed by a Gaussian of `sigma` bins along each axis.
  static SkinModel Train(const std::vector<double>& hand, const std::vector<double>& room,
                         double sigma);
  // The table as a 1024x32 PNG (row b*32+g, column r), log ratios in 1/16 steps from -8
  // to +8 (0 is 128). Load: InputError naming the file when it is missing or malformed.
  void Save(const std::string& path) const;
  static SkinModel Load(const std::string& path);

  bool empty() const { return score_.empty(); }
  // The log ratio of a colour's bin, as stored (quantised).
  double Score(int b, int g, int r) const { return (score_[Index(b, g, r)] - 128) / 16.0; }
  // 255 where the bin's log ratio is at least `threshold`, else 0 (kBins entries).
  std::vector<uint8_t> Mask(double threshold) const;

 private:
  std::vector<uint8_t> score_;  // kBins, (log ratio + 8) * 16
};

// mask = lut[bin of each pixel of bgr] (CV_8UC3 in, CV_8UC1 out, allocated when needed).
void ClassifyByTable(const cv::Mat& bgr, const std::vector<uint8_t>& lut, cv::Mat* mask);

}  // namespace handar
