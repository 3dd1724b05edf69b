#include "vision/still_background.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/image_buffer.h"
#include "vision/capsule.h"
#include "vision/ycbcr.h"

namespace handar {
namespace {

// (Y, Cr, Cb) of eq. 1 from sums of 2^shift pixels' channels.
inline void ToYCrCb(int b, int g, int r, int shift, uint8_t* out) {
  out[0] = static_cast<uint8_t>(ycbcr::Luma(b, g, r, shift));
  out[1] = static_cast<uint8_t>(ycbcr::Cr(b, g, r, shift));
  out[2] = static_cast<uint8_t>(ycbcr::Cb(b, g, r, shift));
}

}  // namespace

StillBackground::StillBackground(const StillBackgroundParams& params) : params_(params) {
  ValidateParams(params_, "background");
}

void StillBackground::Reset() {
  if (!age_.empty()) SetZero(&age_);
  if (!covered_.empty()) SetZero(&covered_);
  if (!still_.empty()) SetZero(&still_);
  for (int y = 0; y < changed_.rows; ++y) std::memset(changed_.ptr(y), 255, changed_.cols);
  frames_ = 0;
  if (!protect_.empty()) SetZero(&protect_);
}

void StillBackground::Shrink(const cv::Mat& bgr) {
  for (int y = 0; y < ycrcb_.rows; ++y) {
    uint8_t* out = ycrcb_.ptr<uint8_t>(y);
    if (shrink_ == 1) {
      const uint8_t* in = bgr.ptr<uint8_t>(y);
      for (int x = 0; x < ycrcb_.cols; ++x, in += 3, out += 3) ToYCrCb(in[0], in[1], in[2], 0, out);
      continue;
    }
    const uint8_t* a = bgr.ptr<uint8_t>(2 * y);
    const uint8_t* b = bgr.ptr<uint8_t>(2 * y + 1);
    for (int x = 0; x < ycrcb_.cols; ++x, a += 6, b += 6, out += 3)
      ToYCrCb(a[0] + a[3] + b[0] + b[3], a[1] + a[4] + b[1] + b[4], a[2] + a[5] + b[2] + b[5], 2,
              out);
  }
}

void StillBackground::Observe(const cv::Mat& bgr) {
  CV_Assert(bgr.type() == CV_8UC3 && !bgr.empty());
  shrink_ = bgr.cols >= params_.model_min_cols ? 2 : 1;
  const cv::Size size(bgr.cols / shrink_, bgr.rows / shrink_);
  if (mean_.size() != size) {
    ycrcb_.create(size, CV_8UC3);
    mean_.create(size, CV_32FC3);
    spread_.create(size, CV_32FC2);
    for (cv::Mat* m : {&age_, &covered_, &changed_, &match_, &still_, &protect_, &last_protect_,
                       &skeleton_})
      m->create(size, CV_8UC1);
    Reset();
  }
  Shrink(bgr);
  const int learned_age = params_.learn_frames;
  const float k2 = static_cast<float>(params_.match_sigma * params_.match_sigma);
  const float shadow2 = static_cast<float>(params_.shadow_sigma * params_.shadow_sigma);
  const float shadow_min = static_cast<float>(params_.shadow_luma_min);
  long learned = 0, changes = 0;
  for (int y = 0; y < size.height; ++y) {
    const uint8_t* x = ycrcb_.ptr<uint8_t>(y);
    const float* m = mean_.ptr<float>(y);
    const float* v = spread_.ptr<float>(y);
    const uint8_t* age = age_.ptr<uint8_t>(y);
    uint8_t* match = match_.ptr<uint8_t>(y);
    uint8_t* still = still_.ptr<uint8_t>(y);
    uint8_t* changed = changed_.ptr<uint8_t>(y);
    for (int i = 0; i < size.width; ++i, x += 3, m += 3, v += 2) {
      bool same = false;
      if (age[i] > 0) {
        const float dy = x[0] - m[0], dr = x[1] - m[1], db = x[2] - m[2];
        const float chroma = (dr * dr + db * db) / v[1];
        same = dy * dy / v[0] + chroma < k2;
        if (!same && dy < 0 && m[0] > 0) {
          // A shadow darkens the surface and scales its chrominance toward grey with it.
          const float ratio = x[0] / m[0];
          if (ratio >= shadow_min) {
            const float sr = x[1] - (128 + (m[1] - 128) * ratio);
            const float sb = x[2] - (128 + (m[2] - 128) * ratio);
            same = (sr * sr + sb * sb) / v[1] < shadow2;
          }
        }
      }
      const bool is_learned = age[i] >= learned_age;
      learned += is_learned;
      changes += is_learned && !same;
      match[i] = same ? 255 : 0;
      still[i] = same && is_learned ? 255 : 0;
      if (age[i] > 0 && !same)
        changed[i] = 0;
      else if (changed[i] < 255)
        ++changed[i];
    }
  }
  // Most of the learned background changed at once: the camera moved or the exposure
  // jumped, and nothing learned holds.
  if (learned > 0.01 * size.area() && changes > params_.reset_fraction * learned) Reset();
  ++frames_;
  observed_ = true;
}

int StillBackground::Remove(cv::Mat* mask) const {
  if (!observed_) return 0;
  CV_Assert(mask->type() == CV_8UC1 && mask->cols / shrink_ <= still_.cols + 1);
  int removed = 0;
  for (int y = 0; y < mask->rows; ++y) {
    const int sy = std::min(y / shrink_, still_.rows - 1);
    const uint8_t* still = still_.ptr<uint8_t>(sy);
    uint8_t* out = mask->ptr<uint8_t>(y);
    for (int x = 0; x < mask->cols; ++x) {
      if (!out[x]) continue;
      const int sx = std::min(x / shrink_, still_.cols - 1);
      if (still[sx]) {
        out[x] = 0;
        ++removed;
      }
    }
  }
  return removed;
}

void StillBackground::BeginProtect() {
  if (protect_.empty()) return;
  std::swap(protect_, last_protect_);
  SetZero(&protect_);
}

bool StillBackground::ProtectHand(const Hand& hand, const cv::Mat& region, cv::Point offset) {
  const float r = hand.palm_radius;
  if (!observed_ || r <= 0 || params_.protect_palm <= 0) return false;
  // Its region's pixels at model resolution: how many, how many changed lately, how many
  // were protected in the frame before.
  const auto visit = [&](auto&& f) {
    for (int y = 0; y < region.rows; ++y) {
      const int fy = (y + offset.y) / shrink_;
      if (y + offset.y < 0 || fy >= ycrcb_.rows) continue;
      const uint8_t* in = region.ptr<uint8_t>(y);
      for (int x = 0; x < region.cols; ++x) {
        const int fx = (x + offset.x) / shrink_;
        if (in[x] && x + offset.x >= 0 && fx < ycrcb_.cols) f(fy, fx);
      }
    }
  };
  long pixels = 0, moved = 0, kept = 0;
  visit([&](int y, int x) {
    ++pixels;
    moved += changed_.at<uint8_t>(y, x) < params_.life_frames;
    kept += last_protect_.at<uint8_t>(y, x) != 0;
  });
  const double least = std::max(1.0, params_.life_fraction * pixels);
  const bool startup = frames_ <= params_.learn_frames &&
                       static_cast<int>(hand.fingertips.size()) + hand.cut_fingers >=
                           params_.protect_min_tips;
  if (moved < least && kept < least && !startup) return false;

  SetZero(&skeleton_);
  FillSkeleton(hand,
               {params_.protect_palm, params_.protect_finger, params_.protect_arm,
                params_.protect_arm_length},
               1.0f / shrink_, &skeleton_);
  // The region's pixels near the skeleton.
  visit([&](int y, int x) {
    if (skeleton_.at<uint8_t>(y, x)) protect_.at<uint8_t>(y, x) = 255;
  });
  return true;
}

void StillBackground::Learn() {
  if (!observed_) return;
  observed_ = false;
  const int learned_age = params_.learn_frames;
  const float rate = static_cast<float>(params_.rate);
  const float vy_min = static_cast<float>(params_.luma_sigma_min * params_.luma_sigma_min);
  const float vc_min = static_cast<float>(params_.chroma_sigma_min * params_.chroma_sigma_min);
  for (int y = 0; y < ycrcb_.rows; ++y) {
    const uint8_t* x = ycrcb_.ptr<uint8_t>(y);
    float* m = mean_.ptr<float>(y);
    float* v = spread_.ptr<float>(y);
    uint8_t* age = age_.ptr<uint8_t>(y);
    uint8_t* covered = covered_.ptr<uint8_t>(y);
    const uint8_t* match = match_.ptr<uint8_t>(y);
    const uint8_t* keep = protect_.ptr<uint8_t>(y);
    for (int i = 0; i < ycrcb_.cols; ++i, x += 3, m += 3, v += 2) {
      const bool is_learned = age[i] >= learned_age;
      if (keep[i]) {
        // Under a hand: a learned pixel keeps its model, any other never starts to count.
        if (!is_learned) age[i] = 0;
        continue;
      }
      bool restart = age[i] == 0;
      if (!restart && match[i]) {
        // A running mean over the first frames, then an exponential one.
        const float w = age[i] < learned_age ? 1.0f / (age[i] + 1) : rate;
        const float dy = x[0] - m[0], dr = x[1] - m[1], db = x[2] - m[2];
        m[0] += w * dy, m[1] += w * dr, m[2] += w * db;
        v[0] = std::max(vy_min, v[0] + w * (dy * dy - v[0]));
        v[1] = std::max(vc_min, v[1] + w * (0.5f * (dr * dr + db * db) - v[1]));
        if (age[i] < 255) ++age[i];
        covered[i] = 0;
      } else if (!restart) {
        restart = !is_learned || ++covered[i] > params_.forget_frames;
      }
      if (restart) {
        m[0] = x[0], m[1] = x[1], m[2] = x[2];
        v[0] = vy_min, v[1] = vc_min;
        age[i] = 1;
        covered[i] = 0;
      }
    }
  }
}

}  // namespace handar
