#include "app/pose_tally.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>

#include "app/json_out.h"

namespace handar {

PoseFrame JudgePose(const HandPose& pose, const PoseTruth& truth, const CameraModel& camera) {
  PoseFrame f;
  f.in_view = truth.in_view;
  // The five fingertips and the palm centre inside the image, 2 px from its edge.
  const cv::Size size = camera.image_size;
  const auto inside = [&](const cv::Point2d& p) {
    return p.x >= 2 && p.y >= 2 && p.x <= size.width - 3 && p.y <= size.height - 3;
  };
  f.full_view = truth.in_view && inside(truth.palm_2d) &&
                std::all_of(truth.fingertips_2d.begin(), truth.fingertips_2d.end(), inside);
  f.state = pose.state;
  if (!pose.drawn()) return f;
  f.rotation_deg = RotationBetweenDeg(pose.rvec, truth.rvec);
  f.translation_rel = cv::norm(pose.tvec - truth.tvec) / cv::norm(truth.tvec);
  std::vector<cv::Point2d> anchor;
  cv::projectPoints(std::vector<cv::Point3d>{{0, 0, 0}}, pose.rvec, pose.tvec,
                    camera.camera_matrix, camera.distortion, anchor);
  f.anchor = anchor[0];
  f.anchor_px = cv::norm(anchor[0] - truth.palm_2d);
  return f;
}

void PoseTally::Add(const PoseTally& o) {
  runs += o.runs, in_view += o.in_view, full_view += o.full_view, tracked += o.tracked;
  held += o.held, drawn_full += o.drawn_full, flips += o.flips, held_flips += o.held_flips;
  drawn_out += o.drawn_out, events += o.events;
  comebacks += o.comebacks, quick_comebacks += o.quick_comebacks;
  rotation.insert(rotation.end(), o.rotation.begin(), o.rotation.end());
  translation.insert(translation.end(), o.translation.begin(), o.translation.end());
  anchor.insert(anchor.end(), o.anchor.begin(), o.anchor.end());
  anchor_motion.insert(anchor_motion.end(), o.anchor_motion.begin(), o.anchor_motion.end());
}

PoseTally TallyRun(const std::vector<PoseFrame>& frames) {
  PoseTally t;
  t.runs = 1;
  bool drawn_before = false;
  // Frames of the current spell of full view without a tracked pose so far; -1: not in
  // full view, -2: the spell began tracked or has been tracked.
  int waiting = -1;
  for (const PoseFrame& f : frames) {
    const bool drawn = f.state != PoseState::kLost;
    t.events += drawn != drawn_before;
    drawn_before = drawn;
    const bool tracked = f.state == PoseState::kTracked;
    if (!f.full_view) {
      waiting = -1;
    } else if (waiting == -1) {  // the hand is fully in view again
      waiting = tracked ? -2 : 0;
      t.comebacks += !tracked;
    }
    if (waiting >= 0) {
      if (tracked) {
        t.quick_comebacks += waiting < 3;  // tracked in one of the spell's first 3 frames
        waiting = -2;
      } else {
        ++waiting;
      }
    }
    if (!f.in_view) {
      t.drawn_out += drawn;
      continue;
    }
    ++t.in_view;
    t.full_view += f.full_view;
    t.drawn_full += f.full_view && drawn;
    if (f.state == PoseState::kHeld) {
      ++t.held;
      t.held_flips += f.rotation_deg > kFlipDeg;
    } else if (f.state == PoseState::kTracked) {
      ++t.tracked;
      t.flips += f.rotation_deg > kFlipDeg;
      t.rotation.push_back(f.rotation_deg);
      t.translation.push_back(f.translation_rel);
      t.anchor.push_back(f.anchor_px);
    }
  }
  t.events -= t.events > 0;  // the first acquisition is no event
  std::vector<cv::Point2d> drawn;
  for (const PoseFrame& f : frames)
    if (f.in_view && f.state == PoseState::kTracked) drawn.push_back(f.anchor);
  if (drawn.size() >= 10) {
    cv::Point2d mean(0, 0);
    for (const cv::Point2d& p : drawn) mean += p;
    mean *= 1.0 / static_cast<double>(drawn.size());
    double sum = 0;
    for (const cv::Point2d& p : drawn) sum += (p - mean).dot(p - mean);
    t.anchor_motion.push_back(std::sqrt(sum / static_cast<double>(drawn.size())));
  }
  return t;
}

nlohmann::ordered_json PoseTallyJson(const PoseTally& t) {
  const auto figure = [](const std::vector<double>& v, double q, double step) {
    return v.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(RoundTo(Percentile(v, q), step));
  };
  return {{"runs", t.runs},
          {"frames_in_view", t.in_view},
          {"frames_fully_in_view", t.full_view},
          {"tracked", t.tracked},
          {"held", t.held},
          {"tracked_or_held_fully_in_view", RoundTo(Percent(t.drawn_full, t.full_view) / 100, 0.0001)},
          {"flips", t.flips},
          {"flip_fraction", RoundTo(Percent(t.flips, t.tracked) / 100, 0.0001)},
          {"held_flips", t.held_flips},
          {"drawn_out_of_view", t.drawn_out},
          {"median_rotation_deg", figure(t.rotation, 0.5, 0.001)},
          {"p90_rotation_deg", figure(t.rotation, 0.9, 0.001)},
          {"p99_rotation_deg", figure(t.rotation, 0.99, 0.001)},
          {"median_translation_rel", figure(t.translation, 0.5, 0.0001)},
          {"median_anchor_px", figure(t.anchor, 0.5, 0.001)},
          {"median_anchor_motion_px", figure(t.anchor_motion, 0.5, 0.001)},
          {"lost_found_events", t.events},
          {"comebacks", t.comebacks},
          {"comebacks_tracked_within_3_frames", t.quick_comebacks}};
}

void PoseTableRows(const std::string& what, const std::map<std::string, PoseTally>& groups,
               std::ostringstream* table) {
  *table << "\n| " << what
         << " | runs | in view | tracked | held | tracked or held, fully in view | rotation "
            "median / p90 / p99 (deg) | flips > 30 deg (of tracked) | translation median | "
            "anchor median (px) | lost+found events per run | comebacks tracked within 3 frames |\n"
            "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  char line[400];
  for (const auto& [name, t] : groups) {
    std::snprintf(line, sizeof line,
                  "| %s | %d | %d | %.1f %% | %.1f %% | %.1f %% | %.2f / %.1f / %.1f | %d (%.2f %%) "
                  "| %.2f %% | %.2f | %.1f | %d/%d |\n",
                  name.c_str(), t.runs, t.in_view, Percent(t.tracked, t.in_view),
                  Percent(t.held, t.in_view), Percent(t.drawn_full, t.full_view),
                  Percentile(t.rotation, 0.5), Percentile(t.rotation, 0.9),
                  Percentile(t.rotation, 0.99), t.flips, Percent(t.flips, t.tracked),
                  100 * Percentile(t.translation, 0.5), Percentile(t.anchor, 0.5),
                  t.runs > 0 ? static_cast<double>(t.events) / t.runs : 0.0, t.quick_comebacks,
                  t.comebacks);
    *table << line;
  }
}


}  // namespace handar
