// `handar eval-pose`: the marker hand's pose against the ground truth of synthetic scenes
// (`handar synth`, gt.jsonl of docs/architecture.md), and, for scenes made with --marker, OpenCV's
// ArUco pose of the marker fixed in the hand frame beside it (004 section 5, Fig. 12).
// Writes OUT/summary.json, OUT/frames.csv, OUT/table.md and OUT/trajectories.png.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/aruco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <sstream>

#include "app/cli_common.h"
#include "app/eval_pose_pool.h"
#include "app/json_out.h"
#include "app/pose_tally.h"
#include "app/pose_pipeline.h"
#include "core/atomic_file.h"
#include "io/image_io.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

struct EvalOptions {
  std::vector<std::string> scenes;
  std::string out, hand_model;
  int max_frames = 0;
  bool is_static = false;
};

struct Rigid {
  cv::Matx33d r = cv::Matx33d::eye();
  cv::Vec3d t;
  static Rigid From(const cv::Vec3d& rvec, const cv::Vec3d& tvec) {
    Rigid p;
    cv::Rodrigues(rvec, p.r);
    p.t = tvec;
    return p;
  }
  Rigid operator*(const Rigid& o) const { return {r * o.r, r * o.t + t}; }
  Rigid Inverse() const { return {r.t(), -(r.t() * t)}; }
};

