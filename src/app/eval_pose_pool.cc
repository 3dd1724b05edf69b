#include "app/eval_pose_pool.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "app/pool_runs.h"
#include "app/pose_tally.h"
#include "app/pose_pipeline.h"
#include "core/atomic_file.h"
#include "render/snapshots.h"
#include "synth/background_pool.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

// Every config over the same rendered frames of one run (results in config order).
std::vector<std::vector<PoseFrame>> EvaluatePoseRun(const SynthParams& params, uint64_t seed,
                                                int frames,
                                                const std::vector<const Config*>& configs,
                                                const HandModel& model, bool hands_alone) {
  SceneGenerator generator(params, seed);
  const CameraModel camera = CameraOf(generator.camera());
  std::vector<std::unique_ptr<MarkerPosePipeline>> pipelines;
  for (const Config* config : configs)
    pipelines.push_back(std::make_unique<MarkerPosePipeline>(*config, model, camera, true));
  std::vector<std::vector<PoseFrame>> results(configs.size());
  cv::Mat bgr, mask, alone;
  FrameTruth truth;
  for (int i = 0; i < frames; ++i) {
    generator.Render(i, &bgr, &mask, &truth);
    if (hands_alone) KeepHandsAlone(mask, &bgr, &alone);
    const HandTruth& marker = truth.hands.front();
    for (size_t c = 0; c < configs.size(); ++c) {
      MarkerPosePipeline& pipeline = *pipelines[c];
      pipeline.Process(bgr, truth.t, "frame " + std::to_string(i));
      PoseTruth t;
      t.rvec = marker.rvec, t.tvec = marker.tvec, t.palm_2d = marker.palm_2d;
      t.fingertips_2d = marker.fingertips_2d, t.in_view = marker.in_view;
      results[c].push_back(JudgePose(pipeline.pose(), t, camera));
    }
  }
  return results;
}

