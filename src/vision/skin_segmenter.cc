#include "vision/skin_segmenter.h"

#include <algorithm>
#include <cmath>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "core/image_buffer.h"
#include "vision/square_morphology.h"
#include "vision/ycbcr.h"

namespace handar {
namespace {

using ycbcr::kCbB;
using ycbcr::kCbG;
using ycbcr::kCbR;
using ycbcr::kCrB;
using ycbcr::kCrG;
using ycbcr::kCrR;
using ycbcr::kFix;
using ycbcr::kOffset;
static_assert(kCbB == 1 << 14 && kCrR == 1 << 14, "the vector path multiplies these by a shift");
// The vector path computes exactly the values of these.
inline int ChromaCb(int b, int g, int r) { return ycbcr::Cb(b, g, r); }
inline int ChromaCr(int b, int g, int r) { return ycbcr::Cr(b, g, r); }
inline int Luma(int b, int g, int r) { return ycbcr::Luma(b, g, r); }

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
  box_ = {params_.cb_min,
          params_.cb_max,
          params_.cr_min,
          params_.cr_max,
          params_.cr_min - params_.bright_extension,
          params_.bright_luma};
}

void SkinSegmenter::SetAdaptiveModel() {
  // The learned box: mean ± sigma standard deviations on each axis, kept within the
  // static box grown by the margin so a bad update cannot take over the background.
  const double m = params_.adaptive_margin, k = params_.adaptive_sigma;
  const double cb_half = k * std::sqrt(variance_[0]), cr_half = k * std::sqrt(variance_[1]);
  auto bound = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 255.0))); };
  const int cr_min = bound(std::max(mean_[1] - cr_half, params_.cr_min - m));
  box_ = {bound(std::max(mean_[0] - cb_half, params_.cb_min - m)),
          bound(std::min(mean_[0] + cb_half, params_.cb_max + m)),
          cr_min,
          bound(std::min(mean_[1] + cr_half, params_.cr_max + m)),
          cr_min - params_.bright_extension,
          params_.bright_luma};
}

void SkinSegmenter::Classify(const cv::Mat& bgr, const Box& box, cv::Mat* mask) {
  mask->create(bgr.size(), CV_8UC1);
  const int rows = bgr.rows, cols = bgr.cols;
  // The bright-skin bound needs the luminance too: the scalar path only.
  const bool bright = box.bright_cr_min < box.cr_min;
  for (int y = 0; y < rows; ++y) {
    const uint8_t* in = bgr.ptr<uint8_t>(y);
    uint8_t* out = mask->ptr<uint8_t>(y);
    const int done = bright ? 0 : ClassifyRowSimd(in, cols, box, out);
    for (int x = done; x < cols; ++x) {
      const int cb = ChromaCb(in[3 * x], in[3 * x + 1], in[3 * x + 2]);
      const int cr = ChromaCr(in[3 * x], in[3 * x + 1], in[3 * x + 2]);
      const int lo = bright && Luma(in[3 * x], in[3 * x + 1], in[3 * x + 2]) >= box.bright_luma
                         ? box.bright_cr_min
                         : box.cr_min;
      out[x] = (cb >= box.cb_min && cb <= box.cb_max && cr >= lo && cr <= box.cr_max) ? 255 : 0;
    }
    if (!box.table) continue;
    for (int x = 0; x < cols; ++x)
      if (out[x]) {
        const uint8_t* p = in + 3 * x;
        out[x] = box.table->at<uint8_t>(ChromaCb(p[0], p[1], p[2]), ChromaCr(p[0], p[1], p[2]));
      }
  }
}

int SkinSegmenter::ClassifyRowSimd(const uint8_t* in, int cols, const Box& box, uint8_t* out) {
#if CV_SIMD128
  // ChromaCb/ChromaCr 16 pixels at a time: pairs of 16-bit channels times pairs of
  // coefficients summed into 32-bit lanes (v_dotprod), the 0.5 term as a shift.
  const cv::v_int16x8 cb_rg = cv::v_int16x8(kCbR, kCbG, kCbR, kCbG, kCbR, kCbG, kCbR, kCbG);
  const cv::v_int16x8 cr_gb = cv::v_int16x8(kCrG, kCrB, kCrG, kCrB, kCrG, kCrB, kCrG, kCrB);
  const cv::v_int32x4 offset = cv::v_setall_s32(kOffset);
  const cv::v_int16x8 cb_lo = cv::v_setall_s16(static_cast<int16_t>(box.cb_min)),
                      cb_hi = cv::v_setall_s16(static_cast<int16_t>(box.cb_max)),
                      cr_lo = cv::v_setall_s16(static_cast<int16_t>(box.cr_min)),
                      cr_hi = cv::v_setall_s16(static_cast<int16_t>(box.cr_max));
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
    return cv::v_reinterpret_as_u16((cb >= cb_lo) & (cb <= cb_hi) & (cr >= cr_lo) & (cr <= cr_hi));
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
  (void)in, (void)cols, (void)box, (void)out;
  return 0;
#endif
}

