// The FileStorage YAML grammar (vision/file_storage_yaml.h) and the opener that applies it:
// everything OpenCV's own writer emits, and every FileStorage file of the project, passes
// and reads back the values written; the inputs that made OpenCV's reader loop for ever, and
// each form outside the grammar, are refused with the file and the line.
#include "vision/file_storage.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/core.hpp>

#include "core/errors.h"
#include "vision/file_storage_yaml.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

// The error CheckFileStorageYaml gives for `text`, "" when it passes.
std::string GrammarError(const std::string& text) {
  try {
    CheckFileStorageYaml(text, "f.yml");
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::kBadInput);
    return e.what();
  }
  return "";
}

// A document with every kind of node OpenCV's YAML writer emits, written by OpenCV.
std::string WrittenByOpenCv() {
  cv::FileStorage out(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  out << "calibration_time"
      << "Sun Dec 13 16:00:00 2026";
  out << "bare"
      << "abc_def-1 (x)/y+z;w"
      << "dotted"
      << "plate.obj"
      << "digits"
      << "12abc";
  out << "escapes"
      << "a\"b\\c\nd\te"
      << "empty"
      << "";
  out << "nframes" << 13 << "negative" << -7 << "square_size" << 0.025 << "big" << 1e300;
  out << "not_a_number" << std::numeric_limits<double>::quiet_NaN();
  out << "infinity" << -std::numeric_limits<double>::infinity();
  out.writeComment("a set of 6-tuples (rotation vector + translation vector) for each view");
  out << "camera_matrix" << cv::Mat::eye(3, 3, CV_64F);
  out << "image_points" << cv::Mat(2, 3, CV_32FC2, cv::Scalar(1.5f, -2.f));
  out << "grid_points" << std::vector<cv::Point3f>(12, cv::Point3f(0.025f, 0.05f, 0));
  out << "names" << std::vector<std::string>{"a", "b.c", "d e"};
  out << "size" << cv::Size(640, 480);
  out << "nested"
      << "{"
      << "a" << 1 << "inner"
      << "{"
      << "b" << 2.5 << "}"
      << "}";
  out << "views"
      << "["
      << "{"
      << "err" << 0.1 << "n" << 5 << "}"
      << "{"
      << "err" << 0.2 << "}"
      << "]";
  out << "mixed"
      << "[" << 1 << "x" << 2.5 << "]";
  out << "flow_map"
      << "{:"
      << "a" << 1 << "b"
      << "x"
      << "}";
  out << "flow_seq"
      << "[:" << 1 << 2 << "[:" << 3 << 4 << "]"
      << "]";
  out << "empty_map"
      << "{"
      << "}"
      << "empty_seq"
      << "["
      << "]"
      << "empty_flow"
      << "{:"
      << "}";
  const int sizes[3] = {2, 2, 2};
  out << "nd" << cv::Mat(3, sizes, CV_32F, cv::Scalar(1));
  cv::SparseMat sparse(2, sizes, CV_32F);
  sparse.ref<float>(0, 1) = 3;
  out << "sparse" << sparse;
  cv::write(out, "keypoints", std::vector<cv::KeyPoint>{cv::KeyPoint(1, 2, 3)});
  out << "mats" << std::vector<cv::Mat>{cv::Mat::eye(2, 2, CV_64F), cv::Mat::zeros(1, 2, CV_32S)};
  out << "long" << std::vector<double>(40, 1.2345678901234567);
  return out.releaseAndGetString();
}

class FileStorageYaml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("handar_file_storage_" +
            std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  fs::path dir_;
};

TEST_F(FileStorageYaml, EverythingOpenCvWritesPassesAndReadsBack) {
  const std::string text = WrittenByOpenCv();
  ASSERT_EQ(GrammarError(text), "") << text;
  cv::FileStorage in;
  OpenFileStorage(Write("opencv.yml", text), "test file", &in);
  EXPECT_EQ(in["calibration_time"].string(), "Sun Dec 13 16:00:00 2026");
  EXPECT_EQ(in["bare"].string(), "abc_def-1 (x)/y+z;w");
  EXPECT_EQ(in["dotted"].string(), "plate.obj");
  EXPECT_EQ(in["escapes"].string(), "a\"b\\c\nd\te");
  EXPECT_EQ(static_cast<int>(in["nframes"]), 13);
  EXPECT_DOUBLE_EQ(static_cast<double>(in["square_size"]), 0.025);
  EXPECT_TRUE(std::isnan(static_cast<double>(in["not_a_number"])));
  cv::Mat points;
  in["image_points"] >> points;
  EXPECT_EQ(points.type(), CV_32FC2);
  EXPECT_EQ(points.at<cv::Vec2f>(1, 2), cv::Vec2f(1.5f, -2.f));
  std::vector<cv::Point3f> grid;
  in["grid_points"] >> grid;
  ASSERT_EQ(grid.size(), 12u);
  EXPECT_EQ(grid[11], cv::Point3f(0.025f, 0.05f, 0));
  EXPECT_EQ(in["names"][1].string(), "b.c");
  EXPECT_DOUBLE_EQ(static_cast<double>(in["nested"]["inner"]["b"]), 2.5);
  EXPECT_DOUBLE_EQ(static_cast<double>(in["views"][1]["err"]), 0.2);
  EXPECT_EQ(static_cast<int>(in["flow_seq"][2][1]), 4);
  EXPECT_EQ(in["flow_map"]["b"].string(), "x");
  EXPECT_TRUE(in["empty_map"].isMap());
  EXPECT_EQ(in["mats"].size(), 2u);
  EXPECT_EQ(in["long"].size(), 40u);
}

// The project's own FileStorage files, what OpenCV's calibration samples write (a list of
// images with two-space indents), CRLF line ends and comments after values.
TEST_F(FileStorageYaml, TheProjectsFilesAndHandWrittenFormsPass) {
  for (const char* file :
       {"assets/demo/intrinsics.yml", "assets/demo/surface.yml",
        "tests/data/chessboard/left_intrinsics.yml", "tests/fuzz/camera_yaml/handar_format.yml",
        "tests/fuzz/contact_camera/camera.yml", "tests/fuzz/surface/surface_mesh.yml",
        "tests/fuzz/thermal_rig/rig.yml"}) {
    std::ifstream in(std::string(HANDAR_SOURCE_ROOT) + "/" + file, std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(text.empty()) << file;
    EXPECT_EQ(GrammarError(text), "") << file;
  }
  for (const char* text : {
           "%YAML:1.0\nimages:\n  - left01.jpg\n  - left02.jpg\n",
           "%YAML:1.0\r\n---\r\na: 1\r\nb: x\r\n",
           "%YAML 1.0\n# a comment\n\n  # an indented one\tand a tab\na: 5 # after a number\n"
           "b: \"x\" # after a string\nc: [ 1, # inside\n  2 ]\nd: !!opencv-matrix # a tag\n"
           "   rows: 1\n   cols: 1\n   dt: d\n   data: [ 1. ]\n",
           "%YAML:1.0\nmesh: ../meshes/plate.obj\nother: ./x\nplain: a, b and c\n",
           "%YAML:1.0\nvisible: {a: 1}\nk:1\nlast: [ .5, -.5, +1, 1.e5, 1.E5, 1e5, -0, .nan, -.Inf "
           "]",
       }) {
    EXPECT_EQ(GrammarError(text), "") << text;
    cv::FileStorage in;
    EXPECT_NO_THROW(OpenFileStorage(Write("hand_written.yml", text), "test file", &in)) << text;
    EXPECT_TRUE(in.isOpened()) << text;
  }
}

TEST_F(FileStorageYaml, FormsOutsideTheGrammarAreRefusedAtTheirLine) {
  const struct {
    std::string text;
    const char* problem;
  } cases[] = {
      // Found by libFuzzer: OpenCV's reader does not return on these.
      {"%YAML:1.\n -]\xff\xff--k:0\n -]\n50\n-]\n", "line 1: an unsupported '%YAML' directive"},
      {"%YAML:1.0\n -]\xff\xff--k:0\n -]\n50\n-]\n",
       "line 2: unexpected indentation (the keys of this map start at column 1)"},
      {"%YAML:1.0\n---o:0\n 50\n-\n", "line 2: more after the document start"},
      {"%YAML:1.\xff\xff--o:0\n -]\n50\n-]\n", "line 1: an unsupported '%YAML' directive"},
      {"%YAML:1.0\n---\na: 1\n---\nb: 2\n", "line 4: a second document start"},
      {"%YAML:1.0\n---\na: 1\n%YAML:1.0\n", "line 4: a '%YAML' directive"},
      {"%YAML:1.0\na: 1\n...\n", "line 3: a document end"},
      {"%YAML:1.0\nb:\n  - x\n-]\n", "line 4: a sequence item '-' among the keys"},
      {std::string("%YAML:1.0\nimage_width: 6\0"
                   "40\n",
                   28),
       "line 2: holds a NUL byte"},
      // Other file kinds.
      {"", "line 1: an empty file"},
      {"<?xml version=\"1.0\"?>\n<opencv_storage>\n</opencv_storage>\n", "an XML FileStorage"},
      {"{ \"a\": 1 }\n", "line 1: a JSON FileStorage file"},
      {"\xef\xbb\xbf%YAML:1.0\na: 1\n", "line 1: a byte-order mark"},
      {"a: 1\n", "line 1: no '%YAML' directive"},
      {"%YAML:1.0\n", "holds no named values"},
      {"%YAML:1.0.1\na: 1\n", "line 1: more after the '%YAML' directive"},
      // Characters and layout.
      {"%YAML:1.0\na:\t1\n", "line 2: a tab"},
      {"%YAML:1.0\na: 1\rb: 2\n", "line 2: a control character (byte 0x0d)"},
      {"%YAML:1.0\na: " + std::string(5000, 'x') + "\n", "line 2: longer than 4096 bytes"},
      {"%YAML:1.0\na: 1\n  b: 2\n", "line 3: unexpected indentation"},
      {"%YAML:1.0\na:\nb: 1\n", "line 2: 'a' has no value"},
      {"%YAML:1.0\na: 1\na: 2\n", "line 3: the key 'a' twice"},
      {"%YAML:1.0\na b c\n", "line 2: expected ':' after the key 'a b c'"},
      {"%YAML:1.0\n1a: 1\n", "line 2: expected 'key: value'"},
      {"%YAML:1.0\na: - x\n", "line 2: a sequence on the line of 'a'"},
      {"%YAML:1.0\na:\n   - k: v\n", "line 3: ':' in an unquoted string"},
      {"%YAML:1.0\na:\n   - x\n   y: 1\n", "line 4: expected a sequence item"},
      // Scalars.
      {"%YAML:1.0\na: x # c\n", "line 2: '#' in an unquoted string"},
      {"%YAML:1.0\na: 'x'\n", "line 2: a single-quoted string"},
      {"%YAML:1.0\na: \"x\n", "line 2: a quoted string that does not end"},
      {"%YAML:1.0\na: \"\\q\"\n", "line 2: an escape other than"},
      {"%YAML:1.0\na: \"\\x41\"\n", "line 2: an escape other than"},
      {"%YAML:1.0\na: 010\n", "line 2: '010' is an integer with a leading zero"},
      {"%YAML:1.0\na: 4294967299\n", "line 2: '4294967299' is an integer outside the int range"},
      {"%YAML:1.0\na: 1e999\n", "line 2: '1e999' is a number outside the double range"},
      {"%YAML:1.0\na: 1.5.3\n", "line 2: '1.5.3' is not a number"},
      {"%YAML:1.0\na: 1E5\n", "line 2: '1E5' is an 'E' exponent without a '.'"},
      {"%YAML:1.0\na: -.nan\n", "line 2: '-.nan' is a signed .nan"},
      {"%YAML:1.0\na: 5 x\n", "line 2: unexpected 'x' after the value"},
      {"%YAML:1.0\na: *x\n", "line 2: unexpected '*'"},
      {"%YAML:1.0\na: x|y\n", "line 2: '|' in an unquoted string"},
      {"%YAML:1.0\na: !!binary |\n", "line 2: the type tag '!!binary'"},
      {"%YAML:1.0\na: !str x\n", "line 2: a type tag other than"},
      {"%YAML:1.0\na: !!opencv-matrix\nb: 1\n", "line 2: 'a' has no fields below it"},
      {"%YAML:1.0\na: !!opencv-matrix\n  - 1\n", "line 3: a matrix's fields"},
      // Flow collections.
      {"%YAML:1.0\na: [ 1, 2\n", "line 2: a '[' or '{' that is never closed"},
      {"%YAML:1.0\na: [ 1, 2, ]\n", "line 2: a ',' before ']'"},
      {"%YAML:1.0\na: [ 1 2 ]\n", "line 2: expected ',' or ']', not '2'"},
      {"%YAML:1.0\na: [ 1, 2 }\n", "line 2: '}' where ']' closes"},
      {"%YAML:1.0\na: [ 1,\n 2 ]\n", "line 3: a continued '[...]' or '{...}' must be indented"},
      {"%YAML:1.0\na: { b: 1, b: 2 }\n", "line 2: the key 'b' twice"},
      {"%YAML:1.0\na: { 1 }\n", "line 2: expected 'key:'"},
      {"%YAML:1.0\na: [ , ]\n", "line 2: a missing value before ','"},
      {"%YAML:1.0\na: [ 1 ] x\n", "line 2: unexpected 'x' after the value"},
      {"%YAML:1.0\na: [[[[[[[[[1]]]]]]]]]\n", "line 2: '[...]' or '{...}' nested deeper"},
  };
  for (const auto& c : cases) {
    const std::string error = GrammarError(c.text);
    EXPECT_NE(error.find("f.yml: "), std::string::npos) << c.text << " -> " << error;
    EXPECT_NE(error.find(c.problem), std::string::npos) << c.text << " -> " << error;
  }
  std::string deep = "%YAML:1.0\n";
  for (int level = 0; level < 40; ++level) deep += std::string(level, ' ') + "k:\n";
  deep += std::string(40, ' ') + "k: 1\n";
  EXPECT_NE(GrammarError(deep).find("line 35: nested deeper than 32 levels"), std::string::npos)
      << GrammarError(deep);
}

// The opener applies the grammar before OpenCV reads a byte: the input OpenCV 4.6 loops for
// ever on (a ctest replay of contact_camera found it) is one InputError naming the file and
// the line; so is an XML FileStorage file. A file over 16 MiB is not read whole.
TEST_F(FileStorageYaml, TheOpenerRefusesWhatOpenCvWouldLoopOn) {
  for (const auto& [name, text, problem] :
       std::vector<std::tuple<std::string, std::string, std::string>>{
           {"hang.yml", "%YAML:1.\n -]\xff\xff--k:0\n -]\n50\n-]\n", ": line 1: "},
           {"hang_body.yml", "%YAML:1.0\n -]\xff\xff--k:0\n -]\n50\n-]\n", ": line 2: "},
           {"camera.xml", "<?xml version=\"1.0\"?>\n<opencv_storage>\n</opencv_storage>\n",
            ": line 1: an XML FileStorage file"},
           {"huge.yml", "%YAML:1.0\n" + std::string((16 << 20) + 1, '\n') + "a: 1\n",
            ": larger than 16 MiB"}}) {
    const std::string path = Write(name, text);
    cv::FileStorage in;
    try {
      OpenFileStorage(path, "camera file", &in);
      ADD_FAILURE() << name << " was opened";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::kBadInput);
      EXPECT_NE(std::string(e.what()).find(path + problem), std::string::npos) << e.what();
    }
    EXPECT_FALSE(in.isOpened()) << name;
  }
}

}  // namespace
}  // namespace handar
