// `handar eval-occlusion`: how well the hands hide the model (app/hand_occluder.h) on
// synthetic scenes where the right hand sweeps in front of the left (`synth --sequence
// in-front`). The truth per pixel: a model pixel is under a nearer hand where a hand's
// rendered surface is nearer to the camera than the model's; for the marker (left) hand
// only where that surface also rises more than kRiseMm above its palm's skin at the palm
// centre (a finger or the thumb's mound over the model's base, not the palm it stands
// on). Marker skin nearer than the model but lower than that is neither: the model's
// foot, hidden or not by a few millimetres (counted apart). Two ways to hide it are
// measured on the same frames:
//  - exact: the hands' exact masks and the model placed by the ground-truth pose (what the
//    occluder's depth model alone gets right);
//  - pipeline: the pipeline's own hands and pose, the model where the pipeline draws it.
// Writes OUT/summary.json, OUT/table.md and OUT/example.png (the frame with the most
// model under a hand, at half size: without occlusion, with it, and the truth in red).
#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "app/ar_view.h"
#include "app/cli_common.h"
#include "app/hand_occluder.h"
#include "app/json_out.h"
#include "app/pool_runs.h"
#include "app/pose_pipeline.h"
#include "core/atomic_file.h"
#include "core/paths.h"
#include "render/snapshots.h"
#include "synth/background_pool.h"
#include "vision/fingertips.h"
#include "vision/hand_extractor.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

struct OcclusionOptions {
  std::vector<std::string> backgrounds;
  std::string seeds = "1-6", out, hand_model;
  int frames = 120;
};

// Pixels of the model, split by the truth and by what the render hid, by the hand seen at
// the pixel (0 the left, 1 the right; 2: none): pixels under a nearer hand and hidden of
// those, pixels not under one and hidden all the same.
struct OcclusionCount {
  int64_t under_by[3] = {0, 0, 0}, under_hidden_by[3] = {0, 0, 0}, visible_hidden_by[3] = {0, 0, 0};
  int64_t visible = 0;  // not under a nearer hand
  int64_t foot = 0;     // marker skin in front, below kRiseMm
  int frames = 0;       // frames with the model drawn
  void Add(const OcclusionCount& o) {
    visible += o.visible, frames += o.frames, foot += o.foot;
    for (int k = 0; k < 3; ++k) {
      under_by[k] += o.under_by[k], under_hidden_by[k] += o.under_hidden_by[k];
      visible_hidden_by[k] += o.visible_hidden_by[k];
    }
  }
  static int64_t Sum(const int64_t (&v)[3]) { return v[0] + v[1] + v[2]; }
  int64_t under() const { return Sum(under_by); }
  int64_t under_hidden() const { return Sum(under_hidden_by); }
  int64_t visible_hidden() const { return Sum(visible_hidden_by); }
  double hidden_under() const { return under() ? 100.0 * under_hidden() / under() : 0; }
  double hidden_visible() const { return visible ? 100.0 * visible_hidden() / visible : 0; }
};

const cv::Vec3b kKey(255, 0, 255);  // the background the hidden pixels show
constexpr double kRiseMm = 10;       // marker-hand skin this far above the palm rises over it

class ModelPainter {
 public:
  ModelPainter(const CameraIntrinsics& camera, double model_size_mm, double palm_surface_mm)
      : camera_(camera),
        context_(CreateOsmesaContext({camera.width, camera.height})),
        renderer_(context_.get()),
        model_(LoadGltf(DataPath("assets/models/teapot.glb"))),
        pose_(model_),
        on_palm_(PoseMatrix({0, 0, 0}, {0, 0, palm_surface_mm}) *
                 ModelOnPalm(model_, model_size_mm)),
        key_(camera.height, camera.width, CV_8UC3, cv::Scalar(kKey[0], kKey[1], kKey[2])) {
    renderer_.SetCamera(camera, 10, 10000);
    gpu_ = renderer_.Upload(model_);
  }

  // The model on the palm of pose (rvec, tvec) over `background` (the key colour when
  // empty), hidden by `occluder` when given; `depth` gets the model's distance.
  void Draw(const cv::Vec3d& rvec, const cv::Vec3d& tvec, const HandOccluder* occluder,
            const cv::Mat& background, cv::Mat* bgr, cv::Mat* depth = nullptr) {
    renderer_.BeginFrame(background.empty() ? key_ : background);
    if (occluder) renderer_.SetOccluder(occluder->depth(), occluder->coverage());
    renderer_.DrawModel(*gpu_, pose_, PoseMatrix(rvec, tvec) * on_palm_);
    renderer_.EndFrame();
    renderer_.ReadColor(bgr);
    if (depth) renderer_.ReadDepth(depth);
  }

