#include "vision/skin_segmenter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "vision/square_morphology.h"

namespace handar {
namespace {

// Eq. 1 in 17.15 fixed point (-0.16874 -> -5529/32768 ...), each set summing to 0 so
// grey stays at 128, with the +128 offset and rounding in one constant: within 0.02 of
// a level of eq. 1 in real numbers. The vector path computes exactly the same values.
constexpr int kFix = 15;
constexpr int kCbR = -5529, kCbG = -10855, kCbB = 16384;
constexpr int kCrR = 16384, kCrG = -13720, kCrB = -2664;
constexpr int kOffset = (128 << kFix) + (1 << (kFix - 1));
static_assert(kCbR + kCbG + kCbB == 0 && kCrR + kCrG + kCrB == 0, "grey must map to 128");
static_assert(kCbB == 1 << 14 && kCrR == 1 << 14, "the vector path multiplies these by a shift");

inline int ChromaCb(int b, int g, int r) {
  return (kCbR * r + kCbG * g + kCbB * b + kOffset) >> kFix;
}
inline int ChromaCr(int b, int g, int r) {
  return (kCrR * r + kCrG * g + kCrB * b + kOffset) >> kFix;
}

// Square structuring elements: separable, so opening and closing cost O(r) per pixel in
// two vectorised 1-D passes (a disc would cost O(r^2)); see vision/square_morphology.h.
cv::Mat SquareKernel(double radius) {
  // Half-width floor(radius): a radius of 1.5 is a 3x3 square, never 5x5.
  const int r = std::max(0, static_cast<int>(std::floor(radius + 1e-6)));
  return cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * r + 1, 2 * r + 1));
}

}  // namespace

void SkinParams::CheckConsistency(const std::string& section) const {
  if (cb_min > cb_max)
    throw InputError("config: " + section + ".cb_min must not exceed " + section + ".cb_max");
  if (cr_min > cr_max)
    throw InputError("config: " + section + ".cr_min must not exceed " + section + ".cr_max");
}

double FrameScale(int rows) { return rows / 480.0; }

SkinSegmenter::SkinSegmenter(const SkinParams& params) : params_(params) {
  ValidateParams(params_, "skin");
  SetBoxModel();
}

void SkinSegmenter::SetBoxModel() {
  box_ = {params_.cb_min, params_.cb_max, params_.cr_min, params_.cr_max};
}

void SkinSegmenter::SetAdaptiveModel() {
  // The learned box: mean ± sigma standard deviations on each axis, kept within the
  // static box grown by the margin so a bad update cannot take over the background.
  const double m = params_.adaptive_margin, k = params_.adaptive_sigma;
  const double cb_half = k * std::sqrt(variance_[0]), cr_half = k * std::sqrt(variance_[1]);
  auto bound = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0))); };
  box_ = {bound(std::max(mean_[0] - cb_half, params_.cb_min - m)),
          bound(std::min(mean_[0] + cb_half, params_.cb_max + m)),
          bound(std::max(mean_[1] - cr_half, params_.cr_min - m)),
          bound(std::min(mean_[1] + cr_half, params_.cr_max + m))};
}

void SkinSegmenter::Classify(const cv::Mat& bgr, cv::Mat* mask) const {
  mask->create(bgr.size(), CV_8UC1);
  const int rows = bgr.rows, cols = bgr.cols;
  const int weak_cr_min = WeakCrMin();
  for (int y = 0; y < rows; ++y) {
    const uint8_t* in = bgr.ptr<uint8_t>(y);
    uint8_t* out = mask->ptr<uint8_t>(y);
    const int done = ClassifyRowSimd(in, cols, out);
    for (int x = done; x < cols; ++x) {
      const int cb = ChromaCb(in[3 * x], in[3 * x + 1], in[3 * x + 2]);
      const int cr = ChromaCr(in[3 * x], in[3 * x + 1], in[3 * x + 2]);
      // 255 in the box, 1 in its weak extension below cr_min (hysteresis), else 0.
      const bool chroma_ok = cb >= box_.cb_min && cb <= box_.cb_max && cr <= box_.cr_max;
      out[x] = !chroma_ok || cr < weak_cr_min ? 0 : cr >= box_.cr_min ? 255 : 1;
    }
  }
}

