#include "bench/capture_bench.h"

#include <benchmark/benchmark.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/paths.h"
#include "io/frame_convert.h"

namespace handar {
namespace {

// The room photo at 640x480: camera-like content for the JPEG encoder.
cv::Mat Photo() {
  cv::Mat photo = cv::imread(DataPath("assets/backgrounds/building.jpg"));
  if (photo.empty()) throw std::runtime_error("bench: assets/backgrounds/building.jpg missing");
  cv::resize(photo, photo, {640, 480}, 0, 0, cv::INTER_AREA);
  return photo;
}

// BGR to YUYV, BT.601 limited range, chroma averaged over each pixel pair.
std::vector<uint8_t> ToYuyv(const cv::Mat& bgr) {
  std::vector<uint8_t> yuyv(bgr.total() * 2);
  size_t n = 0;
  for (int y = 0; y < bgr.rows; ++y)
    for (int x = 0; x + 1 < bgr.cols; x += 2) {
      double u = 0, v = 0, luma[2];
      for (int k = 0; k < 2; ++k) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x + k);
        const double b = p[0], g = p[1], r = p[2];
        luma[k] = 16 + 0.257 * r + 0.504 * g + 0.098 * b;
        u += (128 - 0.148 * r - 0.291 * g + 0.439 * b) / 2;
        v += (128 + 0.439 * r - 0.368 * g - 0.071 * b) / 2;
      }
      yuyv[n++] = cv::saturate_cast<uint8_t>(luma[0]);
      yuyv[n++] = cv::saturate_cast<uint8_t>(u);
      yuyv[n++] = cv::saturate_cast<uint8_t>(luma[1]);
      yuyv[n++] = cv::saturate_cast<uint8_t>(v);
    }
  return yuyv;
}

// The JPEG with its DHT segments dropped, as many UVC webcams send MJPEG.
std::vector<uint8_t> WithoutHuffmanTables(std::vector<uint8_t> jpeg) {
  for (size_t pos = 2; pos + 4 < jpeg.size() && jpeg[pos + 1] != 0xDA;) {
    const size_t size = 2 + ((jpeg[pos + 2] << 8) | jpeg[pos + 3]);
    if (jpeg[pos + 1] == 0xC4)
      jpeg.erase(jpeg.begin() + pos, jpeg.begin() + pos + size);
    else
      pos += size;
  }
  return jpeg;
}

void ConvertBench(benchmark::State& state, PixelFormat format, bool strip_tables) {
  const cv::Mat photo = Photo();
  std::vector<uint8_t> data;
  if (format == PixelFormat::kYuyv) {
    data = ToYuyv(photo);
  } else {
    cv::imencode(".jpg", photo, data, {cv::IMWRITE_JPEG_QUALITY, 80});
    if (strip_tables) data = WithoutHuffmanTables(std::move(data));
  }
  const FrameLayout layout{format, photo.cols, photo.rows};
  cv::Mat bgr;
  std::vector<uint8_t> scratch;
  for (auto _ : state) {
    ConvertFrame(data, layout, &bgr, &scratch);
    benchmark::DoNotOptimize(bgr.data);
  }
  state.counters["bytes"] = static_cast<double>(data.size());
}

}  // namespace

void RegisterCaptureBenchmarks(int repetitions) {
  cv::setNumThreads(1);
  const struct {
    const char* name;
    PixelFormat format;
    bool strip;
  } cases[] = {{"capture_yuyv_to_bgr/640x480", PixelFormat::kYuyv, false},
               {"capture_mjpeg_decode/640x480", PixelFormat::kMjpeg, false},
               {"capture_mjpeg_no_dht/640x480", PixelFormat::kMjpeg, true}};
  for (const auto& c : cases) {
    const PixelFormat format = c.format;
    const bool strip = c.strip;
    benchmark::RegisterBenchmark(
        c.name, [format, strip](benchmark::State& st) { ConvertBench(st, format, strip); })
        ->Unit(benchmark::kMillisecond)
        ->Repetitions(repetitions)
        ->ReportAggregatesOnly(true)
        ->MinTime(0.2);
  }
}

}  // namespace handar