  // Counts the model's pixels of the pose against the hands' true depths (hand_depths[0]
  // the marker hand's, whose true pose and skin are `marker`), hidden or not by
  // `occluder`; `under` gets the truth mask.
  OcclusionCount Measure(const cv::Vec3d& rvec, const cv::Vec3d& tvec, const HandOccluder& occluder,
                         const std::vector<cv::Mat>& hand_depths, const HandOccluder::Plane& marker,
                         cv::Mat* under = nullptr) {
    Draw(rvec, tvec, nullptr, cv::Mat(), &alone_, &model_depth_);
    cv::Matx33d r;
    cv::Rodrigues(marker.rvec, r);
    const cv::Vec3d normal(r(0, 2), r(1, 2), r(2, 2));
    const auto rise = [&](int x, int y, float d) {
      const cv::Vec3d p((x - camera_.cx) * d / camera_.fx, (y - camera_.cy) * d / camera_.fy, d);
      return normal.dot(p - marker.tvec) - marker.surface_mm;
    };
    Draw(rvec, tvec, &occluder, cv::Mat(), &hidden_);
    OcclusionCount c;
    c.frames = 1;
    if (under) *under = cv::Mat::zeros(alone_.size(), CV_8U);
    for (int y = 0; y < alone_.rows; ++y) {
      const float* m = model_depth_.ptr<float>(y);
      for (int x = 0; x < alone_.cols; ++x) {
        if (m[x] <= 0) continue;
        bool nearer = false, at_foot = false;
        int seen = 2;  // the nearest hand at the pixel
        float seen_depth = 0;
        for (size_t k = 0; k < hand_depths.size() && k < 2; ++k) {
          const float h = hand_depths[k].at<float>(y, x);
          if (h > 0 && h < m[x]) {
            const bool low = k == 0 && rise(x, y, h) <= kRiseMm;
            nearer = nearer || !low;
            at_foot = at_foot || low;
          }
          if (h > 0 && (seen == 2 || h < seen_depth)) seen = static_cast<int>(k), seen_depth = h;
        }
        if (at_foot && !nearer) {
          ++c.foot;
          continue;
        }
        const cv::Vec3b a = alone_.at<cv::Vec3b>(y, x), o = hidden_.at<cv::Vec3b>(y, x);
        const auto l1 = [](cv::Vec3b p, cv::Vec3b q) {
          return std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]);
        };
        const bool hidden = l1(o, kKey) < l1(o, a);
        if (nearer) {
          ++c.under_by[seen], c.under_hidden_by[seen] += hidden;
          if (under) under->at<uchar>(y, x) = 255;
        } else {
          ++c.visible, c.visible_hidden_by[seen] += hidden;
        }
      }
    }
    return c;
  }

 private:
  CameraIntrinsics camera_;
  std::unique_ptr<RenderContext> context_;
  Renderer renderer_;
  GltfModel model_;
  ModelPose pose_;
  cv::Matx44d on_palm_;
  std::shared_ptr<GpuModel> gpu_;
  cv::Mat key_, alone_, hidden_, model_depth_;
};

// The exact hands: each hand's pixels where it is the nearest, with palm, wrist and
// fingertips found on that mask.
class ExactHands {
 public:
  explicit ExactHands(const Config& config)
      : extractor_(config.features.hands), fingertips_(config.features.fingertips) {}

  void Find(const std::vector<cv::Mat>& depths) {
    hands_.assign(depths.size(), Hand());
    regions_.assign(depths.size(), cv::Mat());
    pointers_.clear();
    for (size_t i = 0; i < depths.size(); ++i) {
      cv::Mat& region = regions_[i];
      cv::compare(depths[i], 0, region, cv::CMP_GT);
      for (size_t j = 0; j < depths.size(); ++j) {
        if (j == i) continue;
        cv::Mat nearer_other = (depths[j] > 0) & (depths[j] < depths[i]);
        region.setTo(0, nearer_other);
      }
      extractor_.Process(region, &found_);
      if (found_.empty()) continue;
      hands_[i] = found_.front();
      fingertips_.Process(extractor_.region(0), region.size(), hands_[i], &hands_[i].fingertips);
    }
    for (size_t i = 0; i < hands_.size(); ++i) pointers_.push_back(&hands_[i]);
  }
  const std::vector<const Hand*>& hands() const { return pointers_; }
  const std::vector<cv::Mat>& regions() const { return regions_; }