void SkinSegmenter::CleanUp(int frame_rows, cv::Mat* mask, cv::Mat* scratch) {
  if (kernel_rows_ != frame_rows) {
    const double scale = FrameScale(frame_rows);
    open_kernel_ = SquareKernel(params_.open_radius * scale);
    close_kernel_ = SquareKernel(params_.close_radius * scale);
    kernel_rows_ = frame_rows;
  }
  // The kernels are (2r+1)-squares; the opening and closing run without OpenCV's filter
  // engines, which allocate on every call (scratch holds the pass along rows).
  SquareOpen(open_kernel_.rows / 2, mask, scratch);
  SquareClose(close_kernel_.rows / 2, mask, scratch);
}

void SkinSegmenter::Segment(const cv::Mat& bgr, const Box& box, cv::Mat* mask) {
  CV_Assert(bgr.type() == CV_8UC3);
  Classify(bgr, box, mask);
  CleanUp(bgr.rows, mask, &scratch_);
}

void SkinSegmenter::CutEdges(const cv::Mat& bgr, const cv::Rect& area, cv::Mat* mask,
                             double scale) {
  CV_Assert(bgr.type() == CV_8UC3 && mask->size() == bgr.size());
  const cv::Rect roi = area & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (roi.empty()) return;
  cv::cvtColor(bgr(roi), luma_, cv::COLOR_BGR2GRAY);
  cv::Canny(luma_, edges_, scale * params_.edge_low, scale * params_.edge_high, 3, true);
  // The skin on either side is traced 8-connected: a diagonal step of the edge would let
  // it through, so each step gets the pixel that makes the line 4-connected.
  for (int y = 0; y + 1 < edges_.rows; ++y) {
    uint8_t* top = edges_.ptr<uint8_t>(y);
    const uint8_t* below = edges_.ptr<uint8_t>(y + 1);
    for (int x = 0; x + 1 < edges_.cols; ++x) {
      if (top[x] && below[x + 1] && !top[x + 1] && !below[x]) top[x + 1] = 255;
      if (top[x + 1] && below[x] && !top[x] && !below[x + 1]) top[x] = 255;
    }
  }
  if (params_.edge_width > 0) SquareDilate(params_.edge_width, &edges_, &scratch_);
  cv::Mat part = (*mask)(roi);
  cv::subtract(part, edges_, part);
}

void SkinSegmenter::UseTable(const cv::Mat* table, cv::Vec4i bounds) {
  CV_Assert(!table || (table->type() == CV_8UC1 && table->rows == 256 && table->cols == 256));
  table_ = table;
  table_bounds_ = bounds;
}

SkinSegmenter::Box SkinSegmenter::SegmentBox() const {
  if (!table_) return box_;
  // The table knows the bright and pale levels it has seen: no bright bound beside it.
  const cv::Vec4i& b = table_bounds_;
  return {b[0], b[1], b[2], b[3], b[2], box_.bright_luma, table_};
}

void SkinSegmenter::Process(const cv::Mat& bgr, cv::Mat* mask) {
  Box box = SegmentBox();
  if (bright_gated()) box.bright_cr_min = box.cr_min;  // until a pale hand is seen
  Segment(bgr, box, mask);
}

void SkinSegmenter::ProcessBright(const cv::Mat& bgr, cv::Mat* mask) {
  Segment(bgr, SegmentBox(), mask);
}

SkinSegmenter::RegionChroma SkinSegmenter::MeasureRegion(const cv::Mat& bgr, const cv::Mat& region,
                                                         cv::Point offset) const {
  CV_Assert(bgr.type() == CV_8UC3 && region.type() == CV_8UC1);
  // How much of the hand sits at the box's lower Cr edge.
  const int edge = box_.cr_min + params_.pale_band;
  RegionChroma measured{0, 0, 0, 0};
  // The region's margin may lie outside the frame; its pixels are all 0.
  for (int y = std::max(0, -offset.y); y < std::min(region.rows, bgr.rows - offset.y); ++y) {
    const uint8_t* r = region.ptr<uint8_t>(y);
    const uint8_t* row = bgr.ptr<uint8_t>(y + offset.y);
    for (int x = std::max(0, -offset.x); x < std::min(region.cols, bgr.cols - offset.x); ++x) {
      if (!r[x]) continue;
      const uint8_t* in = row + 3 * (x + offset.x);
      const bool at_edge = ChromaCr(in[0], in[1], in[2]) < edge;
      const int luma = Luma(in[0], in[1], in[2]);
      ++measured.pixels;
      measured.at_edge += at_edge;
      measured.bright_at_edge += at_edge && luma >= box_.bright_luma;
      measured.luma_sum += luma;
    }
  }
  return measured;
}

