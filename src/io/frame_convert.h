// Camera frames as the kernel hands them over (V4L2 buffers) turned into the images the
// stages read: pure functions of a byte buffer and its layout, so they can be tested and
// fuzzed without a camera. Every way a buffer can be wrong (too short, too long, sizes
// that do not fit the format, a JPEG that is not one) is an InputError, never a crash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

namespace handar {

// The pixel formats handar converts (V4L2 fourccs YUYV, MJPG, Y16, GREY).
enum class PixelFormat { kYuyv, kMjpeg, kY16, kGrey };

// "YUYV", "MJPEG", "Y16", "GREY".
std::string PixelFormatName(PixelFormat format);

// A frame's geometry as negotiated with the driver. bytes_per_line 0 means tightly packed
// rows; for MJPEG it is ignored and width/height (when non-zero) are what the decoded
// image must measure.
struct FrameLayout {
  PixelFormat format = PixelFormat::kYuyv;
  int width = 0;
  int height = 0;
  size_t bytes_per_line = 0;
};

// Largest side accepted, so that a corrupt layout cannot ask for a gigantic image.
inline constexpr int kMaxFrameSide = 16384;

// Packed YUYV (YUY2) 4:2:2, byte order Y0 U Y1 V, BT.601 limited range (Y 16-235,
// chroma 16-240, as UVC cameras send; luma below 16 is black) -> CV_8UC3 BGR. The width
// must be even.
void YuyvToBgr(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* bgr);

// 8-bit grey -> CV_8UC3 BGR (the grey level in every channel).
void GreyToBgr(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* bgr);

// 16-bit little-endian grey -> CV_16UC1, values unchanged (centikelvin from a Lepton in
// TLinear mode).
void Y16ToMat(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* y16);

// One Motion-JPEG frame -> CV_8UC3 BGR. Many UVC webcams leave the Huffman tables out of
// every frame (the format fixes them); the standard tables are inserted before decoding
// then. `scratch` holds the patched stream between calls (no allocation once grown).
void MjpegToBgr(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* bgr,
                std::vector<uint8_t>* scratch);

// Dispatches on layout.format: BGR for YUYV, MJPEG and GREY, CV_16UC1 for Y16.
void ConvertFrame(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* out,
                  std::vector<uint8_t>* scratch);

// The JPEG stream with the standard Huffman tables (JPEG spec, Annex K.3) inserted before
// the start of scan when the header has none; returns false (and leaves `out` alone) when
// the stream already has them. Throws InputError when the header is not a JPEG header.
bool InsertStandardHuffmanTables(std::span<const uint8_t> jpeg, std::vector<uint8_t>* out);

// The standard DHT segment itself (marker FF C4 included), as inserted above.
std::span<const uint8_t> StandardHuffmanTableSegment();

}  // namespace handar
