// Eq. 1 of 004 (YCbCr with the +128 offset) in 17.15 fixed point, shared by the skin
// segmenter's scalar and vector paths and the still background model. Each chrominance
// set sums to 0 so grey stays at 128 (-0.16874 -> -5529/32768 ...), with the offset and
// rounding in one constant: within 0.02 of a level of eq. 1 in real numbers.
#pragma once

namespace handar::ycbcr {

inline constexpr int kFix = 15;
inline constexpr int kCbR = -5529, kCbG = -10855, kCbB = 16384;
inline constexpr int kCrR = 16384, kCrG = -13720, kCrB = -2664;
inline constexpr int kYR = 9798, kYG = 19234, kYB = 3736;
inline constexpr int kOffset = (128 << kFix) + (1 << (kFix - 1));
static_assert(kCbR + kCbG + kCbB == 0 && kCrR + kCrG + kCrB == 0, "grey must map to 128");
static_assert(kYR + kYG + kYB == 1 << kFix, "white must map to 255");

// `shift` extra bits: the inputs are sums of 2^shift pixels (a 2x2 mean is shift 2).
inline int Cb(int b, int g, int r, int shift = 0) {
  return (kCbR * r + kCbG * g + kCbB * b + (kOffset << shift)) >> (kFix + shift);
}
inline int Cr(int b, int g, int r, int shift = 0) {
  return (kCrR * r + kCrG * g + kCrB * b + (kOffset << shift)) >> (kFix + shift);
}
inline int Luma(int b, int g, int r, int shift = 0) {
  return (kYR * r + kYG * g + kYB * b + ((1 << (kFix - 1)) << shift)) >> (kFix + shift);
}

}  // namespace handar::ycbcr