double SkinSegmenter::BrightEdgeShare(const cv::Mat& bgr, const cv::Mat& region,
                                      cv::Point offset) const {
  const RegionChroma measured = MeasureRegion(bgr, region, offset);
  return measured.pixels == 0 ? 0.0
                              : static_cast<double>(measured.bright_at_edge) / measured.pixels;
}

bool SkinSegmenter::GrowPaleHand(const cv::Mat& bgr, const cv::Mat& region, cv::Point offset,
                                 cv::Point seed, cv::Rect reach, int near, cv::Mat* mask) {
  CV_Assert(bgr.type() == CV_8UC3 && region.type() == CV_8UC1 && mask->size() == bgr.size());
  if (params_.pale_extension == 0 || box_.cr_min == 0) return false;
  const RegionChroma hand = MeasureRegion(bgr, region, offset);
  if (hand.pixels == 0 || hand.at_edge < params_.pale_fraction * hand.pixels) return false;

  // The lowered box near the hand, cleaned up as the whole frame was.
  reach &= cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (!reach.contains(seed)) return false;
  // Below the box only where lit: pale skin loses its chrominance toward the light's white
  // where it is bright, while the shadows between fingers held together are dark.
  const int cr_low = std::max(0, box_.cr_min - params_.pale_extension);
  const double min_luma = params_.pale_min_luma * hand.luma_sum / hand.pixels;
  cv::Mat grown = GrowView(&pale_storage_, reach.height, reach.width, CV_8UC1);
  cv::Mat scratch = GrowView(&pale_scratch_storage_, reach.height, reach.width, CV_8UC1);
  for (int y = 0; y < reach.height; ++y) {
    const uint8_t* in = bgr.ptr<uint8_t>(y + reach.y) + 3 * reach.x;
    uint8_t* out = grown.ptr<uint8_t>(y);
    for (int x = 0; x < reach.width; ++x, in += 3) {
      const int cb = ChromaCb(in[0], in[1], in[2]), cr = ChromaCr(in[0], in[1], in[2]);
      const bool chroma = cb >= box_.cb_min && cb <= box_.cb_max && cr <= box_.cr_max;
      const bool lit_below = cr >= cr_low && Luma(in[0], in[1], in[2]) >= min_luma;
      out[x] = chroma && (cr >= box_.cr_min || lit_below) ? 255 : 0;
    }
  }
  CleanUp(bgr.rows, &grown, &scratch);
  // Within `near` px of the region (a square dilation of it): the lit side of a finger,
  // not what lies beyond the hand.
  cv::Mat close_by = GrowView(&pale_near_storage_, reach.height, reach.width, CV_8UC1);
  for (int y = 0; y < reach.height; ++y) {
    uint8_t* out = close_by.ptr<uint8_t>(y);
    const int ry = y + reach.y - offset.y;
    for (int x = 0; x < reach.width; ++x) {
      const int rx = x + reach.x - offset.x;
      out[x] = ry >= 0 && ry < region.rows && rx >= 0 && rx < region.cols
                   ? region.at<uint8_t>(ry, rx)
                   : 0;
    }
  }
  SquareDilate(near, &close_by, &scratch);

  // Keep what the hand reaches through lowered-box pixels (8-connected): the rest of the
  // lowered box near the hand is background that only happens to be close in colour.
  const cv::Point start = seed - reach.tl();
  if (!grown.at<uint8_t>(start)) return false;
  constexpr uint8_t kReached = 128;
  const int cols = reach.width, rows = reach.height;
  flood_.clear();
  flood_.push_back(start.y * cols + start.x);
  grown.at<uint8_t>(start) = kReached;
  while (!flood_.empty()) {
    const int p = flood_.back();
    flood_.pop_back();
    const int py = p / cols, px = p % cols;
    for (int y = std::max(0, py - 1); y <= std::min(rows - 1, py + 1); ++y) {
      uint8_t* row = grown.ptr<uint8_t>(y);
      const uint8_t* allowed = close_by.ptr<uint8_t>(y);
      for (int x = std::max(0, px - 1); x <= std::min(cols - 1, px + 1); ++x) {
        if (row[x] != 255 || !allowed[x]) continue;
        row[x] = kReached;
        flood_.push_back(y * cols + x);
      }
    }
  }
  bool added = false;
  for (int y = 0; y < rows; ++y) {
    const uint8_t* g = grown.ptr<uint8_t>(y);
    uint8_t* m = mask->ptr<uint8_t>(y + reach.y) + reach.x;
    for (int x = 0; x < cols; ++x) {
      if (g[x] != kReached || m[x]) continue;
      m[x] = 255;
      added = true;
    }
  }
  return added;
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
