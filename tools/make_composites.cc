// Real hands over real rooms for training the hand map (scripts/hand-net): the sign-digit
// hands (synth/hand_composite) pasted over a folder of photos, written as
// OUT/frames/NNNNNN.png and OUT/masks/NNNNNN.png. Only the hands whose index in name order
// has the given parity are used, so the other half stays unseen by the network.
//   handar_make_composites HANDS_DIR PHOTOS_DIR OUT_DIR COUNT SEED even|odd
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "io/image_io.h"
#include "synth/background_pool.h"
#include "synth/hand_composite.h"
#include "synth/scene_random.h"

int main(int argc, char** argv) {
  if (argc != 7 || (std::string(argv[6]) != "even" && std::string(argv[6]) != "odd")) {
    std::fprintf(stderr,
                 "usage: handar_make_composites HANDS_DIR PHOTOS_DIR OUT_DIR COUNT SEED "
                 "even|odd\n");
    return 2;
  }
  try {
    namespace fs = std::filesystem;
    const std::vector<handar::HandCutout> all = handar::LoadSignDigitHands(argv[1]);
    const int parity = std::string(argv[6]) == "odd" ? 1 : 0;
    std::vector<handar::HandCutout> hands;
    for (size_t i = 0; i < all.size(); ++i)
      if (static_cast<int>(i % 2) == parity) hands.push_back(all[i]);
    const std::vector<std::string> photos = handar::ResolveBackgrounds({argv[2]});
    const fs::path out = argv[3];
    const int count = std::atoi(argv[4]);
    const uint64_t seed = std::strtoull(argv[5], nullptr, 10);
    if (hands.empty() || photos.empty() || count < 1) {
      std::fprintf(stderr, "make_composites: no hands, no photos or no count\n");
      return 1;
    }
    fs::create_directories(out / "frames");
    fs::create_directories(out / "masks");
    std::vector<cv::Mat> images(photos.size());
    for (int i = 0; i < count; ++i) {
      const uint64_t draw = handar::synth_random::Hash(seed, 0x6e6574u, static_cast<uint64_t>(i));
      const size_t p = static_cast<size_t>(draw % photos.size());
      if (images[p].empty()) images[p] = handar::LoadBgrImage(photos[p]);
      const handar::HandCutout& hand = hands[static_cast<size_t>(draw / 7919) % hands.size()];
      const handar::HandComposite c =
          handar::ComposeHand(hand, images[p], {}, handar::CompositeParams(), draw);
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", i);
      if (!cv::imwrite((out / "frames" / name).string(), c.bgr) ||
          !cv::imwrite((out / "masks" / name).string(), c.mask)) {
        std::fprintf(stderr, "make_composites: cannot write %s\n", (out / name).c_str());
        return 1;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_composites: %s\n", e.what());
    return 1;
  }
  return 0;
}
