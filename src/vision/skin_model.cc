#include "vision/skin_model.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace handar {

namespace {

// A separable Gaussian over the 32^3 grid, zero beyond its faces.
void Smooth(double sigma, std::vector<double>* grid) {
  if (sigma <= 0) return;
  const int radius = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> kernel(2 * radius + 1);
  for (int k = -radius; k <= radius; ++k) kernel[k + radius] = std::exp(-0.5 * k * k / (sigma * sigma));
  constexpr int n = SkinModel::kLevels;
  const int strides[3] = {n * n, n, 1};
  std::vector<double> out(grid->size());
  for (int stride : strides) {
    for (int i = 0; i < SkinModel::kBins; ++i) {
      const int along = (i / stride) % n;
      double sum = 0;
      for (int k = -radius; k <= radius; ++k) {
        const int at = along + k;
        if (at >= 0 && at < n) sum += kernel[k + radius] * (*grid)[i + k * stride];
      }
      out[i] = sum;
    }
    grid->swap(out);
  }
}

std::vector<double> Normalised(std::vector<double> h, double sigma) {
  if (static_cast<int>(h.size()) != SkinModel::kBins)
    throw RuntimeFailure("skin model: a histogram of the wrong size");
  Smooth(sigma, &h);
  double sum = 0;
  for (double v : h) sum += v;
  if (sum <= 0) throw RuntimeFailure("skin model: an empty histogram");
  for (double& v : h) v /= sum;
  return h;
}

}  // namespace

SkinModel SkinModel::Train(const std::vector<double>& hand, const std::vector<double>& room,
                           double sigma) {
  const std::vector<double> h = Normalised(hand, sigma), r = Normalised(room, sigma);
  // Colours seen in neither lean to neither side; 1e-7 is about 1/300 of a bin's mean.
  constexpr double kFloor = 1e-7;
  SkinModel model;
  model.score_.resize(kBins);
  for (int i = 0; i < kBins; ++i) {
    const double ratio = std::log((h[i] + kFloor) / (r[i] + kFloor));
    model.score_[i] = static_cast<uint8_t>(std::clamp(std::lround(ratio * 16 + 128), 0L, 255L));
  }
  return model;
}

void SkinModel::Save(const std::string& path) const {
  const cv::Mat image(kLevels * kLevels, kLevels, CV_8U, const_cast<uint8_t*>(score_.data()));
  std::vector<uint8_t> png;
  if (!cv::imencode(".png", image, png)) throw RuntimeFailure("skin model: cannot encode " + path);
  WriteFileAtomically(path, std::string(png.begin(), png.end()));
}

SkinModel SkinModel::Load(const std::string& path) {
  const cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (image.empty()) throw InputError("skin model " + path + ": missing or not an image");
  if (image.type() != CV_8U || image.rows != kLevels * kLevels || image.cols != kLevels)
    throw InputError("skin model " + path + ": not a 1024x32 grey table");
  SkinModel model;
  model.score_.assign(image.datastart, image.dataend);
  return model;
}

std::vector<uint8_t> SkinModel::Mask(double threshold) const {
  std::vector<uint8_t> lut(kBins, 0);
  const long level = std::lround(threshold * 16 + 128);
  for (int i = 0; i < kBins && !score_.empty(); ++i) lut[i] = score_[i] >= level ? 255 : 0;
  return lut;
}

void ClassifyByTable(const cv::Mat& bgr, const std::vector<uint8_t>& lut, cv::Mat* mask) {
  mask->create(bgr.size(), CV_8U);
  const uint8_t* table = lut.data();
  for (int y = 0; y < bgr.rows; ++y) {
    const uint8_t* p = bgr.ptr<uint8_t>(y);
    uint8_t* m = mask->ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) m[x] = table[SkinModel::Index(p[0], p[1], p[2])];
  }
}

}  // namespace handar
