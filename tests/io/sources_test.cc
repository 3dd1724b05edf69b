// Image folders, video files and the factory, on small files written by the tests; and
// the "no camera" paths on this machine's real /dev.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "core/errors.h"
#include "io/image_folder_source.h"
#include "io/open_frame_source.h"
#include "io/video_capture_source.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the system temp dir, removed afterwards.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("handar_io_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

std::string ErrorOf(const std::function<void()>& f, ExitCode* code = nullptr) {
  try {
    f();
  } catch (const Error& e) {
    if (code) *code = e.code();
    return e.what();
  }
  return "(no error)";
}

cv::Scalar FrameColour(int i) { return cv::Scalar(10 * i, 255 - 10 * i, 128); }

// 20 frames of 64x48 at 10 fps, frame i filled with FrameColour(i).
std::string WriteTestVideo(const TempDir& dir, int frames = 20) {
  const std::string path = dir / "clip.avi";
  cv::VideoWriter writer(path, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10, {64, 48});
  EXPECT_TRUE(writer.isOpened());
  for (int i = 0; i < frames; ++i) writer.write(cv::Mat(48, 64, CV_8UC3, FrameColour(i)));
  return path;
}

TEST(ImageFolderSource, ReadsImagesInNameOrder) {
  TempDir dir("folder");
  const char* names[] = {"frame_002.png", "frame_000.jpg", "frame_001.PNG"};
  for (int i = 0; i < 3; ++i)
    cv::imwrite(dir / names[i], cv::Mat(30, 40, CV_8UC3, cv::Scalar::all(50 * (i + 1))));
  std::ofstream(dir / "notes.txt") << "not an image";
  fs::create_directory(dir / "sub.png");  // a directory named like an image
  ImageFolderSource source(dir.str(), 10);
  EXPECT_EQ(source.files().size(), 3u);
  EXPECT_EQ(source.Describe(), dir.str() + ": 3 images");
  Frame frame;
  const int expected_level[] = {100, 150, 50};  // frame_000.jpg, frame_001.PNG, frame_002.png
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(source.Read(frame));
    EXPECT_EQ(frame.index, i);
    EXPECT_DOUBLE_EQ(frame.t, i / 10.0);
    EXPECT_NEAR(frame.image.at<cv::Vec3b>(15, 20)[1], expected_level[i], 2);
  }
  EXPECT_FALSE(source.Read(frame));
  EXPECT_EQ(source.EndReason(), "");
}

TEST(ImageFolderSource, BadFoldersAndImagesAreClearErrors) {
  TempDir dir("badfolder");
  EXPECT_EQ(ErrorOf([&] { ImageFolderSource s(dir.str()); }),
            dir.str() + ": no image files (.png, .jpg, ...) in the folder");
  EXPECT_EQ(ErrorOf([&] { ImageFolderSource s(dir / "missing"); }),
            dir / "missing" + ": no such folder");
  cv::imwrite(dir / "a.png", cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(9)));
  std::ofstream(dir / "b.png") << "garbage, not a PNG";
  ImageFolderSource source(dir.str());
  Frame frame;
  ASSERT_TRUE(source.Read(frame));
  ExitCode code{};
  const std::string error = ErrorOf([&] { source.Read(frame); }, &code);
  EXPECT_EQ(error.rfind(dir / "b.png" + ": ", 0), 0u) << error;
  EXPECT_EQ(code, ExitCode::kBadInput);
}

TEST(VideoFileSource, ReadsEveryFrameWithItsTime) {
  TempDir dir("video");
  const std::string path = WriteTestVideo(dir);
  VideoFileSource source(path);
  EXPECT_EQ(source.frame_count(), 20);
  EXPECT_DOUBLE_EQ(source.fps(), 10);
  EXPECT_EQ(source.Describe(), path + ": 64x48 at 10 fps, 20 frames");
  Frame frame;
  for (int i = 0; i < 20; ++i) {
    ASSERT_TRUE(source.Read(frame)) << i;
    EXPECT_EQ(frame.index, i);
    EXPECT_NEAR(frame.t, i * 0.1, 1e-6);
    const cv::Vec3b p = frame.image.at<cv::Vec3b>(24, 32);
    const cv::Scalar want = FrameColour(i);
    for (int ch = 0; ch < 3; ++ch) EXPECT_NEAR(p[ch], want[ch], 6) << "frame " << i;
  }
  EXPECT_FALSE(source.Read(frame));
  EXPECT_EQ(source.EndReason(), "");
}

