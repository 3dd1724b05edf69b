// The pose stage's benchmark: HandPoseEstimator on one frame's six correspondences.
#pragma once

#include "vision/hand_pose.h"

namespace handar {

// Registers pose/clean (all six points good) and pose/one_outlier (a wrong fingertip,
// found by leaving points out), each over a moving hand with 0.7 px noise.
void RegisterPoseBenchmarks(const HandPoseParams& params, int repetitions);

}  // namespace handar