cv::Vec3d Vec3(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

struct FrameResult {
  int scene = 0, frame = 0;
  bool in_view = true;  // some of the hand is in the image
  bool tracked = false;
  double rotation_deg = 0, translation_rel = 0, anchor_px = 0;
  double raw_rotation_deg = 0, raw_anchor_px = 0;  // this frame's pose before the filter
  cv::Point2f anchor;
  // Marker centre in the camera (mm): truth, ArUco, and predicted by the hand pose.
  std::optional<cv::Vec3d> marker_truth, marker_aruco, marker_hand;
  double aruco_rotation_deg = 0, aruco_translation_rel = 0;
};

// x and y of the marker centre over the frames: truth (grey), ArUco (blue), hand (red).
cv::Mat PlotTrajectories(const std::vector<FrameResult>& frames) {
  const int w = 900, h = 600, margin = 50;
  cv::Mat plot(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  double lo = 1e30, hi = -1e30;
  int n = 0;
  for (const auto& f : frames)
    for (const auto* p : {&f.marker_truth, &f.marker_aruco, &f.marker_hand})
      if (*p) lo = std::min({lo, (**p)[0], (**p)[1]}), hi = std::max({hi, (**p)[0], (**p)[1]});
  n = static_cast<int>(frames.size());
  if (n < 2 || !(hi > lo)) return plot;
  const int panel_h = (h - 3 * margin) / 2;
  for (int axis = 0; axis < 2; ++axis) {
    const int top = margin + axis * (panel_h + margin);
    cv::rectangle(plot, {margin, top, w - 2 * margin, panel_h}, cv::Scalar(0, 0, 0));
    cv::putText(plot, axis == 0 ? "marker centre x (mm)" : "marker centre y (mm)",
                {margin, top - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
    const auto to_px = [&](int i, double v) {
      return cv::Point(margin + (w - 2 * margin) * i / (n - 1),
                       top + static_cast<int>(panel_h * (hi - v) / (hi - lo)));
    };
    const std::array<std::pair<int, cv::Scalar>, 3> series = {
        std::pair{0, cv::Scalar(150, 150, 150)},
        {1, cv::Scalar(200, 80, 0)},
        {2, cv::Scalar(0, 0, 220)}};
    for (const auto& [which, color] : series) {
      std::optional<cv::Point> last;
      for (int i = 0; i < n; ++i) {
        const auto& p = which == 0   ? frames[i].marker_truth
                        : which == 1 ? frames[i].marker_aruco
                                     : frames[i].marker_hand;
        if (!p) {
          last.reset();
          continue;
        }
        const cv::Point q = to_px(i, (*p)[axis]);
        if (last) cv::line(plot, *last, q, color, which == 0 ? 3 : 1, cv::LINE_AA);
        last = q;
      }
    }
  }
  cv::putText(plot, "grey: truth   blue: ArUco marker   red: hand pose", {margin, h - 15},
              cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  return plot;
}

// Appends the results of the frames of `scenes` (one `handar synth` folder).
void EvaluateScenes(const std::string& scenes, int scene_index, const Config& config,
                    const HandModel& model, const EvalOptions& options,
                    std::vector<FrameResult>* results, std::vector<PoseFrame>* judged) {
  const std::string gt_path = (fs::path(scenes) / "gt.jsonl").string();
  std::ifstream gt(gt_path);
  if (!gt) throw InputError(gt_path + ": no ground truth (make scenes with `handar synth`)");
  std::unique_ptr<MarkerPosePipeline> pipeline;
  CameraModel camera;
  const cv::Ptr<cv::aruco::Dictionary> dictionary =
      cv::aruco::getPredefinedDictionary(cv::aruco::DICT_4X4_50);
  std::string line;
  int line_number = 0, evaluated = 0;
  while (std::getline(gt, line)) {
    ++line_number;
    if (line.empty()) continue;
    if (options.max_frames > 0 && evaluated >= options.max_frames) break;
    nlohmann::json truth;
    try {
      truth = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(gt_path + ":" + std::to_string(line_number) + ": not JSON");
    }
    if (truth.contains("side") && truth["side"] != "left") continue;  // not the marker hand
    if (!pipeline) {
      const auto& k = truth.at("intrinsics");
      camera.camera_matrix = cv::Matx33d(k["fx"], 0, k["cx"], 0, k["fy"], k["cy"], 0, 0, 1);
      camera.image_size = {k["width"].get<int>(), k["height"].get<int>()};
      pipeline = std::make_unique<MarkerPosePipeline>(config, model, camera, true);
    }
    const std::string image_path = (fs::path(scenes) / truth["image"].get<std::string>()).string();
    const cv::Mat image = LoadBgrImage(image_path);
    const double t = truth.value("t", evaluated / 30.0);
    ++evaluated;
    pipeline->Process(image, t, image_path);
    const HandPose& pose = pipeline->pose();
    PoseTruth pose_truth;
    pose_truth.rvec = Vec3(truth["rvec"]);
    pose_truth.tvec = Vec3(truth["tvec"]);
    pose_truth.palm_2d = {truth["palm_2d"][0].get<double>(), truth["palm_2d"][1].get<double>()};
    for (int f = 0; f < 5; ++f)
      pose_truth.fingertips_2d[f] = {truth["fingertips_2d"][f][0].get<double>(),
                                     truth["fingertips_2d"][f][1].get<double>()};
    pose_truth.in_view = truth.value("in_view", true);
    judged->push_back(JudgePose(pose, pose_truth, camera));
    FrameResult r;
    r.scene = scene_index;
    r.frame = truth["frame"].get<int>();
    r.in_view = truth.value("in_view", true);
    r.tracked = pose.tracked();
    if (pose.tracked()) {
      const PoseFrame& drawn = judged->back();
      r.rotation_deg = drawn.rotation_deg;
      r.translation_rel = drawn.translation_rel;
      r.anchor = drawn.anchor;
      r.anchor_px = drawn.anchor_px;
      // The same for this frame's solution before the filter.
      r.raw_rotation_deg = RotationBetweenDeg(pose.raw_rvec, pose_truth.rvec);
      std::vector<cv::Point2d> raw_anchor;
      cv::projectPoints(std::vector<cv::Point3d>{{0, 0, 0}}, pose.raw_rvec, pose.raw_tvec,
                        camera.camera_matrix, camera.distortion, raw_anchor);
      r.raw_anchor_px = cv::norm(raw_anchor[0] - pose_truth.palm_2d);
    }
    if (truth.contains("marker") && truth["marker"].is_object()) {
      const auto& m = truth["marker"];
      const Rigid marker_truth = Rigid::From(Vec3(m["rvec"]), Vec3(m["tvec"]));
      r.marker_truth = marker_truth.t;
      const Rigid hand_truth = Rigid::From(pose_truth.rvec, pose_truth.tvec);
      const Rigid hand_est = Rigid::From(pose.rvec, pose.tvec);
      if (pose.tracked()) r.marker_hand = (hand_est * hand_truth.Inverse() * marker_truth).t;
      std::vector<std::vector<cv::Point2f>> corners;
      std::vector<int> ids;
      cv::aruco::detectMarkers(image, dictionary, corners, ids);
      for (size_t i = 0; i < ids.size(); ++i) {
        if (ids[i] != m["id"].get<int>()) continue;
        std::vector<cv::Vec3d> rvecs, tvecs;
        cv::aruco::estimatePoseSingleMarkers(std::vector<std::vector<cv::Point2f>>{corners[i]},
                                             m["size_mm"].get<double>(), camera.camera_matrix,
                                             camera.distortion, rvecs, tvecs);
        const Rigid aruco = Rigid::From(rvecs[0], tvecs[0]);
        r.marker_aruco = aruco.t;
        r.aruco_rotation_deg = RotationBetweenDeg(rvecs[0], Vec3(m["rvec"]));
        r.aruco_translation_rel = cv::norm(aruco.t - marker_truth.t) / cv::norm(marker_truth.t);
      }
    }
    results->push_back(r);
    if (results->size() % 50 == 0)
      std::cerr << "\reval-pose: " << results->size() << " frames" << std::flush;
  }
}

// Tracked fraction and medians over `results` of one scene (or -1: all), with the
// medians of the unfiltered poses beside them: their difference is what the filter costs
// (its lag on moving hands).
nlohmann::ordered_json SceneSummary(const std::vector<FrameResult>& results, int scene) {
  std::vector<double> rot, anchor, raw_rot, raw_anchor;
  int in_view = 0;
  for (const auto& r : results) {
    if (scene >= 0 && r.scene != scene) continue;
    in_view += r.in_view;
    if (!(r.tracked && r.in_view)) continue;
    rot.push_back(r.rotation_deg);
    anchor.push_back(r.anchor_px);
    raw_rot.push_back(r.raw_rotation_deg);
    raw_anchor.push_back(r.raw_anchor_px);
  }
  return {{"frames_in_view", in_view},
          {"tracked", rot.size()},
          {"median_rotation_deg", RoundTo(Median(rot), 0.001)},
          {"median_anchor_px", RoundTo(Median(anchor), 0.001)},
          {"median_rotation_deg_unfiltered", RoundTo(Median(raw_rot), 0.001)},
          {"median_anchor_px_unfiltered", RoundTo(Median(raw_anchor), 0.001)}};
}

int RunEvalPose(const EvalOptions& options, const Config& config) {
  const HandModel model = LoadHandModel(options.hand_model);
  std::vector<FrameResult> results;
  std::map<std::string, PoseTally> by_scene;
  PoseTally all_scenes;
  for (size_t i = 0; i < options.scenes.size(); ++i) try {
      std::vector<PoseFrame> judged;
      EvaluateScenes(options.scenes[i], static_cast<int>(i), config, model, options, &results,
                     &judged);
      const PoseTally tally = TallyRun(judged);
      by_scene[std::to_string(i + 1) + ". " + fs::path(options.scenes[i]).filename().string()]
          .Add(tally);
      all_scenes.Add(tally);
    } catch (const nlohmann::json::exception& e) {  // a field missing or of the wrong type
      throw InputError((fs::path(options.scenes[i]) / "gt.jsonl").string() +
                       ": malformed ground truth (" + e.what() + ")");
    }
  std::cerr << "\r";
  if (results.empty()) throw InputError("no frames of the left (marker) hand in the scenes");

  std::vector<double> rot, trans, anchor, marker_hand_mm, aruco_rot, aruco_trans, aruco_mm;
  int tracked = 0, with_marker = 0, aruco_found = 0, in_view = 0, tracked_out_of_view = 0;
  cv::Point2d anchor_mean(0, 0);
  for (const auto& r : results) {
    in_view += r.in_view;
    if (r.tracked && !r.in_view) ++tracked_out_of_view;
    if (r.tracked && r.in_view) {
      ++tracked;
      rot.push_back(r.rotation_deg);
      trans.push_back(r.translation_rel);
      anchor.push_back(r.anchor_px);
      anchor_mean += cv::Point2d(r.anchor);
      if (r.marker_hand) marker_hand_mm.push_back(cv::norm(*r.marker_hand - *r.marker_truth));
    }
    if (r.marker_truth) ++with_marker;
    if (r.marker_aruco) {
      ++aruco_found;
      aruco_rot.push_back(r.aruco_rotation_deg);
      aruco_trans.push_back(r.aruco_translation_rel);
      aruco_mm.push_back(cv::norm(*r.marker_aruco - *r.marker_truth));
    }
  }
  nlohmann::ordered_json summary = {
      {"frames", results.size()},
      {"frames_in_view", in_view},
      {"tracked", tracked},
      {"tracked_fraction", RoundTo(static_cast<double>(tracked) / std::max(in_view, 1), 0.0001)},
      {"tracked_out_of_view", tracked_out_of_view},
      {"median_rotation_deg", RoundTo(Median(rot), 0.001)},
      {"median_translation_rel", RoundTo(Median(trans), 0.0001)},
      {"median_anchor_px", RoundTo(Median(anchor), 0.001)}};
  const nlohmann::ordered_json all = SceneSummary(results, -1);
  summary["median_rotation_deg_unfiltered"] = all["median_rotation_deg_unfiltered"];
  summary["median_anchor_px_unfiltered"] = all["median_anchor_px_unfiltered"];
  summary["state"] = PoseTallyJson(all_scenes);
  summary["scenes"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < options.scenes.size(); ++i) {
    nlohmann::ordered_json scene = {{"scenes", options.scenes[i]}};
    scene.update(SceneSummary(results, static_cast<int>(i)));
    summary["scenes"].push_back(scene);
  }
  if (options.is_static && tracked > 1) {
    anchor_mean *= 1.0 / tracked;
    double sum = 0;
    for (const auto& r : results)
      if (r.tracked && r.in_view) sum += std::pow(cv::norm(cv::Point2d(r.anchor) - anchor_mean), 2);
    summary["jitter_rms_px"] = RoundTo(std::sqrt(sum / tracked), 0.0001);
  }
  if (with_marker > 0) {
    summary["marker_frames"] = with_marker;
    summary["aruco_found"] = aruco_found;
    summary["aruco_median_rotation_deg"] = RoundTo(Median(aruco_rot), 0.001);
    summary["aruco_median_translation_rel"] = RoundTo(Median(aruco_trans), 0.0001);
    summary["aruco_median_marker_error_mm"] = RoundTo(Median(aruco_mm), 0.01);
    summary["hand_median_marker_error_mm"] = RoundTo(Median(marker_hand_mm), 0.01);
  }

  CreateOutputDirectory(options.out);
  const fs::path out(options.out);
  WriteFileAtomically((out / "summary.json").string(), summary.dump(2) + "\n");
  std::ostringstream csv;
  csv << "frame,tracked,rotation_deg,translation_rel,anchor_px,marker_truth_x,marker_truth_y,"
         "marker_truth_z,aruco_x,aruco_y,aruco_z,hand_x,hand_y,hand_z\n";
  const auto xyz = [&](const std::optional<cv::Vec3d>& p) {
    std::ostringstream s;
    if (p)
      s << (*p)[0] << "," << (*p)[1] << "," << (*p)[2];
    else
      s << ",,";
    return s.str();
  };
  for (const auto& r : results)
    csv << r.frame << "," << r.tracked << "," << r.rotation_deg << "," << r.translation_rel << ","
        << r.anchor_px << "," << xyz(r.marker_truth) << "," << xyz(r.marker_aruco) << ","
        << xyz(r.marker_hand) << "\n";
  WriteFileAtomically((out / "frames.csv").string(), csv.str());
  std::ostringstream table;
  table << "| what | hand pose | ArUco marker |\n| --- | --- | --- |\n";
  table << "| frames tracked / found (hand in view) | " << tracked << "/" << in_view << " | "
        << (with_marker ? std::to_string(aruco_found) + "/" + std::to_string(with_marker) : "-")
        << " |\n";
  table << "| median rotation error (deg) | " << summary["median_rotation_deg"] << " | "
        << (with_marker ? summary["aruco_median_rotation_deg"].dump() : "-") << " |\n";
  table << "| median translation error (/ distance) | " << summary["median_translation_rel"]
        << " | " << (with_marker ? summary["aruco_median_translation_rel"].dump() : "-") << " |\n";
  table << "| median palm anchor reprojection (px) | " << summary["median_anchor_px"] << " | - |\n";
  if (with_marker)
    table << "| median marker centre error (mm) | " << summary["hand_median_marker_error_mm"]
          << " | " << summary["aruco_median_marker_error_mm"] << " |\n";
  table << "| the same, unfiltered poses: rotation (deg) / anchor (px) | "
        << summary["median_rotation_deg_unfiltered"] << " / "
        << summary["median_anchor_px_unfiltered"] << " | - |\n";
  for (const auto& scene : summary["scenes"])
    table << "| " << fs::path(scene["scenes"].get<std::string>()).filename().string()
          << ": tracked, rotation (deg), anchor (px); unfiltered | " << scene["tracked"] << "/"
          << scene["frames_in_view"] << ", " << scene["median_rotation_deg"] << ", "
          << scene["median_anchor_px"] << "; " << scene["median_rotation_deg_unfiltered"] << ", "
          << scene["median_anchor_px_unfiltered"] << " | - |\n";
  if (summary.contains("jitter_rms_px"))
    table << "| static-hand anchor jitter, RMS (px) | " << summary["jitter_rms_px"] << " | - |\n";
  // Tracked and held frames, flips and percentiles, per scene folder (one run each).
  PoseTableRows("all", {{"all scenes", all_scenes}}, &table);
  PoseTableRows("scenes", by_scene, &table);
  WriteFileAtomically((out / "table.md").string(), table.str());
  if (with_marker) {
    std::vector<uchar> png;
    std::vector<FrameResult> first;  // one scene folder: one continuous trajectory
    for (const auto& r : results)
      if (r.scene == 0) first.push_back(r);
    cv::imencode(".png", PlotTrajectories(first), png);
    WriteFileAtomically((out / "trajectories.png").string(), std::string(png.begin(), png.end()));
  }
  std::cout << table.str();
  return 0;
}

}  // namespace

void AddEvalPoseCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<EvalOptions>();
  auto pool = std::make_shared<PosePoolOptions>();
  CLI::App* command = AddCommand(
      app, "eval-pose", "hand pose (and the ArUco marker) against synthetic ground truth", common,
      exit_code, [options, pool](const Config& config) {
        if (options->scenes.empty() == pool->seeds.empty())
          throw InputError("eval-pose: give either --scenes or --seeds");
        if (!options->scenes.empty() && pool->hands_alone)
          throw InputError("eval-pose: --hands-alone needs --seeds (it redraws rendered runs)");
        if (!options->scenes.empty()) return RunEvalPose(*options, config);
        pool->out = options->out;
        pool->hand_model = options->hand_model;
        return RunEvalPosePool(*pool, config);
      });
  command->add_option("--scenes", options->scenes, "folder(s) written by `handar synth`");
  command->add_option("--seeds", pool->seeds,
                      "seed or FIRST-LAST: render runs over a pool of photos instead of --scenes");
  command->add_option("--background", pool->backgrounds,
                      "with --seeds: photo(s) or folder(s) of photos (default: assets/backgrounds)");
  command->add_option("--frames", pool->frames, "with --seeds: frames per run (default 150)");
  command->add_option("--sequence", pool->sequences,
                      "with --seeds: sequence kind(s) (default: smooth static fast flip leave "
                      "two-hands)");
  command->add_option("--baseline", pool->baseline,
                      "with --seeds: a config file run side by side (its figures, and the "
                      "worst run's plot before and after)")
      ->check(CLI::ExistingFile);
  command->add_flag("--hands-alone", pool->hands_alone,
                    "with --seeds: the rendered hands over flat grey (their exact masks, no "
                    "room): the pose on a perfect segmentation");
  command->add_option("--out", options->out, "folder for the summary, table and plot")->required();
  command->add_option("--max-frames", options->max_frames, "evaluate at most this many frames");
  command->add_flag("--static", options->is_static, "the hand holds still: report anchor jitter");
  AddHandModelOption(command, &options->hand_model);
}

}  // namespace handar