TEST(VideoFileSource, ATruncatedFileEndsEarlyWithAMessage) {
  TempDir dir("truncated");
  const std::string path = WriteTestVideo(dir, 40);
  fs::resize_file(path, fs::file_size(path) / 2);
  VideoFileSource source(path);
  EXPECT_EQ(source.frame_count(), 40);  // from the header, which survives
  Frame frame;
  int frames = 0;
  while (source.Read(frame)) ++frames;
  EXPECT_GT(frames, 0);
  EXPECT_LT(frames, 40);
  EXPECT_EQ(source.EndReason(), path + ": video ended after " + std::to_string(frames) +
                                    " of 40 frames (file truncated or damaged?)");
}

TEST(OpenFrameSource, PicksTheSourceBySpec) {
  TempDir dir("factory");
  cv::imwrite(dir / "a.png", cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(9)));
  const std::string video = WriteTestVideo(dir);
  EXPECT_NE(dynamic_cast<ImageFolderSource*>(OpenFrameSource(dir.str()).get()), nullptr);
  EXPECT_NE(dynamic_cast<VideoFileSource*>(OpenFrameSource(video).get()), nullptr);
  EXPECT_EQ(CameraPathOfSpec("2"), "/dev/video2");
  EXPECT_EQ(CameraPathOfSpec("/dev/video10"), "/dev/video10");
  EXPECT_EQ(CameraPathOfSpec("clip.avi"), "");
  if (fs::is_directory("/dev/shm")) {
    EXPECT_EQ(CameraPathOfSpec("/dev/shm"), "");  // a folder, not a camera
  }
}

TEST(OpenFrameSource, MissingAndWrongInputsAreClearErrors) {
  TempDir dir("factory_bad");
  std::ofstream(dir / "text.avi") << "this is not a video";
  ExitCode code{};
  // Device nodes that do not exist: "no camera found" naming the device.
  EXPECT_EQ(ErrorOf([] { OpenFrameSource("/dev/video97"); }, &code),
            "no camera found at /dev/video97 (no such device)");
  EXPECT_EQ(code, ExitCode::kBadInput);
  EXPECT_EQ(ErrorOf([] { OpenFrameSource("97"); }),
            "no camera found at /dev/video97 (no such device)");
  // A character device that is not V4L2.
  EXPECT_EQ(ErrorOf([] { OpenFrameSource("/dev/null"); }),
            "/dev/null is not a camera (not a V4L2 device)");
  // A path given as a camera that is not a device node.
  std::ofstream(dir / "video0") << "a plain file";
  EXPECT_EQ(ErrorOf([&] { OpenCameraSource(dir / "video0"); }),
            dir / "video0" + " is not a camera (not a device node)");
  EXPECT_EQ(ErrorOf([&] { OpenFrameSource(dir / "text.avi"); }),
            dir / "text.avi" + ": not a readable video file");
  EXPECT_EQ(ErrorOf([&] { OpenFrameSource(dir / "nothing"); }),
            dir / "nothing" + ": no such file or folder");
  // The OpenCV fallback gives up on a device it cannot read either.
  EXPECT_EQ(ErrorOf([] { OpenCvCameraSource("/dev/null", 640, 480, 30); }, &code),
            "/dev/null: OpenCV could not read a frame from it either");
  EXPECT_EQ(code, ExitCode::kBadInput);
  EXPECT_EQ(ErrorOf([] { OpenThermalCamera("clip.avi"); }),
            "clip.avi is not a thermal camera (expected /dev/videoN or an index)");
  EXPECT_EQ(ErrorOf([] { OpenThermalCamera("/dev/video98"); }),
            "no camera found at /dev/video98 (no such device)");
}

}  // namespace
}  // namespace handar
