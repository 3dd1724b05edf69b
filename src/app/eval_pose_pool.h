// `handar eval-pose --seeds`: the marker pose over synthetic runs drawn over a pool of
// background photos (app/pool_runs.h), rendered in process (docs/pose.md, "Evaluation
// over a pool"). Rotation error is reported with its 90th and 99th percentiles beside the
// median, and a flip is a tracked frame more than 30 degrees off the truth. Writes
// OUT/summary.json, OUT/table.md and OUT/worst-run.png (rotation error over time of the
// run with the most flips; with --baseline, the baseline config's on the same frames).
#pragma once

#include <string>
#include <vector>

#include "app/config.h"

namespace handar {

struct PosePoolOptions {
  std::vector<std::string> backgrounds;  // photos or folders; empty: assets/backgrounds
  std::string seeds;                     // N or FIRST-LAST
  int frames = 150;                      // per run: 5 s, one turn of flip, one leave
  std::vector<std::string> sequences;    // empty: every kind
  std::string out, hand_model;
  std::string baseline;  // a config file run beside the one under test
  bool hands_alone = false;  // the rendered hands over flat grey (pool_runs.h)
};

int RunEvalPosePool(const PosePoolOptions& options, const Config& config);

}  // namespace handar
