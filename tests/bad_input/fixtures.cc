// Writes the bad-input suite's broken fixtures (fixtures.h).
#include "fixtures.h"

#include "support/cli_test.h"

#include <sys/stat.h>

#include <cstdint>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

namespace handar {
namespace {

namespace fs = std::filesystem;

const std::string& kData = kBadInputData;
const std::string& kSource = kBadInputSource;
const std::string& kDigit = kBadInputDigit;

using test::Slurp;
using test::WriteFile;

uint32_t Crc32(const std::string& bytes) {
  uint32_t crc = 0xffffffffu;
  for (unsigned char b : bytes) {
    crc ^= b;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

std::string BigEndian(uint32_t v) {
  return {static_cast<char>(v >> 24), static_cast<char>(v >> 16), static_cast<char>(v >> 8),
          static_cast<char>(v)};
}

// A PNG whose header claims `side` x `side` pixels (depth `depth`, grey or RGB) and
// whose data is far too short.
std::string HugePng(uint32_t side, int depth, int colour_type) {
  const auto chunk = [](const std::string& type, const std::string& data) {
    return BigEndian(static_cast<uint32_t>(data.size())) + type + data +
           BigEndian(Crc32(type + data));
  };
  std::string ihdr = BigEndian(side) + BigEndian(side);
  ihdr += {static_cast<char>(depth), static_cast<char>(colour_type), 0, 0, 0};
  // A stored (uncompressed) zlib block of 16 zero bytes.
  const std::string idat = std::string("\x78\x01\x01\x10\x00\xef\xff", 7) + std::string(16, '\0') +
                           std::string("\x00\x10\x00\x01", 4);
  return std::string("\x89PNG\r\n\x1a\n", 8) + chunk("IHDR", ihdr) + chunk("IDAT", idat) +
         chunk("IEND", "");
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("fixture source lacks '" + from + "'");
  text.replace(at, from.size(), to);
  return text;
}

void WriteThermalFrames(const fs::path& dir, int count) {
  fs::create_directories(dir);
  for (int i = 0; i < count; ++i)
    cv::imwrite((dir / ("frame_00000" + std::to_string(i) + ".png")).string(),
                cv::Mat(24, 32, CV_16UC1, cv::Scalar(29815 + i)));
}

}  // namespace

fs::path BuildBadInputFixtures(const fs::path& f) {
  fs::remove_all(f);
  fs::create_directories(f / "empty");
  fs::create_directories(f / "folder.png");
  for (const char* name : {"zero.png", "zero.jpg", "zero.yml", "zero.json", "zero.glb"})
    WriteFile(f / name, "");
  const cv::Mat photo = cv::imread(kDigit, cv::IMREAD_COLOR);
  std::vector<uchar> png;
  cv::imencode(".png", photo, png);
  WriteFile(f / "truncated.png", std::string(png.begin(), png.begin() + png.size() / 2));
  const std::string jpeg = Slurp(kDigit);
  WriteFile(f / "truncated.jpg", jpeg.substr(0, jpeg.size() / 2));
  WriteFile(f / "text.jpg", "this is not an image\n");
  cv::Mat grey;
  cv::cvtColor(photo, grey, cv::COLOR_BGR2GRAY);
  cv::imwrite((f / "grey.png").string(), grey);
  cv::Mat sixteen;
  photo.convertTo(sixteen, CV_16UC3, 257);
  cv::imwrite((f / "sixteen.png").string(), sixteen);
  WriteFile(f / "huge.png", HugePng(100000, 8, 2));
  WriteFile(f / "unreadable.png", std::string(png.begin(), png.end()));
  chmod((f / "unreadable.png").c_str(), 0);

  // Template stores.
  const std::string index = Slurp(kSource + "/templates/index.json");
  WriteFile(f / "tpl_zero/index.json", "");
  WriteFile(f / "tpl_truncated/index.json", index.substr(0, index.size() / 2));
  WriteFile(f / "tpl_overflow/index.json",
        R"({"templates":[{"name":"a","file":"a_1.png","frames":1e999}]})");
  WriteFile(f / "tpl_missing/index.json",
        R"({"templates":[{"name":"a","file":"gone.png","frames":1}]})");
  WriteFile(f / "tpl_wrong_size/index.json",
        R"({"templates":[{"name":"a","file":"small.png","frames":1}]})");
  cv::imwrite((f / "tpl_wrong_size/small.png").string(), cv::Mat(8, 8, CV_8UC1, cv::Scalar(9)));

  // Camera files and hand models.
  const std::string yml = Slurp(kData + "/chessboard/left_intrinsics.yml");
  WriteFile(f / "good.yml", yml);
  const std::string fx = "5.3591573396163199e+02, 0., 3.4228315473308373e+02";
  WriteFile(f / "nan.yml", Replace(yml, fx, ".nan, 0., 3.4228315473308373e+02"));
  WriteFile(f / "inf.yml", Replace(yml, fx, ".inf, 0., 3.4228315473308373e+02"));
  WriteFile(f / "nan_distortion.yml", Replace(yml, "-2.6637260909660682e-01", ".nan"));
  WriteFile(f / "zero_size.yml", Replace(yml, "image_width: 640", "image_width: 0"));
  WriteFile(f / "huge_size.yml", Replace(yml, "image_width: 640", "image_width: 1000000000"));
  WriteFile(f / "truncated.yml", yml.substr(0, yml.find("distortion_coefficients") + 30));
  WriteFile(f / "yaml_hang.yml", "%YAML:1.\n -]\xff\xff--k:0\n -]\n50\n-]\n");
  WriteFile(f / "yaml_hang_body.yml", "%YAML:1.0\n -]\xff\xff--k:0\n -]\n50\n-]\n");
  WriteFile(f / "camera.xml",
            "<?xml version=\"1.0\"?>\n<opencv_storage>\n<image_width>640</image_width>\n"
            "</opencv_storage>\n");
  WriteFile(f / "hand_overflow.json",
        R"({"format":"handar-hand-model","version":1,"side":"left","units":"mm",)"
        R"("palm_center":[0,0,0],"fingertips":[[1e999,0,0],[0,1,0],[0,2,0],[0,3,0],[0,4,0]]})");
  const std::string glb = Slurp(kSource + "/assets/models/panels.glb");
  WriteFile(f / "truncated.glb", glb.substr(0, glb.size() / 3));

  // Frame folders: one colour frame of the calibrated size, 16-bit frames.
  cv::Mat frame(480, 640, CV_8UC3, cv::Scalar(90, 100, 110));
  fs::create_directories(f / "frames");
  cv::imwrite((f / "frames/000000.png").string(), frame);
  fs::create_directories(f / "frames16");
  cv::Mat frame16;
  frame.convertTo(frame16, CV_16UC3, 257);
  cv::imwrite((f / "frames16/000000.png").string(), frame16);

  // Thermal folders.
  const std::string meta = R"({"fps":9,"mm_per_px":2})";
  WriteThermalFrames(f / "th_good", 2);
  WriteFile(f / "th_good/meta.json", meta);
  WriteFile(f / "th_zero/frame_000000.png", "");
  WriteFile(f / "th_zero/meta.json", meta);
  fs::create_directories(f / "th_8bit");
  cv::imwrite((f / "th_8bit/frame_000000.png").string(), grey);
  WriteFile(f / "th_8bit/meta.json", meta);
  WriteFile(f / "th_huge/frame_000000.png", HugePng(100000, 16, 0));
  WriteFile(f / "th_huge/meta.json", meta);
  for (const auto& [dir, content] : std::vector<std::pair<std::string, std::string>>{
           {"th_meta_overflow", R"({"fps":1e999,"mm_per_px":2})"},
           {"th_meta_nan", R"({"fps":NaN,"mm_per_px":2})"},
           {"th_meta_negative", R"({"fps":-9,"mm_per_px":2})"}}) {
    WriteThermalFrames(f / dir, 2);
    WriteFile(f / dir / "meta.json", content);
  }
  WriteThermalFrames(f / "th_stamps_nan", 2);
  WriteFile(f / "th_stamps_nan/meta.json", R"({"mm_per_px":2})");
  WriteFile(f / "th_stamps_nan/timestamps.txt", "nan\n0.1\n");
  WriteThermalFrames(f / "th_stamps_short", 2);
  WriteFile(f / "th_stamps_short/meta.json", R"({"mm_per_px":2})");
  WriteFile(f / "th_stamps_short/timestamps.txt", "0\n");

  // Config files.
  WriteFile(f / "config_truncated.json", R"({"skin": {"cb_min": )");
  WriteFile(f / "config_overflow.json", R"({"skin": {"cb_min": 1e999}})");
  WriteFile(f / "config_nan.json", R"({"skin": {"cb_min": NaN}})");
  WriteFile(f / "config_wrong_type.json", R"({"skin": {"cb_min": "low"}})");

  // Ground truth for eval-pose.
  WriteFile(f / "gt_not_json/gt.jsonl", "{\"frame\":0,\n");
  WriteFile(
      f / "gt_wrong_types/gt.jsonl",
      R"({"frame":0,"image":"x.png","intrinsics":{"fx":"a","fy":1,"cx":1,"cy":1,"width":64,"height":48}})"
      "\n");
  WriteFile(f / "gt_missing/gt.jsonl", R"({"frame":0,"image":"x.png"})"
                                   "\n");
  return f;
}

}  // namespace handar