// Rotation error over the frames of one run: tracked (red), held (orange), lost (grey
// ticks along the bottom), the flip threshold dashed.
void PlotPanel(const std::vector<PoseFrame>& frames, const std::string& title, cv::Mat* plot,
               int top, int height) {
  const int left = 60, right = plot->cols - 20, n = static_cast<int>(frames.size());
  const cv::Scalar black(0, 0, 0);
  cv::rectangle(*plot, {left, top, right - left, height}, black);
  cv::putText(*plot, title, {left, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, black);
  const auto y_of = [&](double deg) {
    return top + height - static_cast<int>(height * std::min(deg, 180.0) / 180.0);
  };
  const auto x_of = [&](int i) { return left + (right - left) * i / std::max(n - 1, 1); };
  for (int deg : {30, 90, 180}) {
    cv::putText(*plot, std::to_string(deg), {left - 36, y_of(deg) + 4}, cv::FONT_HERSHEY_SIMPLEX,
                0.4, black);
    for (int x = left; x < right; x += 8)
      cv::line(*plot, {x, y_of(deg)}, {std::min(x + 4, right), y_of(deg)},
               cv::Scalar(160, 160, 160));
  }
  for (int i = 0; i < n; ++i) {
    const PoseFrame& f = frames[i];
    if (f.state == PoseState::kLost) {
      if (f.in_view)
        cv::line(*plot, {x_of(i), top + height - 6}, {x_of(i), top + height},
                 cv::Scalar(120, 120, 120));
      continue;
    }
    const cv::Scalar colour =
        f.state == PoseState::kTracked ? cv::Scalar(0, 0, 220) : cv::Scalar(0, 150, 255);
    cv::circle(*plot, {x_of(i), y_of(f.rotation_deg)}, 2, colour, -1, cv::LINE_AA);
    if (i > 0 && frames[i - 1].state != PoseState::kLost)
      cv::line(*plot, {x_of(i - 1), y_of(frames[i - 1].rotation_deg)},
               {x_of(i), y_of(f.rotation_deg)}, colour, 1, cv::LINE_AA);
  }
}

cv::Mat PlotRun(const std::vector<std::vector<PoseFrame>>& configs,
                const std::vector<std::string>& titles) {
  const int panel = 220, gap = 50;
  cv::Mat plot(static_cast<int>(configs.size()) * (panel + gap) + 40, 900, CV_8UC3,
               cv::Scalar(255, 255, 255));
  for (size_t c = 0; c < configs.size(); ++c)
    PlotPanel(configs[c], titles[c], &plot, gap / 2 + 10 + static_cast<int>(c) * (panel + gap),
              panel);
  cv::putText(plot,
              "rotation error (deg) per frame: red tracked, orange held, grey ticks lost",
              {60, plot.rows - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  return plot;
}

}  // namespace

int RunEvalPosePool(const PosePoolOptions& options, const Config& config) {
  const std::vector<std::string> photos = ResolveBackgrounds(options.backgrounds);
  const auto [first_seed, last_seed] = ParseSeedRange(options.seeds, "eval-pose");
  if (options.frames < 1) throw InputError("eval-pose: --frames must be at least 1");
  const HandModel model = LoadHandModel(options.hand_model);
  std::vector<const Config*> configs = {&config};
  Config baseline;
  if (!options.baseline.empty()) {
    baseline = LoadConfig(options.baseline);
    configs.push_back(&baseline);
  }
  CreateOutputDirectory(options.out);

  std::map<std::string, PoseTally> by_sequence, by_tone, by_photo;
  PoseTally all, all_baseline;
  // The run with the most flips (then the highest 90th percentile) under the config.
  std::vector<std::vector<PoseFrame>> worst;
  std::string worst_label;
  std::pair<int, double> worst_key = {-1, 0};
  const bool progress = isatty(STDERR_FILENO) != 0;
  const std::vector<PoolRun> pool = PoolRuns(photos, first_seed, last_seed, options.sequences);
  int done = 0;
  for (const PoolRun& run : pool) {
    std::vector<std::vector<PoseFrame>> r =
        EvaluatePoseRun(PoolRunParams(config.synth, run), run.seed, options.frames, configs, model,
                        options.hands_alone);
    const PoseTally t = TallyRun(r[0]);
    by_sequence[run.sequence].Add(t);
    by_tone["type " + std::to_string(run.skin_tone)].Add(t);
    by_photo[run.photo_name].Add(t);
    all.Add(t);
    if (r.size() > 1) all_baseline.Add(TallyRun(r[1]));
    const std::pair<int, double> key = {t.flips, t.rotation.empty() ? 0.0 : Percentile(t.rotation, 0.9)};
    if (key > worst_key) worst_key = key, worst = std::move(r), worst_label = run.label;
    if (progress)
      std::cerr << "\reval-pose: run " << ++done << "/" << pool.size() << std::flush;
  }
  if (progress) std::cerr << "\n";

  nlohmann::ordered_json summary = {{"seeds", options.seeds},
                                    {"frames_per_run", options.frames},
                                    {"runs", pool.size()},
                                    {"photos", photos.size()},
                                    {"flip_threshold_deg", kFlipDeg}};
  summary["hands_alone"] = options.hands_alone;
  summary["all"] = PoseTallyJson(all);
  if (!options.baseline.empty()) summary["baseline"] = PoseTallyJson(all_baseline);
  for (const auto& [key, groups] : {std::pair{"by_sequence", &by_sequence},
                                    {"by_skin_tone", &by_tone},
                                    {"by_photo", &by_photo}})
    for (const auto& [name, t] : *groups) summary[key][name] = PoseTallyJson(t);
  summary["worst_run"] = worst_label;
  std::ostringstream table;
  PoseTableRows("all", {{"all runs", all}}, &table);
  if (!options.baseline.empty())
    PoseTableRows("baseline", {{fs::path(options.baseline).filename().string(), all_baseline}},
              &table);
  PoseTableRows("sequence", by_sequence, &table);
  PoseTableRows("skin tone", by_tone, &table);
  PoseTableRows("background", by_photo, &table);
  if (by_sequence.count("static"))
    table << "\nstill hand (static runs with 10 or more tracked frames): RMS anchor motion, "
             "median over "
          << by_sequence["static"].anchor_motion.size() << " runs: "
          << RoundTo(Median(by_sequence["static"].anchor_motion), 0.001) << " px\n";
  table << "\nworst run (most flips): " << worst_label << "\n";

  const fs::path out(options.out);
  if (!worst.empty()) {
    std::vector<std::vector<PoseFrame>> panels = {worst[0]};
    std::vector<std::string> titles = {worst_label};
    if (worst.size() > 1) {
      panels.insert(panels.begin(), worst[1]);
      titles = {"before (" + fs::path(options.baseline).filename().string() + "): " + worst_label,
                "after (the config under test)"};
    }
    WritePngAtomically(PlotRun(panels, titles), (out / "worst-run.png").string());
  }
  WriteFileAtomically((out / "summary.json").string(), summary.dump(2) + "\n");
  WriteFileAtomically((out / "table.md").string(), table.str());
  std::cout << table.str();
  return 0;
}

}  // namespace handar