 private:
  HandExtractor extractor_;
  FingertipDetector fingertips_;
  std::vector<Hand> hands_, found_;
  std::vector<cv::Mat> regions_;
  std::vector<const Hand*> pointers_;
};

std::string Percent(double v) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << v << " %";
  return s.str();
}

nlohmann::ordered_json CountJson(const OcclusionCount& c) {
  return {{"frames", c.frames},
          {"model_px_under_hand", c.under()},
          {"hidden_under_hand_pct", c.hidden_under()},
          {"model_px_visible", c.visible},
          {"hidden_visible_pct", c.hidden_visible()},
          {"model_px_at_marker_foot", c.foot},
          {"by_hand",
           {{"left", {{"under", c.under_by[0]}, {"under_hidden", c.under_hidden_by[0]},
                      {"visible_hidden", c.visible_hidden_by[0]}}},
            {"right", {{"under", c.under_by[1]}, {"under_hidden", c.under_hidden_by[1]},
                       {"visible_hidden", c.visible_hidden_by[1]}}},
            {"none", {{"visible_hidden", c.visible_hidden_by[2]}}}}}};
}

int RunEvalOcclusion(const OcclusionOptions& options, const Config& config) {
  const std::vector<std::string> photos = ResolveBackgrounds(options.backgrounds);
  const auto [first_seed, last_seed] = ParseSeedRange(options.seeds, "eval-occlusion");
  if (options.frames < 1) throw InputError("eval-occlusion: --frames must be at least 1");
  const HandModel hand_model = LoadHandModel(options.hand_model);
  CreateOutputDirectory(options.out);
  const double model_size_mm = ArInputs().model_size_mm;
  const PalmRelief relief = MakePalmRelief(HandSide::kLeft);

  OcclusionCount exact_all, pipeline_all, pipeline_tracked;
  std::map<std::string, std::pair<OcclusionCount, OcclusionCount>> by_tone;
  std::vector<double> lifts;  // palm skin in front of the hand frame's origin, mm
  int64_t best_under = -1;
  nlohmann::ordered_json per_run = nlohmann::ordered_json::array();
  cv::Mat example;
  const bool progress = isatty(STDERR_FILENO) != 0;
  const std::vector<PoolRun> runs = PoolRuns(photos, first_seed, last_seed, {"in-front"});
  int done = 0;
  for (const PoolRun& run : runs) {
    SceneGenerator generator(PoolRunParams(config.synth, run), run.seed);
    const CameraModel camera = CameraOf(generator.camera());
    ModelPainter painter(generator.camera(), model_size_mm, config.render.palm_surface_mm);
    const double surface = config.render.palm_surface_mm;
    MarkerPosePipeline pipeline(config, hand_model, camera, true);
    HandOccluder exact_occluder(config.occlusion, relief), pipeline_occluder(config.occlusion, relief);
    OcclusionCount exact_run, pipeline_run;
    ExactHands exact_hands(config);
    cv::Mat bgr, mask;
    std::vector<cv::Mat> depths;
    FrameTruth truth;
    for (int i = 0; i < options.frames; ++i) {
      generator.Render(i, &bgr, &mask, &truth);
      generator.RenderHandDepths(i, &depths);
      const HandTruth& left = truth.hands.front();
      const cv::Point palm(static_cast<int>(std::lround(left.palm_2d.x)),
                           static_cast<int>(std::lround(left.palm_2d.y)));
      if (cv::Rect(cv::Point(), bgr.size()).contains(palm) && depths[0].at<float>(palm) > 0) {
        // The skin seen at the palm centre's pixel, along the palm normal from the origin.
        const double d = depths[0].at<float>(palm);
        const cv::Vec3d skin((palm.x - camera.cx()) * d / camera.fx(),
                             (palm.y - camera.cy()) * d / camera.fy(), d);
        cv::Matx33d r;
        cv::Rodrigues(left.rvec, r);
        lifts.push_back(cv::Vec3d(r(0, 2), r(1, 2), r(2, 2)).dot(skin - left.tvec));
      }

      exact_hands.Find(depths);
      exact_occluder.Build(exact_hands.hands(), exact_hands.regions(), exact_hands.hands()[0],
                           HandOccluder::Plane{left.rvec, left.tvec, surface}, camera);
      const HandOccluder::Plane marker_truth{left.rvec, left.tvec, surface};
      const OcclusionCount e =
          painter.Measure(left.rvec, left.tvec, exact_occluder, depths, marker_truth);
      exact_all.Add(e);
      exact_run.Add(e);
      by_tone["type " + std::to_string(run.skin_tone)].first.Add(e);

      pipeline.Process(bgr, truth.t, "frame " + std::to_string(i));
      const HandPose& pose = pipeline.pose();
      if (!pose.drawn()) continue;
      pipeline_occluder.Build(pipeline.hands(), pipeline.marker_hand(),
                              HandOccluder::Plane{pose.rvec, pose.tvec, surface, pose.tracked()}, camera);
      cv::Mat under;
      const OcclusionCount p =
          painter.Measure(pose.rvec, pose.tvec, pipeline_occluder, depths, marker_truth, &under);
      pipeline_all.Add(p);
      pipeline_run.Add(p);
      if (pose.tracked()) pipeline_tracked.Add(p);
      by_tone["type " + std::to_string(run.skin_tone)].second.Add(p);
      if (p.under() > best_under) {
        // The example: the frame as the view draws it without and with occlusion, and
        // the model pixels under a nearer hand (red).
        best_under = p.under();
        cv::Mat without, with, truth_view;
        painter.Draw(pose.rvec, pose.tvec, nullptr, bgr, &without);
        painter.Draw(pose.rvec, pose.tvec, &pipeline_occluder, bgr, &with);
        truth_view = with.clone();
        truth_view.setTo(cv::Scalar(0, 0, 255), under);
        cv::hconcat(std::vector<cv::Mat>{without, with, truth_view}, example);
        cv::resize(example, example, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
      }
    }
    per_run.push_back({{"run", run.label},
                       {"exact", CountJson(exact_run)},
                       {"pipeline", CountJson(pipeline_run)}});
    ++done;
    if (progress)
      std::cerr << "\reval-occlusion: " << done << "/" << runs.size() << " runs" << std::flush;
  }
  if (progress) std::cerr << "\n";

  std::sort(lifts.begin(), lifts.end());
  const double lift = lifts.empty() ? 0 : lifts[lifts.size() / 2];
  nlohmann::ordered_json summary = {
      {"seeds", options.seeds},
      {"frames_per_run", options.frames},
      {"runs", runs.size()},
      {"exact", CountJson(exact_all)},
      {"pipeline", CountJson(pipeline_all)},
      {"pipeline_tracked_frames", CountJson(pipeline_tracked)},
      {"palm_skin_in_front_of_origin_mm", lift}};
  nlohmann::ordered_json tones = nlohmann::ordered_json::object();
  for (const auto& [tone, counts] : by_tone)
    tones[tone] = {{"exact", CountJson(counts.first)}, {"pipeline", CountJson(counts.second)}};
  summary["by_skin_tone"] = tones;
  summary["per_run"] = per_run;

  std::ostringstream table;
  table << "| masks and pose | frames with the model | model px under a nearer hand | "
           "hidden of those | model px visible | hidden of those |\n"
        << "| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& [name, c] :
       {std::pair{"exact", exact_all}, std::pair{"pipeline", pipeline_all},
        std::pair{"pipeline, tracked frames", pipeline_tracked}})
    table << "| " << name << " | " << c.frames << " | " << c.under() << " | "
          << Percent(c.hidden_under()) << " | " << c.visible << " | "
          << Percent(c.hidden_visible()) << " |\n";
  WriteFileAtomically((fs::path(options.out) / "summary.json").string(), summary.dump(1) + "\n");
  WriteFileAtomically((fs::path(options.out) / "table.md").string(), table.str());
  if (!example.empty()) WritePngAtomically(example, (fs::path(options.out) / "example.png").string());
  std::cout << table.str();
  return 0;
}

}  // namespace

void AddEvalOcclusionCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<OcclusionOptions>();
  CLI::App* command = AddCommand(
      app, "eval-occlusion", "hands hiding the model, against synthetic ground truth", common,
      exit_code, [options](const Config& config) { return RunEvalOcclusion(*options, config); });
  command->add_option("--seeds", options->seeds, "seed or FIRST-LAST (default 1-6)");
  command->add_option("--background", options->backgrounds,
                      "photo(s) or folder(s) of photos (default: assets/backgrounds)");
  command->add_option("--frames", options->frames, "frames per run (default 120)");
  command->add_option("--out", options->out, "folder for summary.json, table.md, example.png")
      ->required();
  AddHandModelOption(command, &options->hand_model);
}

}  // namespace handar
