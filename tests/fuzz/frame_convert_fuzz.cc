// V4L2 buffers on arbitrary bytes: a 6-byte header chooses the layout (format, width,
// height little-endian 16-bit, extra bytes per line), the rest is the buffer.
#include "fuzz_target.h"
#include "io/frame_convert.h"

HANDAR_FUZZ_TARGET(frame_convert) {
  if (data.size() < 6) return;
  handar::FrameLayout layout;
  static const handar::PixelFormat formats[] = {
      handar::PixelFormat::kYuyv, handar::PixelFormat::kMjpeg, handar::PixelFormat::kY16,
      handar::PixelFormat::kGrey};
  layout.format = formats[data[0] % 4];
  layout.width = data[1] | data[2] << 8;
  layout.height = data[3] | data[4] << 8;
  const int bytes_per_pixel = layout.format == handar::PixelFormat::kGrey ? 1 : 2;
  layout.bytes_per_line =
      data[5] == 0 ? 0 : static_cast<size_t>(layout.width) * bytes_per_pixel + data[5] - 1;
  static cv::Mat out;
  static std::vector<uint8_t> scratch;
  handar::fuzz::ExpectAcceptedOrInputError(
      [&] { handar::ConvertFrame(data.subspan(6), layout, &out, &scratch); });
}