int SkinSegmenter::ClassifyRowSimd(const uint8_t* in, int cols, uint8_t* out) const {
#if CV_SIMD128
  // ChromaCb/ChromaCr 16 pixels at a time: pairs of 16-bit channels times pairs of
  // coefficients summed into 32-bit lanes (v_dotprod), the 0.5 term as a shift.
  const cv::v_int16x8 cb_rg = cv::v_int16x8(kCbR, kCbG, kCbR, kCbG, kCbR, kCbG, kCbR, kCbG);
  const cv::v_int16x8 cr_gb = cv::v_int16x8(kCrG, kCrB, kCrG, kCrB, kCrG, kCrB, kCrG, kCrB);
  const cv::v_int32x4 offset = cv::v_setall_s32(kOffset);
  const cv::v_int16x8 cb_lo = cv::v_setall_s16(static_cast<int16_t>(box_.cb_min)),
                      cb_hi = cv::v_setall_s16(static_cast<int16_t>(box_.cb_max)),
                      cr_lo = cv::v_setall_s16(static_cast<int16_t>(box_.cr_min)),
                      cr_hi = cv::v_setall_s16(static_cast<int16_t>(box_.cr_max)),
                      cr_weak = cv::v_setall_s16(static_cast<int16_t>(WeakCrMin()));
  const cv::v_uint16x8 weak_mark = cv::v_setall_u16(1);
  // One chroma channel of 8 pixels: the dot products of the interleaved pair (first,
  // second) plus `halved` * 2^14 and the offset, shifted down.
  auto chroma = [&](const cv::v_int16x8& first, const cv::v_int16x8& second,
                    const cv::v_uint16x8& halved, const cv::v_int16x8& coefficients) {
    cv::v_int16x8 pair_lo, pair_hi;
    cv::v_zip(first, second, pair_lo, pair_hi);
    cv::v_uint32x4 h_lo, h_hi;
    cv::v_expand(halved, h_lo, h_hi);
    const cv::v_int32x4 lo =
        cv::v_dotprod(pair_lo, coefficients) + (cv::v_reinterpret_as_s32(h_lo) << 14) + offset;
    const cv::v_int32x4 hi =
        cv::v_dotprod(pair_hi, coefficients) + (cv::v_reinterpret_as_s32(h_hi) << 14) + offset;
    return cv::v_pack(lo >> kFix, hi >> kFix);
  };
  auto half = [&](const cv::v_uint16x8& b, const cv::v_uint16x8& g, const cv::v_uint16x8& r) {
    const cv::v_int16x8 sb = cv::v_reinterpret_as_s16(b), sg = cv::v_reinterpret_as_s16(g),
                        sr = cv::v_reinterpret_as_s16(r);
    const cv::v_int16x8 cb = chroma(sr, sg, b, cb_rg);
    const cv::v_int16x8 cr = chroma(sg, sb, r, cr_gb);
    const cv::v_int16x8 chroma_ok = (cb >= cb_lo) & (cb <= cb_hi) & (cr <= cr_hi);
    const cv::v_uint16x8 strong = cv::v_reinterpret_as_u16(chroma_ok & (cr >= cr_lo));
    const cv::v_uint16x8 weak = cv::v_reinterpret_as_u16(chroma_ok & (cr >= cr_weak));
    return strong | (weak & weak_mark);  // saturating pack: 0xFFFF -> 255, 1 -> 1
  };
  int x = 0;
  for (; x + 16 <= cols; x += 16) {
    cv::v_uint8x16 b, g, r;
    cv::v_load_deinterleave(in + 3 * x, b, g, r);
    cv::v_uint16x8 b0, b1, g0, g1, r0, r1;
    cv::v_expand(b, b0, b1);
    cv::v_expand(g, g0, g1);
    cv::v_expand(r, r0, r1);
    cv::v_store(out + x, cv::v_pack(half(b0, g0, r0), half(b1, g1, r1)));
  }
  return x;
#else
  (void)in, (void)cols, (void)out;
  return 0;
#endif
}

