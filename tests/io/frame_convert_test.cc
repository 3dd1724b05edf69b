// Frame converters: hand-computed pixels, an independent BT.601 reference, JPEG streams
// with and without Huffman tables, and every malformed buffer an InputError.
#include "io/frame_convert.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "core/errors.h"

namespace handar {
namespace {

using Bytes = std::vector<uint8_t>;

// BT.601 limited range, in double precision, straight from the standard's equations:
// R = 1.164 (Y-16) + 1.596 (V-128), G = 1.164 (Y-16) - 0.392 (U-128) - 0.813 (V-128),
// B = 1.164 (Y-16) + 2.017 (U-128), clamped to 0..255. Luma below 16 (footroom) is black.
cv::Vec3d Bt601ToBgr(int y, int u, int v) {
  const double c = 1.164 * std::max(0, y - 16), d = u - 128.0, e = v - 128.0;
  const auto clamp = [](double x) { return std::min(255.0, std::max(0.0, x)); };
  return {clamp(c + 2.017 * d), clamp(c - 0.392 * d - 0.813 * e), clamp(c + 1.596 * e)};
}

// Largest channel difference between the converted image and the reference formula.
double MaxErrorAgainstBt601(const Bytes& yuyv, const FrameLayout& layout, const cv::Mat& bgr) {
  const size_t stride = layout.bytes_per_line ? layout.bytes_per_line : layout.width * 2;
  double worst = 0;
  for (int r = 0; r < layout.height; ++r)
    for (int x = 0; x < layout.width; ++x) {
      const uint8_t* pair = &yuyv[r * stride + (x / 2) * 4];
      const cv::Vec3d want = Bt601ToBgr(pair[(x % 2) * 2], pair[1], pair[3]);
      const cv::Vec3b got = bgr.at<cv::Vec3b>(r, x);
      for (int ch = 0; ch < 3; ++ch) worst = std::max(worst, std::abs(got[ch] - want[ch]));
    }
  return worst;
}

Bytes RandomBytes(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  Bytes out(n);
  for (auto& b : out) b = static_cast<uint8_t>(rng());
  return out;
}

TEST(YuyvToBgr, HandComputedPixels) {
  // Pairs (Y0 U Y1 V): black and white; BT.601 red (Y 81, Cb 90, Cr 240); a skin-like
  // colour with different luma in each half of the pair.
  const Bytes yuyv = {16, 128, 235, 128, 81, 90, 81, 240, 126, 100, 60, 150};
  cv::Mat bgr;
  YuyvToBgr(yuyv, {PixelFormat::kYuyv, 6, 1}, &bgr);
  ASSERT_EQ(bgr.type(), CV_8UC3);
  ASSERT_EQ(bgr.size(), cv::Size(6, 1));
  const auto near = [&](int x, cv::Vec3d want) {
    const cv::Vec3b got = bgr.at<cv::Vec3b>(0, x);
    for (int ch = 0; ch < 3; ++ch)
      EXPECT_NEAR(got[ch], want[ch], 1.0) << "pixel " << x << " channel " << ch;
  };
  near(0, {0, 0, 0});
  near(1, {255, 255, 255});
  near(2, {0, 0, 254.4});  // 1.164*65 + 1.596*112; G and B clamp at 0
  near(3, {0, 0, 254.4});
  near(4, {71.56, 121.13, 163.15});  // Y 126: c = 128.04, d = -28, e = 22
  near(5, {0.0, 44.32, 86.35});      // Y 60: c = 51.22, B clamps at 0
}

TEST(YuyvToBgr, LumaInTheFootroomIsBlack) {
  const Bytes yuyv = {0, 128, 15, 128};
  cv::Mat bgr;
  YuyvToBgr(yuyv, {PixelFormat::kYuyv, 2, 1}, &bgr);
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(0, 0, 0));
}

TEST(YuyvToBgr, MatchesBt601ReferenceOnRandomFramesOfOddSizes) {
  for (const auto& [w, h] : {std::pair{2, 1}, {6, 5}, {34, 17}, {640, 480}, {162, 3}}) {
    const FrameLayout layout{PixelFormat::kYuyv, w, h};
    const Bytes yuyv = RandomBytes(size_t(w) * h * 2, w * 1000 + h);
    cv::Mat bgr;
    YuyvToBgr(yuyv, layout, &bgr);
    ASSERT_EQ(bgr.size(), cv::Size(w, h));
    EXPECT_LE(MaxErrorAgainstBt601(yuyv, layout, bgr), 1.0) << w << "x" << h;
  }
}

TEST(YuyvToBgr, PaddedRowsGiveTheSameImageAsPackedOnes) {
  const int w = 10, h = 7;
  const Bytes packed = RandomBytes(w * h * 2, 7);
  const size_t stride = w * 2 + 12;
  Bytes padded(stride * h, 0xAB);
  for (int r = 0; r < h; ++r) std::copy_n(&packed[r * w * 2], w * 2, &padded[r * stride]);
  cv::Mat a, b;
  YuyvToBgr(packed, {PixelFormat::kYuyv, w, h}, &a);
  YuyvToBgr(padded, {PixelFormat::kYuyv, w, h, stride}, &b);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(YuyvToBgr, ReusesTheOutputBuffer) {
  const Bytes yuyv = RandomBytes(64 * 48 * 2, 3);
  cv::Mat bgr;
  YuyvToBgr(yuyv, {PixelFormat::kYuyv, 64, 48}, &bgr);
  const uint8_t* first = bgr.data;
  YuyvToBgr(yuyv, {PixelFormat::kYuyv, 64, 48}, &bgr);
  EXPECT_EQ(bgr.data, first);
}

// Each malformed layout or buffer is an InputError whose message contains `what`.
void ExpectInputError(const Bytes& data, const FrameLayout& layout, const std::string& what) {
  cv::Mat out;
  Bytes scratch;
  try {
    ConvertFrame(data, layout, &out, &scratch);
    ADD_FAILURE() << "no error for " << PixelFormatName(layout.format) << " " << layout.width << "x"
                  << layout.height << " with " << data.size() << " bytes";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(FrameConverters, MalformedRawBuffersAreInputErrors) {
  for (PixelFormat f : {PixelFormat::kYuyv, PixelFormat::kY16, PixelFormat::kGrey}) {
    const size_t bpp = f == PixelFormat::kGrey ? 1 : 2;
    const Bytes exact(8 * 4 * bpp, 100);
    ExpectInputError(Bytes(exact.size() - 1), {f, 8, 4}, "short");
    ExpectInputError(Bytes(exact.size() + 1), {f, 8, 4}, "oversized");
    ExpectInputError({}, {f, 8, 4}, "short");
    ExpectInputError(exact, {f, 0, 4}, "out of range");
    ExpectInputError(exact, {f, 8, -1}, "out of range");
    ExpectInputError(exact, {f, kMaxFrameSide + 2, 4}, "out of range");
    ExpectInputError(exact, {f, 8, 4, 8 * bpp - 1}, "bytes per line");
    // A huge but legal layout with a tiny buffer: refused before anything is allocated.
    ExpectInputError(exact, {f, kMaxFrameSide, kMaxFrameSide}, "short");
  }
  ExpectInputError(Bytes(7 * 4 * 2), {PixelFormat::kYuyv, 7, 4}, "odd");
}

TEST(GreyToBgr, CopiesTheGreyLevelIntoEachChannel) {
  const size_t stride = 5;  // 3 pixels and 2 padding bytes per row
  const Bytes grey = {0, 128, 255, 9, 9, 17, 34, 51, 9, 9};
  cv::Mat bgr;
  GreyToBgr(grey, {PixelFormat::kGrey, 3, 2, stride}, &bgr);
  ASSERT_EQ(bgr.size(), cv::Size(3, 2));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 1), cv::Vec3b(128, 128, 128));
  EXPECT_EQ(bgr.at<cv::Vec3b>(0, 2), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(bgr.at<cv::Vec3b>(1, 2), cv::Vec3b(51, 51, 51));
}

TEST(Y16ToMat, LittleEndianCentikelvinOfALeptonFrame) {
  // 160x120 as a Lepton 3.x sends it: value = centikelvin (TLinear), here a ramp from
  // 29315 (20 °C) rising by 1 per pixel.
  const int w = 160, h = 120;
  Bytes y16(w * h * 2);
  for (int i = 0; i < w * h; ++i) {
    const uint16_t v = static_cast<uint16_t>(29315 + i);
    y16[2 * i] = v & 0xFF;
    y16[2 * i + 1] = v >> 8;
  }
  cv::Mat out;
  Y16ToMat(y16, {PixelFormat::kY16, w, h}, &out);
  ASSERT_EQ(out.type(), CV_16UC1);
  ASSERT_EQ(out.size(), cv::Size(w, h));
  EXPECT_EQ(out.at<uint16_t>(0, 0), 29315);
  EXPECT_EQ(out.at<uint16_t>(119, 159), 29315 + w * h - 1);
  EXPECT_NEAR(out.at<uint16_t>(0, 0) / 100.0 - 273.15, 20.0, 1e-9);
}

TEST(Y16ToMat, ByteOrderAndPaddedRowsOfAnOddSize) {
  const Bytes y16 = {0x34, 0x12, 0xFF, 0xFF, 0x00, 0x00, 0xEE, 0xEE,  // row 0 + 2 padding
                     0x30, 0x75, 0x01, 0x00, 0x00, 0x01, 0xEE, 0xEE};
  cv::Mat out;
  Y16ToMat(y16, {PixelFormat::kY16, 3, 2, 8}, &out);
  EXPECT_EQ(out.at<uint16_t>(0, 0), 0x1234);
  EXPECT_EQ(out.at<uint16_t>(0, 1), 0xFFFF);
  EXPECT_EQ(out.at<uint16_t>(1, 0), 30000);
  EXPECT_EQ(out.at<uint16_t>(1, 1), 1);
  EXPECT_EQ(out.at<uint16_t>(1, 2), 256);
}

// A photo-like test image: gradients, a disc and noise, so the JPEG has real content.
cv::Mat TestImage(int w, int h) {
  cv::Mat img(h, w, CV_8UC3);
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < w; ++x)
      img.at<cv::Vec3b>(r, x) = cv::Vec3b(x * 255 / w, r * 255 / h, (x + r) % 256);
  cv::circle(img, {w / 2, h / 2}, std::min(w, h) / 3, {30, 200, 90}, -1);
  cv::Mat noise(h, w, CV_8UC3);
  cv::randu(noise, 0, 24);
  return img + noise;
}

Bytes EncodeJpeg(const cv::Mat& img) {
  Bytes jpeg;
  cv::imencode(".jpg", img, jpeg, {cv::IMWRITE_JPEG_QUALITY, 85});
  return jpeg;
}

// The marker segments of a JPEG header (up to SOS) as (marker, offset, total size).
struct Segment {
  uint8_t marker;
  size_t offset, size;
};
std::vector<Segment> HeaderSegments(const Bytes& jpeg) {
  std::vector<Segment> out;
  for (size_t pos = 2; pos + 4 <= jpeg.size() && jpeg[pos] == 0xFF;) {
    const size_t size = 2 + ((jpeg[pos + 2] << 8) | jpeg[pos + 3]);
    out.push_back({jpeg[pos + 1], pos, size});
    if (jpeg[pos + 1] == 0xDA) break;
    pos += size;
  }
  return out;
}

// The JPEG with every DHT segment removed, as many UVC webcams send their frames.
Bytes StripHuffmanTables(const Bytes& jpeg) {
  Bytes out(jpeg.begin(), jpeg.begin() + 2);
  size_t pos = 2;
  for (const Segment& s : HeaderSegments(jpeg)) {
    if (s.marker == 0xDA) break;
    if (s.marker != 0xC4)
      out.insert(out.end(), jpeg.begin() + s.offset, jpeg.begin() + s.offset + s.size);
    pos = s.offset + s.size;
  }
  out.insert(out.end(), jpeg.begin() + pos, jpeg.end());
  return out;
}

// Huffman tables of the DHT segments, keyed by class/id byte: counts then symbols.
std::map<int, Bytes> HuffmanTables(const Bytes& jpeg) {
  std::map<int, Bytes> tables;
  for (const Segment& s : HeaderSegments(jpeg)) {
    if (s.marker != 0xC4) continue;
    for (size_t p = s.offset + 4; p < s.offset + s.size;) {
      const int id = jpeg[p];
      size_t n = 0;
      for (int i = 0; i < 16; ++i) n += jpeg[p + 1 + i];
      tables[id] = Bytes(jpeg.begin() + p + 1, jpeg.begin() + p + 17 + n);
      p += 17 + n;
    }
  }
  return tables;
}

TEST(MjpegToBgr, DecodesLikeImdecode) {
  for (const auto& [w, h] : {std::pair{640, 480}, {33, 17}, {1, 1}}) {
    const Bytes jpeg = EncodeJpeg(TestImage(w, h));
    const cv::Mat want = cv::imdecode(jpeg, cv::IMREAD_COLOR);
    cv::Mat got;
    Bytes scratch;
    MjpegToBgr(jpeg, {PixelFormat::kMjpeg, w, h}, &got, &scratch);
    ASSERT_EQ(got.size(), cv::Size(w, h));
    EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0) << w << "x" << h;
  }
}

TEST(MjpegToBgr, StandardTablesAreTheOnesLibjpegEncodesWith) {
  const Bytes jpeg = EncodeJpeg(TestImage(64, 48));
  const Bytes segment(StandardHuffmanTableSegment().begin(), StandardHuffmanTableSegment().end());
  ASSERT_EQ(segment.size(), 420u);  // FF C4, length 0x01A2
  EXPECT_EQ(segment[2], 0x01);
  EXPECT_EQ(segment[3], 0xA2);
  Bytes only_dht = {0xFF, 0xD8};
  only_dht.insert(only_dht.end(), segment.begin(), segment.end());
  const auto ours = HuffmanTables(only_dht);
  const auto libjpeg = HuffmanTables(jpeg);
  ASSERT_EQ(ours.size(), 4u);
  EXPECT_EQ(ours, libjpeg);
}

TEST(MjpegToBgr, FramesWithoutHuffmanTablesGetTheStandardOnes) {
  const Bytes jpeg = EncodeJpeg(TestImage(160, 120));
  const Bytes stripped = StripHuffmanTables(jpeg);
  ASSERT_LT(stripped.size(), jpeg.size());
  ASSERT_TRUE(HuffmanTables(stripped).empty());
  Bytes patched;
  EXPECT_FALSE(InsertStandardHuffmanTables(jpeg, &patched));
  ASSERT_TRUE(InsertStandardHuffmanTables(stripped, &patched));
  EXPECT_EQ(HuffmanTables(patched), HuffmanTables(jpeg));

  const cv::Mat want = cv::imdecode(jpeg, cv::IMREAD_COLOR);
  cv::Mat got;
  Bytes scratch;
  MjpegToBgr(stripped, {PixelFormat::kMjpeg, 160, 120}, &got, &scratch);
  EXPECT_EQ(cv::norm(got, want, cv::NORM_INF), 0.0);
}

TEST(MjpegToBgr, PaddingAfterTheEndOfImageIsAccepted) {
  Bytes jpeg = EncodeJpeg(TestImage(32, 32));
  jpeg.resize(jpeg.size() + 100, 0);
  cv::Mat got;
  Bytes scratch;
  MjpegToBgr(jpeg, {PixelFormat::kMjpeg, 32, 32}, &got, &scratch);
  EXPECT_EQ(got.size(), cv::Size(32, 32));
}

TEST(MjpegToBgr, BrokenFramesAreInputErrors) {
  const Bytes jpeg = EncodeJpeg(TestImage(64, 48));
  const FrameLayout layout{PixelFormat::kMjpeg, 64, 48};
  ExpectInputError({}, layout, "start-of-image");
  ExpectInputError(Bytes(5000, 0), layout, "start-of-image");  // an all-zero buffer
  ExpectInputError(Bytes(jpeg.begin(), jpeg.begin() + jpeg.size() / 2), layout, "truncated");
  ExpectInputError(Bytes(jpeg.begin(), jpeg.begin() + 30), layout, "header");
  ExpectInputError(jpeg, {PixelFormat::kMjpeg, 640, 480}, "set up for 640x480");
  Bytes no_sof = StripHuffmanTables(jpeg);
  for (const Segment& s : HeaderSegments(no_sof))
    if (s.marker == 0xC0)
      no_sof.erase(no_sof.begin() + s.offset, no_sof.begin() + s.offset + s.size);
  ExpectInputError(no_sof, layout, "no frame header");
  // A header claiming 8000x8000 over a 48x32 image's data: refused before decoding.
  Bytes huge = jpeg;
  for (const Segment& s : HeaderSegments(huge))
    if (s.marker == 0xC0) {
      huge[s.offset + 5] = 8000 >> 8;
      huge[s.offset + 6] = 8000 & 0xFF;
      huge[s.offset + 7] = 8000 >> 8;
      huge[s.offset + 8] = 8000 & 0xFF;
    }
  ExpectInputError(huge, {PixelFormat::kMjpeg, 0, 0}, "too few for a 8000x8000 image");
}

TEST(MjpegToBgr, RandomlyDamagedFramesDecodeOrFailCleanly) {
  const Bytes jpeg = StripHuffmanTables(EncodeJpeg(TestImage(48, 32)));
  std::mt19937 rng(11);
  int decoded = 0, rejected = 0;
  cv::Mat out;
  Bytes scratch;
  for (int trial = 0; trial < 300; ++trial) {
    Bytes damaged = jpeg;
    for (int k = 0; k < 1 + trial % 4; ++k) damaged[rng() % damaged.size()] = rng();
    if (trial % 5 == 0) damaged.resize(rng() % damaged.size());
    try {
      MjpegToBgr(damaged, {PixelFormat::kMjpeg, 0, 0}, &out, &scratch);
      EXPECT_EQ(out.type(), CV_8UC3);
      ++decoded;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      ++rejected;
    }
  }
  EXPECT_EQ(decoded + rejected, 300);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace handar
