// handar_make_demo_strip: the README's picture, a row of frames of the demo video
// (`make demo` writes build/demo/demo.mp4), each scaled to the given width.
// Usage: handar_make_demo_strip VIDEO OUT.png WIDTH FRAME...
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

int main(int argc, char** argv) {
  if (argc < 5) {
    std::cerr << "usage: handar_make_demo_strip VIDEO OUT.png WIDTH FRAME...\n";
    return 2;
  }
  cv::VideoCapture video(argv[1]);
  if (!video.isOpened()) {
    std::cerr << "handar_make_demo_strip: error: cannot open " << argv[1] << "\n";
    return 2;
  }
  const int width = std::atoi(argv[3]);
  std::vector<cv::Mat> tiles;
  for (int i = 4; i < argc; ++i) {
    const int frame = std::atoi(argv[i]);
    video.set(cv::CAP_PROP_POS_FRAMES, frame);
    cv::Mat image, tile;
    if (!video.read(image) || width <= 0) {
      std::cerr << "handar_make_demo_strip: error: no frame " << frame << " in " << argv[1] << "\n";
      return 2;
    }
    cv::resize(image, tile, cv::Size(width, image.rows * width / image.cols), 0, 0, cv::INTER_AREA);
    tiles.push_back(tile);
  }
  cv::Mat strip;
  cv::hconcat(tiles, strip);
  if (!cv::imwrite(argv[2], strip, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
    std::cerr << "handar_make_demo_strip: error: cannot write " << argv[2] << "\n";
    return 1;
  }
  return 0;
}