void SkinSegmenter::KeepConnectedWeak(int reach, cv::Mat* mask) {
  // Breadth-first growth of the strong pixels (255) into 8-connected weak ones (1), one
  // layer per step, reached pixels marked 254 so a layer does not feed itself; flood_
  // only grows, so once it has held a frame's weak pixels nothing is allocated.
  constexpr uint8_t kStrong = 255, kReached = 254, kWeak = 1;
  const int rows = mask->rows, cols = mask->cols, step = static_cast<int>(mask->step);
  uint8_t* m = mask->data;  // pixel (x, y) at y * step + x
  auto for_neighbours = [&](int p, auto&& visit) {
    const int py = p / step, px = p - py * step;
    for (int y = std::max(0, py - 1); y <= std::min(rows - 1, py + 1); ++y)
      for (int x = std::max(0, px - 1); x <= std::min(cols - 1, px + 1); ++x) visit(y * step + x);
  };
  flood_.clear();
  if (reach > 0)
    for (int y = 0; y < rows; ++y)
      for (int x = 0; x < cols; ++x) {
        const int p = y * step + x;
        if (m[p] != kWeak) continue;
        bool touches = false;
        for_neighbours(p, [&](int q) { touches |= m[q] == kStrong; });
        if (touches) flood_.push_back(p);
      }
  for (int p : flood_) m[p] = kReached;
  size_t layer_begin = 0;
  for (int layer = 1; layer < reach && layer_begin < flood_.size(); ++layer) {
    const size_t layer_end = flood_.size();
    for (size_t i = layer_begin; i < layer_end; ++i)
      for_neighbours(flood_[i], [&](int q) {
        if (m[q] != kWeak) return;
        m[q] = kReached;
        flood_.push_back(q);
      });
    layer_begin = layer_end;
  }
  // Weak pixels out of reach are background.
  for (int y = 0; y < rows; ++y) {
    uint8_t* row = m + y * step;
    for (int x = 0; x < cols; ++x) row[x] = row[x] >= kReached ? 255 : 0;
  }
}

void SkinSegmenter::CleanUp(cv::Mat* mask) {
  if (kernel_rows_ != mask->rows) {
    const double scale = FrameScale(mask->rows);
    open_kernel_ = SquareKernel(params_.open_radius * scale);
    close_kernel_ = SquareKernel(params_.close_radius * scale);
    kernel_rows_ = mask->rows;
  }
  // The kernels are (2r+1)-squares; the opening and closing run without OpenCV's filter
  // engines, which allocate on every call (scratch_ holds the pass along rows).
  // With hysteresis the opening runs on the three-level mask (0, weak 1, strong 255): a
  // flat opening keeps each level's set opened, so specks of the box cannot seed growth.
  SquareOpen(open_kernel_.rows / 2, mask, &scratch_);
  if (params_.cr_hysteresis > 0)
    KeepConnectedWeak(
        static_cast<int>(std::lround(params_.cr_hysteresis_reach * FrameScale(mask->rows))), mask);
  SquareClose(close_kernel_.rows / 2, mask, &scratch_);
}

void SkinSegmenter::Process(const cv::Mat& bgr, cv::Mat* mask) {
  CV_Assert(bgr.type() == CV_8UC3);
  Classify(bgr, mask);
  CleanUp(mask);
}

void SkinSegmenter::Adapt(const cv::Mat& bgr, const cv::Mat& core, cv::Point offset) {
  if (!params_.adaptive) return;
  CV_Assert(core.type() == CV_8UC1);
  double n = 0;
  cv::Vec2d sum(0, 0), sum_sq(0, 0);
  for (int y = 0; y < core.rows; ++y) {
    const uint8_t* c = core.ptr<uint8_t>(y);
    const uint8_t* in = bgr.ptr<uint8_t>(y + offset.y) + 3 * offset.x;
    for (int x = 0; x < core.cols; ++x, in += 3) {
      if (!c[x]) continue;
      const cv::Vec2d v(ChromaCb(in[0], in[1], in[2]), ChromaCr(in[0], in[1], in[2]));
      n += 1;
      sum += v;
      sum_sq += v.mul(v);
    }
  }
  if (n < params_.adaptive_min_pixels) return;
  const cv::Vec2d mean = sum / n;
  // One level of quantisation floor: never a box of zero width.
  const cv::Vec2d variance = sum_sq / n - mean.mul(mean) + cv::Vec2d(1, 1);
  const double a = learned_ ? params_.adaptive_rate : 1.0;
  mean_ = (1 - a) * mean_ + a * mean;
  variance_ = (1 - a) * variance_ + a * variance;
  learned_ = true;
  SetAdaptiveModel();
}

}  // namespace handar
