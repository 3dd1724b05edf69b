#include "io/frame_convert.h"

#include <array>
#include <bit>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"

namespace handar {
namespace {

// Checks the geometry of an uncompressed frame against its buffer; returns the row stride.
size_t CheckRawLayout(std::span<const uint8_t> data, const FrameLayout& layout,
                      size_t bytes_per_pixel) {
  const std::string name = PixelFormatName(layout.format);
  if (layout.width < 1 || layout.height < 1 || layout.width > kMaxFrameSide ||
      layout.height > kMaxFrameSide)
    throw InputError(name + " frame: size " + std::to_string(layout.width) + "x" +
                     std::to_string(layout.height) + " is out of range (1.." +
                     std::to_string(kMaxFrameSide) + " per side)");
  const size_t packed = static_cast<size_t>(layout.width) * bytes_per_pixel;
  const size_t stride = layout.bytes_per_line == 0 ? packed : layout.bytes_per_line;
  if (stride < packed || stride > packed + 4096)
    throw InputError(name + " frame: " + std::to_string(stride) + " bytes per line for " +
                     std::to_string(layout.width) + " pixels (needs " + std::to_string(packed) +
                     ")");
  const size_t required = stride * static_cast<size_t>(layout.height);
  if (data.size() != required)
    throw InputError(name + " frame of " + std::to_string(data.size()) + " bytes is " +
                     (data.size() < required ? "short" : "oversized") + ": " +
                     std::to_string(layout.width) + "x" + std::to_string(layout.height) +
                     " needs " + std::to_string(required));
  return stride;
}

// A read-only cv::Mat header over the caller's bytes (OpenCV's constructor is not const).
cv::Mat WrapRows(std::span<const uint8_t> data, const FrameLayout& layout, int type,
                 size_t stride) {
  return cv::Mat(layout.height, layout.width, type, const_cast<uint8_t*>(data.data()), stride);
}

// The standard Huffman tables of JPEG Annex K.3 (K.3.3.1 DC, K.3.3.2 AC): for each, the
// number of codes of each length 1..16, then the symbols in code order.
constexpr uint8_t kDcLuminanceCounts[16] = {0, 1, 5, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0, 0, 0};
constexpr uint8_t kDcChrominanceCounts[16] = {0, 3, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0};
constexpr uint8_t kDcSymbols[12] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
constexpr uint8_t kAcLuminanceCounts[16] = {0, 2, 1, 3, 3, 2, 4, 3, 5, 5, 4, 4, 0, 0, 1, 0x7d};
constexpr uint8_t kAcLuminanceSymbols[162] = {
    0x01, 0x02, 0x03, 0x00, 0x04, 0x11, 0x05, 0x12, 0x21, 0x31, 0x41, 0x06, 0x13, 0x51, 0x61,
    0x07, 0x22, 0x71, 0x14, 0x32, 0x81, 0x91, 0xa1, 0x08, 0x23, 0x42, 0xb1, 0xc1, 0x15, 0x52,
    0xd1, 0xf0, 0x24, 0x33, 0x62, 0x72, 0x82, 0x09, 0x0a, 0x16, 0x17, 0x18, 0x19, 0x1a, 0x25,
    0x26, 0x27, 0x28, 0x29, 0x2a, 0x34, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44, 0x45,
    0x46, 0x47, 0x48, 0x49, 0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63, 0x64,
    0x65, 0x66, 0x67, 0x68, 0x69, 0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a, 0x83,
    0x84, 0x85, 0x86, 0x87, 0x88, 0x89, 0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97, 0x98, 0x99,
    0x9a, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7, 0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4, 0xb5, 0xb6,
    0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xca, 0xd2, 0xd3,
    0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda, 0xe1, 0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7, 0xe8,
    0xe9, 0xea, 0xf1, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8, 0xf9, 0xfa};
constexpr uint8_t kAcChrominanceCounts[16] = {0, 2, 1, 2, 4, 4, 3, 4, 7, 5, 4, 4, 0, 1, 2, 0x77};
constexpr uint8_t kAcChrominanceSymbols[162] = {
    0x00, 0x01, 0x02, 0x03, 0x11, 0x04, 0x05, 0x21, 0x31, 0x06, 0x12, 0x41, 0x51, 0x07, 0x61,
    0x71, 0x13, 0x22, 0x32, 0x81, 0x08, 0x14, 0x42, 0x91, 0xa1, 0xb1, 0xc1, 0x09, 0x23, 0x33,
    0x52, 0xf0, 0x15, 0x62, 0x72, 0xd1, 0x0a, 0x16, 0x24, 0x34, 0xe1, 0x25, 0xf1, 0x17, 0x18,
    0x19, 0x1a, 0x26, 0x27, 0x28, 0x29, 0x2a, 0x35, 0x36, 0x37, 0x38, 0x39, 0x3a, 0x43, 0x44,
    0x45, 0x46, 0x47, 0x48, 0x49, 0x4a, 0x53, 0x54, 0x55, 0x56, 0x57, 0x58, 0x59, 0x5a, 0x63,
    0x64, 0x65, 0x66, 0x67, 0x68, 0x69, 0x6a, 0x73, 0x74, 0x75, 0x76, 0x77, 0x78, 0x79, 0x7a,
    0x82, 0x83, 0x84, 0x85, 0x86, 0x87, 0x88, 0x89, 0x8a, 0x92, 0x93, 0x94, 0x95, 0x96, 0x97,
    0x98, 0x99, 0x9a, 0xa2, 0xa3, 0xa4, 0xa5, 0xa6, 0xa7, 0xa8, 0xa9, 0xaa, 0xb2, 0xb3, 0xb4,
    0xb5, 0xb6, 0xb7, 0xb8, 0xb9, 0xba, 0xc2, 0xc3, 0xc4, 0xc5, 0xc6, 0xc7, 0xc8, 0xc9, 0xca,
    0xd2, 0xd3, 0xd4, 0xd5, 0xd6, 0xd7, 0xd8, 0xd9, 0xda, 0xe2, 0xe3, 0xe4, 0xe5, 0xe6, 0xe7,
    0xe8, 0xe9, 0xea, 0xf2, 0xf3, 0xf4, 0xf5, 0xf6, 0xf7, 0xf8, 0xf9, 0xfa};

// One DHT segment holding all four tables: marker, length, then per table its class/id
// byte (0x00 DC 0, 0x10 AC 0, 0x01 DC 1, 0x11 AC 1), counts and symbols.
constexpr size_t kDhtSize = 4 + 4 * (1 + 16) + 2 * 12 + 2 * 162;

std::array<uint8_t, kDhtSize> BuildDhtSegment() {
  std::array<uint8_t, kDhtSize> segment{};
  size_t n = 0;
  const auto put = [&](const uint8_t* bytes, size_t count) {
    std::memcpy(segment.data() + n, bytes, count);
    n += count;
  };
  const uint8_t head[4] = {0xFF, 0xC4, (kDhtSize - 2) >> 8, (kDhtSize - 2) & 0xFF};
  put(head, 4);
  const auto table = [&](uint8_t class_id, const uint8_t* counts, const uint8_t* symbols,
                         size_t symbol_count) {
    put(&class_id, 1);
    put(counts, 16);
    put(symbols, symbol_count);
  };
  table(0x00, kDcLuminanceCounts, kDcSymbols, 12);
  table(0x10, kAcLuminanceCounts, kAcLuminanceSymbols, 162);
  table(0x01, kDcChrominanceCounts, kDcSymbols, 12);
  table(0x11, kAcChrominanceCounts, kAcChrominanceSymbols, 162);
  return segment;
}

const std::array<uint8_t, kDhtSize> kDhtSegment = BuildDhtSegment();

// What the marker walk over a JPEG header finds.
struct JpegHeader {
  size_t start_of_scan = 0;  // offset of the SOS marker's FF
  bool has_huffman_tables = false;
  int width = 0, height = 0;  // from the frame header (SOF)
};

[[noreturn]] void BadJpeg(const std::string& why) { throw InputError("MJPEG frame: " + why); }

// Walks the marker segments from SOI to SOS. Checks lengths against the buffer so a
// corrupt frame never reads past its end, and that image data ends with EOI.
JpegHeader ParseJpegHeader(std::span<const uint8_t> jpeg) {
  if (jpeg.size() < 4 || jpeg[0] != 0xFF || jpeg[1] != 0xD8)
    BadJpeg("no JPEG start-of-image marker (" + std::to_string(jpeg.size()) + " bytes)");
  JpegHeader header;
  bool has_frame_header = false;
  size_t pos = 2;
  while (true) {
    if (pos >= jpeg.size() || jpeg[pos] != 0xFF) BadJpeg("corrupt header (no marker where due)");
    const size_t marker_pos = pos;
    while (pos < jpeg.size() && jpeg[pos] == 0xFF) ++pos;  // fill bytes
    if (pos >= jpeg.size()) BadJpeg("truncated header");
    const uint8_t marker = jpeg[pos++];
    if (marker == 0xD9) BadJpeg("end of image before any image data");
    if (marker == 0xD8 || marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;
    if (pos + 2 > jpeg.size()) BadJpeg("truncated header");
    const size_t length = (size_t{jpeg[pos]} << 8) | jpeg[pos + 1];
    if (length < 2 || pos + length > jpeg.size()) BadJpeg("truncated or corrupt header segment");
    if (marker == 0xDA) {
      header.start_of_scan = marker_pos;
      break;
    }
    if (marker == 0xC4) header.has_huffman_tables = true;
    const bool frame_header =
        marker >= 0xC0 && marker <= 0xCF && marker != 0xC4 && marker != 0xC8 && marker != 0xCC;
    if (frame_header) {
      if (length < 8) BadJpeg("corrupt frame header");
      header.height = (jpeg[pos + 3] << 8) | jpeg[pos + 4];
      header.width = (jpeg[pos + 5] << 8) | jpeg[pos + 6];
      has_frame_header = true;
    }
    pos += length;
  }
  if (!has_frame_header) BadJpeg("no frame header before the image data");
  // Cameras may pad a frame after EOI; any EOI after the scan header will do.
  bool has_end = false;
  for (size_t i = jpeg.size() - 1; i > header.start_of_scan + 1 && !has_end; --i)
    has_end = jpeg[i] == 0xD9 && jpeg[i - 1] == 0xFF;
  if (!has_end) BadJpeg("truncated (no end-of-image marker)");
  return header;
}

}  // namespace

std::string PixelFormatName(PixelFormat format) {
  switch (format) {
    case PixelFormat::kYuyv:
      return "YUYV";
    case PixelFormat::kMjpeg:
      return "MJPEG";
    case PixelFormat::kY16:
      return "Y16";
    case PixelFormat::kGrey:
      return "GREY";
  }
  return "unknown";
}

void YuyvToBgr(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* bgr) {
  if (layout.width % 2 != 0)
    throw InputError("YUYV frame: width " + std::to_string(layout.width) +
                     " is odd (pixels come in pairs)");
  const size_t stride = CheckRawLayout(data, layout, 2);
  // OpenCV's YUY2 conversion is the BT.601 limited-range one (tests check known pixels).
  cv::cvtColor(WrapRows(data, layout, CV_8UC2, stride), *bgr, cv::COLOR_YUV2BGR_YUY2);
}

void GreyToBgr(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* bgr) {
  const size_t stride = CheckRawLayout(data, layout, 1);
  cv::cvtColor(WrapRows(data, layout, CV_8UC1, stride), *bgr, cv::COLOR_GRAY2BGR);
}

void Y16ToMat(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* y16) {
  const size_t stride = CheckRawLayout(data, layout, 2);
  y16->create(layout.height, layout.width, CV_16UC1);
  for (int y = 0; y < layout.height; ++y) {
    const uint8_t* in = data.data() + stride * static_cast<size_t>(y);
    uint16_t* out = y16->ptr<uint16_t>(y);
    if constexpr (std::endian::native == std::endian::little) {
      std::memcpy(out, in, static_cast<size_t>(layout.width) * 2);
    } else {
      for (int x = 0; x < layout.width; ++x)
        out[x] = static_cast<uint16_t>(in[2 * x] | (in[2 * x + 1] << 8));
    }
  }
}

std::span<const uint8_t> StandardHuffmanTableSegment() { return kDhtSegment; }

bool InsertStandardHuffmanTables(std::span<const uint8_t> jpeg, std::vector<uint8_t>* out) {
  const JpegHeader header = ParseJpegHeader(jpeg);
  if (header.has_huffman_tables) return false;
  out->resize(jpeg.size() + kDhtSegment.size());
  std::memcpy(out->data(), jpeg.data(), header.start_of_scan);
  std::memcpy(out->data() + header.start_of_scan, kDhtSegment.data(), kDhtSegment.size());
  std::memcpy(out->data() + header.start_of_scan + kDhtSegment.size(),
              jpeg.data() + header.start_of_scan, jpeg.size() - header.start_of_scan);
  return true;
}

void MjpegToBgr(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* bgr,
                std::vector<uint8_t>* scratch) {
  const JpegHeader header = ParseJpegHeader(data);
  if (header.width < 1 || header.height < 1 || header.width > kMaxFrameSide ||
      header.height > kMaxFrameSide)
    BadJpeg("image size " + std::to_string(header.width) + "x" + std::to_string(header.height) +
            " is out of range");
  // Even a flat grey image costs a few bits per 8x8 block; a stream far smaller than its
  // claimed size is damaged, and decoding it would only allocate a huge blank image.
  const size_t pixels = size_t(header.width) * size_t(header.height);
  if (data.size() < pixels / 4096)
    BadJpeg(std::to_string(data.size()) + " bytes are too few for a " +
            std::to_string(header.width) + "x" + std::to_string(header.height) + " image");
  if ((layout.width != 0 && header.width != layout.width) ||
      (layout.height != 0 && header.height != layout.height))
    BadJpeg("image is " + std::to_string(header.width) + "x" + std::to_string(header.height) +
            ", the stream was set up for " + std::to_string(layout.width) + "x" +
            std::to_string(layout.height));
  std::span<const uint8_t> stream = data;
  if (!header.has_huffman_tables) {
    InsertStandardHuffmanTables(data, scratch);
    stream = *scratch;
  }
  if (stream.size() > size_t{1} << 30) BadJpeg("frame of more than 1 GiB");
  const cv::Mat encoded(1, static_cast<int>(stream.size()), CV_8UC1,
                        const_cast<uint8_t*>(stream.data()));
  bool decoded = false;
  try {
    cv::imdecode(encoded, cv::IMREAD_COLOR, bgr);
    decoded = !bgr->empty();
  } catch (const cv::Exception&) {
    decoded = false;
  }
  if (!decoded) BadJpeg("JPEG data could not be decoded");
  if (bgr->cols != header.width || bgr->rows != header.height || bgr->type() != CV_8UC3)
    BadJpeg("decoded image does not match its header");
}

void ConvertFrame(std::span<const uint8_t> data, const FrameLayout& layout, cv::Mat* out,
                  std::vector<uint8_t>* scratch) {
  switch (layout.format) {
    case PixelFormat::kYuyv:
      return YuyvToBgr(data, layout, out);
    case PixelFormat::kMjpeg:
      return MjpegToBgr(data, layout, out, scratch);
    case PixelFormat::kY16:
      return Y16ToMat(data, layout, out);
    case PixelFormat::kGrey:
      return GreyToBgr(data, layout, out);
  }
}

}  // namespace handar
