// The runs of an evaluation over a pool of background photos (`eval-hands`, `eval-pose
// --seeds`): every seed with every sequence kind, each run over the next photo of the pool
// and a skin tone that turns once per seed and is shifted by one from seed to seed, so
// that no tone stays with one sequence kind. Every frame is rendered in process.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

#include "synth/scene_generator.h"
#include "vision/camera_model.h"

namespace handar {

// The six sequence kinds of synth/scene_generator.h, in the order the runs take them.
const std::vector<std::string>& PoolSequences();

// "N" or "FIRST-LAST"; InputError naming `command` otherwise.
std::pair<uint64_t, uint64_t> ParseSeedRange(const std::string& text, const std::string& command);

struct PoolRun {
  uint64_t seed = 0;
  std::string sequence;
  std::string photo, photo_name;  // path, and file name
  int skin_tone = 1;
  std::string label;  // "PHOTO SEQUENCE sSEED tTONE", for mosaics and plots
};

// Seeds first..last, each with every kind of `sequences` (empty: PoolSequences()).
std::vector<PoolRun> PoolRuns(const std::vector<std::string>& photos, uint64_t first,
                              uint64_t last, const std::vector<std::string>& sequences);

// `base` with the run's sequence, photo and skin tone, and no gesture.
SynthParams PoolRunParams(const SynthParams& base, const PoolRun& run);

// The pinhole camera of synthetic frames (no distortion).
CameraModel CameraOf(const CameraIntrinsics& k);

// `--hands-alone`: the rendered hands of `bgr` (where `mask` is set) over flat grey
// (kHandsAloneGrey: neutral, no skin), the room gone; `scratch` is reused between frames.
inline const cv::Vec3b kHandsAloneGrey(90, 90, 90);
void KeepHandsAlone(const cv::Mat& mask, cv::Mat* bgr, cv::Mat* scratch);

}  // namespace handar
