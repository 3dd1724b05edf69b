#include "app/pool_runs.h"

#include <filesystem>
#include <sstream>

#include "core/errors.h"

namespace handar {

const std::vector<std::string>& PoolSequences() {
  static const std::vector<std::string> kinds = {"smooth", "static", "fast",
                                                 "flip",   "leave",  "two-hands"};
  return kinds;
}

std::pair<uint64_t, uint64_t> ParseSeedRange(const std::string& text, const std::string& command) {
  const auto bad = [&] {
    return InputError(command + ": --seeds must be N or FIRST-LAST (got '" + text + "')");
  };
  std::istringstream in(text);
  uint64_t first = 0, last = 0;
  char dash = 0, rest = 0;
  if (!(in >> first)) throw bad();
  if (!(in >> dash)) return {first, first};
  if (dash != '-' || !(in >> last) || in >> rest || last < first) throw bad();
  return {first, last};
}

std::vector<PoolRun> PoolRuns(const std::vector<std::string>& photos, uint64_t first,
                              uint64_t last, const std::vector<std::string>& sequences) {
  const std::vector<std::string>& kinds = sequences.empty() ? PoolSequences() : sequences;
  const int n = static_cast<int>(kinds.size());
  std::vector<PoolRun> runs;
  for (uint64_t seed = first; seed <= last; ++seed)
    for (int kind = 0; kind < n; ++kind) {
      const int index = static_cast<int>(runs.size());
      PoolRun run;
      run.seed = seed;
      run.sequence = kinds[kind];
      run.photo = photos[index % photos.size()];
      run.photo_name = std::filesystem::path(run.photo).filename().string();
      run.skin_tone = 1 + (index / n + kind) % 6;
      run.label = run.photo_name + " " + run.sequence + " s" + std::to_string(seed) + " t" +
                  std::to_string(run.skin_tone);
      runs.push_back(std::move(run));
    }
  return runs;
}

SynthParams PoolRunParams(const SynthParams& base, const PoolRun& run) {
  SynthParams params = base;
  params.sequence = run.sequence;
  params.gesture.clear();
  params.skin_tone = run.skin_tone;
  params.backgrounds = {run.photo};
  return params;
}

CameraModel CameraOf(const CameraIntrinsics& k) {
  CameraModel camera;
  camera.camera_matrix = cv::Matx33d(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  camera.image_size = {k.width, k.height};
  return camera;
}

void KeepHandsAlone(const cv::Mat& mask, cv::Mat* bgr, cv::Mat* scratch) {
  scratch->create(bgr->size(), bgr->type());
  scratch->setTo(cv::Scalar(kHandsAloneGrey[0], kHandsAloneGrey[1], kHandsAloneGrey[2]));
  bgr->copyTo(*scratch, mask);
  cv::swap(*scratch, *bgr);
}

}  // namespace handar
