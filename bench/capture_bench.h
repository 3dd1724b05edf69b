// Frame-conversion benchmarks (the per-frame cost of a camera, before any vision stage),
// registered with Google Benchmark for bench/ and `handar bench`: a 640x480 YUYV frame to
// BGR, and a 640x480 MJPEG frame decoded, as sent with and without Huffman tables.
#pragma once

namespace handar {

// Registers capture_yuyv_to_bgr/640x480, capture_mjpeg_decode/640x480 and
// capture_mjpeg_no_dht/640x480, each run `repetitions` times.
void RegisterCaptureBenchmarks(int repetitions);

}  // namespace handar
