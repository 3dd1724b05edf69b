// `handar eval-hands`: hand extraction and the marker pose on synthetic scenes drawn over a
// pool of background photos (docs/vision.md, "Evaluation"). Each run is one seed, one
// sequence kind, one photo of the pool and one skin tone; every frame is rendered in
// process, so nothing but the results is written: OUT/summary.json, OUT/table.md,
// OUT/worst.png (the worst frame of each of the worst runs, with the true hand outlined
// in green, the labelled faces in magenta and the skin mask tinted red) and, with
// --baseline, OUT/before-after.png (a second config's worst frames beside the same frames
// under the first); with --run-frames, every frame of the runs named so in OUT/runs/.
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "app/cli_common.h"
#include "app/json_out.h"
#include "app/pool_runs.h"
#include "app/pose_pipeline.h"
#include "core/atomic_file.h"
#include "core/paths.h"
#include "io/image_io.h"
#include "render/snapshots.h"
#include "synth/background_pool.h"
#include "synth/detection_score.h"
#include "synth/hand_composite.h"
#include "synth/scene_random.h"
#include "synth/scene_generator.h"

namespace handar {
namespace {

namespace fs = std::filesystem;

struct EvalHandsOptions {
  std::vector<std::string> backgrounds;
  std::string seeds = "500-519";
  int frames = 30;
  std::vector<std::string> sequences;
  std::string out, hand_model;
  std::string baseline;  // a config file to compare with
  int worst = 12;
  std::string hands;    // sign-digit photos to cut hands from (default tests/data/sign-digits)
  int composites = -1;  // real-hand composites; -1: each usable hand once
  std::string run_frames;  // runs whose name contains this have every frame written
  std::string face_labels;  // the faces of the photos (default assets/background_faces.tsv)
  bool hands_alone = false;  // the rendered hands over flat grey: the stages after the skin
};

// A labelled face counts as found when a face the detector holds covers this share of it.
constexpr double kFaceFoundShare = 0.3;

// Counts of one group of frames (a photo, a skin tone, a sequence kind, or all).
struct Tally {
  int frames = 0;       // with the marker hand in view
  int tracked = 0;      // of those, with a pose
  int found = 0;        // a detected hand at the true palm
  int counted = 0;      // frames with at least one extended fingertip in the image
  int count_exact = 0;  // of those, every such tip found and nothing else
  int false_hand = 0;   // frames with a hand reported off every true hand
  int face_frames = 0;  // frames with a labelled face in view
  int on_face = 0;      // of those, with a hand reported on a face (off every true hand)
  // Labelled faces in view, summed over the frames, and of them those the face detector
  // held in that frame (a face of its own over at least kFaceFoundShare of the label).
  int faces_in_view = 0, faces_held = 0;
  // Of the counted frames whose count is not exact, why (a frame can have several):
  int unmasked = 0;  // under half of the true hand is skin in the mask
  int joined = 0;    // the skin region over the hand reaches beyond it by half its area
  int missed = 0;    // the hand found, some true tips not
  int spurious = 0;  // the hand found, tips where no true tip is
  std::vector<double> tip_errors;
  // Frames with the marker in view and no pose, by the pose stage's status; of them, those
  // showing fewer than four of its extended fingertips (in the image and not hidden), no
  // hand at the true palm, the tips a pose starts from there (four true tips found and
  // none where no tip is), and the hand at the palm named the other side.
  struct Untracked {
    int frames = 0, few_in_view = 0, no_hand = 0, tips_there = 0, other_side = 0;
  };
  std::map<std::string, Untracked> untracked;

  void Add(const Tally& t) {
    frames += t.frames, tracked += t.tracked, found += t.found, counted += t.counted;
    count_exact += t.count_exact, false_hand += t.false_hand;
    face_frames += t.face_frames, on_face += t.on_face;
    faces_in_view += t.faces_in_view, faces_held += t.faces_held;
    unmasked += t.unmasked, joined += t.joined, missed += t.missed, spurious += t.spurious;
    tip_errors.insert(tip_errors.end(), t.tip_errors.begin(), t.tip_errors.end());
    for (const auto& [status, u] : t.untracked) {
      Untracked& mine = untracked[status];
      mine.frames += u.frames, mine.few_in_view += u.few_in_view, mine.no_hand += u.no_hand;
      mine.tips_there += u.tips_there, mine.other_side += u.other_side;
    }
  }
};

// The worst frame of a run, kept for the mosaic.
struct WorstFrame {
  double badness = -1;
  cv::Mat thumbnail;
};

// A frame as the chain saw it, at its size: `skin` (the chain's skin mask at the frame's
// size) tinted red, the true hands outlined in green, the labelled faces in magenta, the
// fingertips in yellow and each hand's palm disc in cyan.
cv::Mat Overlay(const cv::Mat& bgr, const cv::Mat& truth_mask, const cv::Mat& skin,
                const std::vector<Hand>& hands, const std::vector<cv::Rect>& faces) {
  cv::Mat view = bgr.clone();
  cv::Mat tinted;
  cv::addWeighted(view, 0.55, cv::Mat(view.size(), CV_8UC3, cv::Scalar(0, 0, 255)), 0.45, 0,
                  tinted);
  tinted.copyTo(view, skin);
  std::vector<std::vector<cv::Point>> outline;
  cv::findContours(truth_mask.clone(), outline, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::drawContours(view, outline, -1, cv::Scalar(0, 255, 0), 2);
  for (const cv::Rect& face : faces) cv::rectangle(view, face, cv::Scalar(255, 0, 255), 2);
  for (const Hand& hand : hands) {
    cv::circle(view, hand.palm_center, cvRound(hand.palm_radius), cv::Scalar(255, 255, 0), 1);
    for (const Fingertip& tip : hand.fingertips)
      cv::circle(view, tip.position, 5, cv::Scalar(0, 255, 255), -1);
  }
  return view;
}

cv::Mat Thumbnail(const cv::Mat& bgr, const cv::Mat& truth_mask, const cv::Mat& skin,
                  const std::vector<Hand>& hands, const std::vector<cv::Rect>& faces,
                  const std::string& label) {
  cv::Mat small;
  cv::resize(Overlay(bgr, truth_mask, skin, hands, faces), small, cv::Size(320, 240), 0, 0,
             cv::INTER_AREA);
  cv::rectangle(small, {0, 0, 320, 18}, cv::Scalar(0, 0, 0), -1);
  cv::putText(small, label, {4, 13}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(255, 255, 255));
  return small;
}

// Frames since the run began, in groups: what a still camera's background model has
// learned by then differs (vision/still_background).
constexpr int kTimeGroups = 3;
const char* const kTimeGroupNames[kTimeGroups] = {"frames 00-02", "frames 03-09", "frames 10-"};
int TimeGroup(int frame) { return frame < 3 ? 0 : frame < 10 ? 1 : 2; }

struct RunResult {
  Tally tally;
  std::array<Tally, kTimeGroups> by_time;
  WorstFrame worst;
  cv::Mat paired;  // a baseline's worst frame as the config under test saw it
};

// The labelled faces of the run's photo in the frame: those at least half inside it.
std::vector<cv::Rect> FacesInView(const SceneGenerator& generator, const FaceLabels& labels) {
  const auto it = labels.find(fs::path(generator.background_photo()).filename().string());
  return it == labels.end() ? std::vector<cv::Rect>() : generator.PhotoBoxesInFrame(it->second);
}

// How a skin mask covers a true hand (CV_8UC1 masks of one size): the share of the hand
// that is skin, and the skin of the regions over the hand beyond `near_hand` (the hand
// grown a little) as a share of the hand's area.
struct MaskCover {
  double recall = 0, spill = 0;
};
MaskCover CoverOf(const cv::Mat& skin, const cv::Mat& hand, const cv::Mat& near_hand) {
  cv::Mat labels;
  const int n = cv::connectedComponents(skin, labels, 8, CV_32S);
  std::vector<uint8_t> over_hand(static_cast<size_t>(n), 0);
  long hand_area = 0, covered = 0, spill = 0;
  for (int y = 0; y < skin.rows; ++y)
    for (int x = 0; x < skin.cols; ++x) {
      if (!hand.at<uint8_t>(y, x)) continue;
      ++hand_area;
      const int l = labels.at<int>(y, x);
      if (l > 0) ++covered, over_hand[static_cast<size_t>(l)] = 1;
    }
  for (int y = 0; y < skin.rows; ++y)
    for (int x = 0; x < skin.cols; ++x)
      spill += !near_hand.at<uint8_t>(y, x) && over_hand[static_cast<size_t>(labels.at<int>(y, x))];
  if (hand_area == 0) return {};
  return {static_cast<double>(covered) / hand_area, static_cast<double>(spill) / hand_area};
}

// One frame under one config: its counts, how bad it is, and what the thumbnail shows.
struct FrameJudgement {
  Tally tally;
  double badness = -1;  // -1: the marker hand is out of view
  std::string flags;
  cv::Mat skin;  // the chain's skin mask at the frame's size
};

// One JSON line of OUT/frames.jsonl: what the first config made of a frame with the
// marker hand in view, against the truth.
std::string FrameLine(const std::string& run, int frame, const FrameScore& s,
                      const MarkerPosePipeline& pipeline, const HandTruth& marker,
                      bool false_hand, bool on_face) {
  nlohmann::ordered_json truth = nlohmann::ordered_json::array();
  for (size_t f = 0; f < 5; ++f) {
    const cv::Point2d& p = marker.fingertips_2d[f];
    truth.push_back({{"finger", std::string(kFingerNames[f])},
                     {"at", {RoundTo(p.x, 0.1), RoundTo(p.y, 0.1)}},
                     {"extended", marker.extended[f]},
                     {"visible", marker.visible[f]},
                     {"matched", s.matched_truth[f]}});
  }
  nlohmann::ordered_json line = {{"run", run},
                                 {"frame", frame},
                                 {"tracked", pipeline.pose().tracked()},
                                 {"status", std::string(PoseStatusName(pipeline.pose().status))},
                                 {"hand_found", s.hand_found},
                                 {"expected", s.expected},
                                 {"matched", s.matched},
                                 {"spurious", s.spurious},
                                 {"truth", truth},
                                 {"palm", PointJson(marker.palm_2d)},
                                 {"false_hand", false_hand},
                                 {"on_face", on_face}};
  line["hand"] = s.hand_index >= 0 ? HandJson(pipeline.hands()[s.hand_index])
                                   : nlohmann::ordered_json(nullptr);
  return line.dump();
}

// Runs `configs` side by side over the same rendered frames (results in that order). With
// two, result 1 is a baseline, and its worst frame is also kept as config 0 saw it
// (RunResult::paired). The first config's frames with the marker in view are appended to
// `frame_lines`, one JSON line each. With `frames_dir` set, every frame as the first config
// saw it is written there (fNNN.png). With `hands_alone` the chains see the rendered hands
// over flat grey (their exact masks), the room gone.
std::vector<RunResult> EvaluateRun(const SynthParams& params, uint64_t seed, int frames,
                                   const std::vector<const Config*>& configs,
                                   const HandModel& model, const FaceLabels& labels,
                                   const std::string& label, std::string* frame_lines,
                                   const std::string& frames_dir, bool hands_alone) {
  SceneGenerator generator(params, seed);
  const std::vector<cv::Rect> faces = FacesInView(generator, labels);
  const CameraModel camera = CameraOf(generator.camera());
  std::vector<std::unique_ptr<MarkerPosePipeline>> pipelines;
  for (const Config* config : configs)
    pipelines.push_back(std::make_unique<MarkerPosePipeline>(*config, model, camera, true));
  std::vector<RunResult> results(configs.size());
  cv::Mat bgr, mask, near_truth, alone;
  FrameTruth truth;
  const cv::Mat grow = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9));
  std::vector<FrameJudgement> judged(configs.size());
  for (int i = 0; i < frames; ++i) {
    generator.Render(i, &bgr, &mask, &truth);
    if (hands_alone) KeepHandsAlone(mask, &bgr, &alone);
    // A hand reported where no true hand is: its palm centre off every hand's mask.
    cv::dilate(mask, near_truth, grow);
    const HandTruth& marker = truth.hands.front();
    for (size_t c = 0; c < configs.size(); ++c) {
      MarkerPosePipeline& pipeline = *pipelines[c];
      pipeline.Process(bgr, truth.t, label);
      FrameJudgement& j = judged[c];
      j = FrameJudgement{};
      Tally& t = j.tally;
      bool false_hand = false, on_face = false;
      for (const Hand& hand : pipeline.hands()) {
        const cv::Point p(std::clamp(cvRound(hand.palm_center.x), 0, mask.cols - 1),
                          std::clamp(cvRound(hand.palm_center.y), 0, mask.rows - 1));
        if (near_truth.at<uint8_t>(p) != 0) continue;
        false_hand = true;
        for (const cv::Rect& face : faces) on_face |= face.contains(p);
      }
      t.false_hand += false_hand;
      t.face_frames += !faces.empty();
      t.on_face += on_face;
      // The labelled faces are clipped to the frame already; the held ones are in the
      // chain's working pixels.
      std::vector<cv::Rect> held = pipeline.extractor().faces().faces();
      const double to_frame = 1 / pipeline.extractor().working_scale();
      for (cv::Rect& h : held)
        h = cv::Rect(cvRound(h.x * to_frame), cvRound(h.y * to_frame),
                     cvRound(h.width * to_frame), cvRound(h.height * to_frame));
      t.faces_in_view += static_cast<int>(faces.size());
      for (const cv::Rect& label_box : faces)
        t.faces_held += std::any_of(held.begin(), held.end(), [&](const cv::Rect& h) {
          return (h & label_box).area() >= kFaceFoundShare * label_box.area();
        });
      if (marker.in_view) {
        ++t.frames;
        const bool tracked = pipeline.pose().tracked();
        t.tracked += tracked;
        const FrameScore s = ScoreFrame(pipeline.hands(), marker, truth.intrinsics);
        if (c == 0)
          *frame_lines += FrameLine(label, i, s, pipeline, marker, false_hand, on_face) + "\n";
        t.found += s.hand_found;
        if (!tracked) {
          Tally::Untracked& u = t.untracked[std::string(PoseStatusName(pipeline.pose().status))];
          ++u.frames;
          int in_view = 0;
          for (int f = 0; f < 5; ++f) in_view += marker.extended[f] && marker.visible[f];
          u.few_in_view += in_view < 4;
          u.no_hand += !s.hand_found;
          u.tips_there += s.hand_found && s.matched >= 4 && s.spurious == 0;
          const HandSide side =
              s.hand_found ? pipeline.hands()[s.hand_index].side : HandSide::kUnknown;
          u.other_side += side != HandSide::kUnknown && side != pipeline.marker_side();
        }
        const bool exact = s.hand_found && s.matched == s.expected && s.spurious == 0;
        if (s.expected > 0) {
          ++t.counted;
          t.count_exact += exact;
        }
        t.tip_errors.insert(t.tip_errors.end(), s.tip_errors_px.begin(), s.tip_errors_px.end());
        // Skin off the hands, as a share of the frame, orders frames of equal failures (the
        // skin mask is at working resolution: small frames are upsampled).
        cv::Mat spill;
        cv::resize(pipeline.extractor().mask(), j.skin, mask.size(), 0, 0, cv::INTER_NEAREST);
        cv::bitwise_and(j.skin, ~near_truth, spill);
        if (s.expected > 0 && !exact) {
          const MaskCover cover = CoverOf(j.skin, mask, near_truth);
          t.unmasked += cover.recall < 0.5;
          t.joined += cover.spill > 0.5;
          t.missed += s.hand_found && s.matched < s.expected;
          t.spurious += s.hand_found && s.spurious > 0;
        }
        j.badness = 2.0 * !tracked + !exact + false_hand + on_face +
                    static_cast<double>(cv::countNonZero(spill)) / spill.total();
        j.flags = std::string(tracked ? "" : " lost") + (exact ? "" : " count") +
                  (false_hand ? " false" : "") + (on_face ? " face" : "");
      }
      results[c].tally.Add(t);
      results[c].by_time[TimeGroup(i)].Add(t);
    }
    if (!frames_dir.empty()) {
      cv::Mat skin;
      cv::resize(pipelines[0]->extractor().mask(), skin, mask.size(), 0, 0, cv::INTER_NEAREST);
      char name[16];
      std::snprintf(name, sizeof name, "f%03d.png", i);
      WritePngAtomically(Overlay(bgr, mask, skin, pipelines[0]->hands(), faces),
                         (fs::path(frames_dir) / name).string());
    }
    const auto thumbnail = [&](size_t c, const std::string& prefix) {
      return Thumbnail(bgr, mask, judged[c].skin, pipelines[c]->hands(), faces,
                       prefix + label + " f" + std::to_string(i) + judged[c].flags);
    };
    for (size_t c = 0; c < configs.size(); ++c) {
      if (judged[c].badness <= results[c].worst.badness) continue;
      results[c].worst.badness = judged[c].badness;
      results[c].worst.thumbnail = thumbnail(c, c == 1 ? "before: " : "");
      if (c == 1) results[c].paired = thumbnail(0, "after: ");
    }
  }
  return results;
}

nlohmann::ordered_json TallyJson(const Tally& t) {
  return {{"frames_in_view", t.frames},
          {"pose_tracked", RoundTo(Percent(t.tracked, t.frames) / 100, 0.0001)},
          {"hand_found", RoundTo(Percent(t.found, t.frames) / 100, 0.0001)},
          {"count_frames", t.counted},
          {"count_exact", RoundTo(Percent(t.count_exact, t.counted) / 100, 0.0001)},
          {"median_tip_error_px",
           t.tip_errors.empty() ? nlohmann::ordered_json()
                                : nlohmann::ordered_json(RoundTo(Median(t.tip_errors), 0.01))},
          {"false_hand_frames", t.false_hand},
          {"face_frames", t.face_frames},
          {"hand_on_face_frames", t.on_face},
          {"labelled_faces_in_view", t.faces_in_view},
          {"labelled_faces_found", t.faces_held},
          {"inexact_unmasked", t.unmasked},
          {"inexact_joined", t.joined},
          {"inexact_tips_missed", t.missed},
          {"inexact_tips_spurious", t.spurious}};
}

nlohmann::ordered_json UntrackedJson(const Tally& t) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [status, u] : t.untracked)
    out[status] = {{"frames", u.frames},
                   {"few_in_view", u.few_in_view},
                   {"no_hand", u.no_hand},
                   {"tips_there", u.tips_there},
                   {"other_side", u.other_side}};
  return out;
}

// Why the pose was not tracked: the pose stage's statuses, most frames first.
void UntrackedRows(const Tally& t, std::ostringstream* table) {
  *table << "\n| why no pose | frames | under four tips in view | no hand at the palm | "
            "four true tips, none spurious | hand named the other side |\n"
            "|---|---|---|---|---|---|\n";
  std::vector<std::pair<std::string, Tally::Untracked>> rows(t.untracked.begin(),
                                                               t.untracked.end());
  std::stable_sort(rows.begin(), rows.end(),
                   [](const auto& a, const auto& b) { return a.second.frames > b.second.frames; });
  char line[256];
  for (const auto& [status, u] : rows) {
    std::snprintf(line, sizeof line, "| %s | %d | %d | %d | %d | %d |\n", status.c_str(),
                  u.frames, u.few_in_view, u.no_hand, u.tips_there, u.other_side);
    *table << line;
  }
}

// How often the face detector held the labelled faces in view, per group.
void FaceRows(const std::map<std::string, Tally>& groups, std::ostringstream* table) {
  *table << "\n| faces | labelled faces in view (over the frames) | held by the face detector |\n"
            "|---|---|---|\n";
  char line[256];
  for (const auto& [name, t] : groups) {
    std::snprintf(line, sizeof line, "| %s | %d | %.1f %% |\n", name.c_str(), t.faces_in_view,
                  Percent(t.faces_held, t.faces_in_view));
    *table << line;
  }
}

// Why counts were not exact, per group: the frames can have several reasons.
void InexactRows(const std::map<std::string, Tally>& groups, std::ostringstream* table) {
  *table << "\n| why not exact | counted | not exact | hand under half in the mask | "
            "joined to the room | tips missed | tips spurious |\n|---|---|---|---|---|---|---|\n";
  char line[256];
  for (const auto& [name, t] : groups) {
    const int inexact = t.counted - t.count_exact;
    std::snprintf(line, sizeof line, "| %s | %d | %d | %.1f %% | %.1f %% | %.1f %% | %.1f %% |\n",
                  name.c_str(), t.counted, inexact, Percent(t.unmasked, inexact),
                  Percent(t.joined, inexact), Percent(t.missed, inexact),
                  Percent(t.spurious, inexact));
    *table << line;
  }
}

void TableRows(const std::string& what, const std::map<std::string, Tally>& groups,
               std::ostringstream* table) {
  *table << "\n| " << what
         << " | frames | pose tracked | hand found | exact count | tip err median px | "
            "frames with a false hand | frames with a face | hand on a face |\n"
            "|---|---|---|---|---|---|---|---|---|\n";
  char line[320], error[32], on_face[32];
  for (const auto& [name, t] : groups) {
    std::snprintf(error, sizeof error, "%.2f", Median(t.tip_errors));
    if (t.tip_errors.empty()) std::snprintf(error, sizeof error, "-");
    std::snprintf(on_face, sizeof on_face, "%.1f %%", Percent(t.on_face, t.face_frames));
    if (t.face_frames == 0) std::snprintf(on_face, sizeof on_face, "-");
    std::snprintf(line, sizeof line,
                  "| %s | %d | %.1f %% | %.1f %% | %.1f %% | %s | %d | %d | %s |\n", name.c_str(),
                  t.frames, Percent(t.tracked, t.frames), Percent(t.found, t.frames),
                  Percent(t.count_exact, t.counted), error, t.false_hand, t.face_frames, on_face);
    *table << line;
  }
}

// Thumbnails in rows of four, in order.
cv::Mat Tile(const std::vector<cv::Mat>& thumbnails) {
  const int columns = 4, rows = std::max<int>(1, (static_cast<int>(thumbnails.size()) + 3) / 4);
  cv::Mat mosaic(rows * 240, columns * 320, CV_8UC3, cv::Scalar(40, 40, 40));
  for (size_t i = 0; i < thumbnails.size(); ++i)
    if (!thumbnails[i].empty())
      thumbnails[i].copyTo(mosaic(cv::Rect(static_cast<int>(i % columns) * 320,
                                           static_cast<int>(i / columns) * 240, 320, 240)));
  return mosaic;
}

// The worst frames of the `count` worst runs; with `pairs`, each beside its pair.
cv::Mat Mosaic(const std::vector<RunResult>& runs, int count, bool pairs) {
  std::vector<const RunResult*> order;
  for (const RunResult& r : runs) order.push_back(&r);
  std::sort(order.begin(), order.end(), [](const RunResult* a, const RunResult* b) {
    return a->worst.badness > b->worst.badness;
  });
  std::vector<cv::Mat> thumbnails;
  for (const RunResult* r : order) {
    if (static_cast<int>(thumbnails.size()) >= count) break;
    thumbnails.push_back(r->worst.thumbnail);
    if (pairs) thumbnails.push_back(r->paired);
  }
  return Tile(thumbnails);
}

// Real hands over the pool (synth/hand_composite): single images, so the chain runs as
// for a photo (no background model, faces searched on each).
struct CompositeTally {
  int frames = 0, found = 0, exact = 0, false_hand = 0, face_frames = 0, on_face = 0;
  void Add(const CompositeTally& t) {
    frames += t.frames, found += t.found, exact += t.exact, false_hand += t.false_hand;
    face_frames += t.face_frames, on_face += t.on_face;
  }
};

struct CompositeResults {
  CompositeTally all;
  std::map<std::string, CompositeTally> by_fingers;
  std::vector<RunResult> worst;  // one "run" per failed composite, for the mosaic (config 0)
};

// Composite i pastes hand i (of `hands`, in turn) over photo i (in turn), its draws from
// the seed; each config in `configs` judges the same composites.
std::vector<CompositeResults> EvaluateComposites(const std::vector<HandCutout>& hands,
                                                 const std::vector<std::string>& photos,
                                                 const FaceLabels& labels, uint64_t seed,
                                                 int count,
                                                 const std::vector<const Config*>& configs) {
  std::vector<cv::Mat> images(photos.size());
  std::vector<CompositeResults> results(configs.size());
  std::vector<std::unique_ptr<HandFeatureExtractor>> extractors;
  for (const Config* config : configs)
    extractors.push_back(std::make_unique<HandFeatureExtractor>(config->features));
  const cv::Mat grow = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(9, 9));
  std::vector<Hand> found;
  cv::Mat near_truth, skin;
  for (int i = 0; i < count; ++i) {
    const size_t p = static_cast<size_t>(i) % photos.size();
    if (images[p].empty()) images[p] = LoadBgrImage(photos[p]);
    const std::string photo_name = fs::path(photos[p]).filename().string();
    const auto faces = labels.find(photo_name);
    const HandCutout& hand = hands[static_cast<size_t>(i) % hands.size()];
    const HandComposite composite = ComposeHand(
        hand, images[p], faces == labels.end() ? std::vector<cv::Rect>() : faces->second,
        CompositeParams(), synth_random::Hash(seed, 0x636f6d70u, static_cast<uint64_t>(i)));
    cv::dilate(composite.mask, near_truth, grow);
    for (size_t c = 0; c < configs.size(); ++c) {
      extractors[c]->Process(composite.bgr, &found, false);
      CompositeTally t;
      t.frames = 1;
      t.face_frames = !composite.faces.empty();
      const Hand* on_hand = nullptr;
      for (const Hand& h : found) {
        const cv::Point at(std::clamp(cvRound(h.palm_center.x), 0, near_truth.cols - 1),
                           std::clamp(cvRound(h.palm_center.y), 0, near_truth.rows - 1));
        if (composite.mask.at<uint8_t>(at) != 0 && !on_hand) on_hand = &h;
        if (near_truth.at<uint8_t>(at) != 0) continue;
        t.false_hand = 1;
        for (const cv::Rect& face : composite.faces) t.on_face |= face.contains(at);
      }
      t.found = on_hand != nullptr;
      t.exact = on_hand && ExtendedFingers(*on_hand) == composite.fingers;
      CompositeResults& r = results[c];
      r.all.Add(t);
      r.by_fingers[std::to_string(composite.fingers) + " fingers"].Add(t);
      RunResult frame;
      frame.worst.badness = 2.0 * !t.found + !t.exact + t.false_hand + t.on_face;
      if (c == 0 && frame.worst.badness > 0) {  // only the first config's mosaic is drawn
        cv::resize(extractors[c]->mask(), skin, composite.mask.size(), 0, 0, cv::INTER_NEAREST);
        const std::string label = photo_name + " " + fs::path(hand.name).parent_path().filename().string() +
                                  "/" + fs::path(hand.name).filename().string() + " found " +
                                  std::to_string(on_hand ? ExtendedFingers(*on_hand) : 0) + "/" +
                                  std::to_string(composite.fingers);
        frame.worst.thumbnail = Thumbnail(composite.bgr, composite.mask, skin, found,
                                          composite.faces, label);
        r.worst.push_back(std::move(frame));
      }
    }
  }
  return results;
}

nlohmann::ordered_json CompositeJson(const CompositeTally& t) {
  return {{"composites", t.frames},
          {"hand_found", RoundTo(Percent(t.found, t.frames) / 100, 0.0001)},
          {"count_exact", RoundTo(Percent(t.exact, t.frames) / 100, 0.0001)},
          {"false_hand_frames", t.false_hand},
          {"face_frames", t.face_frames},
          {"hand_on_face_frames", t.on_face}};
}

void CompositeRows(const std::string& what, const std::map<std::string, CompositeTally>& groups,
                   std::ostringstream* table) {
  *table << "\n| " << what
         << " | composites | hand found | exact count | frames with a false hand | "
            "frames with a face | hand on a face |\n|---|---|---|---|---|---|---|\n";
  char line[256], on_face[32];
  for (const auto& [name, t] : groups) {
    std::snprintf(on_face, sizeof on_face, "%.1f %%", Percent(t.on_face, t.face_frames));
    if (t.face_frames == 0) std::snprintf(on_face, sizeof on_face, "-");
    std::snprintf(line, sizeof line, "| %s | %d | %.1f %% | %.1f %% | %d | %d | %s |\n",
                  name.c_str(), t.frames, Percent(t.found, t.frames), Percent(t.exact, t.frames),
                  t.false_hand, t.face_frames, on_face);
    *table << line;
  }
}

int RunEvalHands(const EvalHandsOptions& options, const Config& config) {
  const std::vector<std::string> photos = ResolveBackgrounds(options.backgrounds);
  const auto [first_seed, last_seed] = ParseSeedRange(options.seeds, "eval-hands");
  if (options.frames < 1) throw InputError("eval-hands: --frames must be at least 1");
  if (options.composites < -1)
    throw InputError("eval-hands: --composites must be 0 or more");
  std::vector<HandCutout> cutouts;
  if (options.composites != 0) {
    const std::string hands =
        options.hands.empty() ? DataPath("tests/data/sign-digits") : options.hands;
    cutouts = LoadSignDigitHands(hands);
    if (cutouts.empty()) throw InputError(hands + ": no hand cuts out of these photos");
  }
  const HandModel model = LoadHandModel(options.hand_model);
  const FaceLabels labels = LoadFaceLabels(options.face_labels);
  std::vector<const Config*> configs = {&config};
  Config baseline;
  if (!options.baseline.empty()) {
    baseline = LoadConfig(options.baseline);
    configs.push_back(&baseline);
  }
  CreateOutputDirectory(options.out);

  std::map<std::string, Tally> by_photo, by_tone, by_sequence, by_time;
  Tally all, all_baseline;
  std::vector<RunResult> worst, worst_baseline;
  std::string frame_lines;
  const bool progress = isatty(STDERR_FILENO) != 0;
  const std::vector<PoolRun> pool = PoolRuns(photos, first_seed, last_seed, options.sequences);
  const int runs = static_cast<int>(pool.size());
  int done = 0;
  for (const PoolRun& run : pool) {
    std::string frames_dir;
    if (!options.run_frames.empty() && run.label.find(options.run_frames) != std::string::npos) {
      frames_dir = (fs::path(options.out) / "runs" / run.label).string();
      fs::create_directories(frames_dir);
    }
    std::vector<RunResult> r = EvaluateRun(PoolRunParams(config.synth, run), run.seed,
                                           options.frames, configs, model, labels, run.label,
                                           &frame_lines, frames_dir, options.hands_alone);
    const RunResult& main = r[0];
    by_photo[run.photo_name].Add(main.tally);
    by_tone["type " + std::to_string(run.skin_tone)].Add(main.tally);
    by_sequence[run.sequence].Add(main.tally);
    for (int g = 0; g < kTimeGroups; ++g) by_time[kTimeGroupNames[g]].Add(main.by_time[g]);
    all.Add(main.tally);
    if (r.size() > 1) {
      all_baseline.Add(r[1].tally);
      worst_baseline.push_back(std::move(r[1]));
    }
    worst.push_back(std::move(r[0]));
    if (progress) std::cerr << "\reval-hands: run " << ++done << "/" << runs << std::flush;
  }
  if (progress) std::cerr << "\n";
  const int composite_count =
      options.composites < 0 ? static_cast<int>(cutouts.size()) : options.composites;
  std::vector<CompositeResults> composites;
  if (composite_count > 0)
    composites = EvaluateComposites(cutouts, photos, labels, first_seed, composite_count, configs);

  nlohmann::ordered_json summary = {{"seeds", options.seeds},
                                    {"frames_per_run", options.frames},
                                    {"runs", runs},
                                    {"photos", photos.size()}};
  summary["hands_alone"] = options.hands_alone;
  summary["all"] = TallyJson(all);
  summary["untracked"] = UntrackedJson(all);
  if (!options.baseline.empty()) summary["baseline"] = TallyJson(all_baseline);
  for (const auto& [key, groups] : {std::pair{"by_photo", &by_photo},
                                    {"by_skin_tone", &by_tone},
                                    {"by_sequence", &by_sequence},
                                    {"by_time", &by_time}})
    for (const auto& [name, t] : *groups) summary[key][name] = TallyJson(t);
  std::ostringstream table;
  TableRows("all", {{"all runs", all}}, &table);
  if (!options.baseline.empty())
    TableRows("baseline", {{fs::path(options.baseline).filename().string(), all_baseline}},
              &table);
  InexactRows({{"all runs", all}}, &table);
  UntrackedRows(all, &table);
  FaceRows({{"all runs", all}}, &table);
  TableRows("sequence", by_sequence, &table);
  TableRows("since the run began", by_time, &table);
  TableRows("skin tone", by_tone, &table);
  TableRows("background", by_photo, &table);
  if (!composites.empty()) {
    summary["composites"] = CompositeJson(composites[0].all);
    if (composites.size() > 1) summary["composites_baseline"] = CompositeJson(composites[1].all);
    for (const auto& [name, t] : composites[0].by_fingers)
      summary["composites_by_fingers"][name] = CompositeJson(t);
    std::map<std::string, CompositeTally> overall = {{"real hands", composites[0].all}};
    if (composites.size() > 1)
      overall[fs::path(options.baseline).filename().string()] = composites[1].all;
    CompositeRows("real-hand composites", overall, &table);
    CompositeRows("composite fingers", composites[0].by_fingers, &table);
  }

  const fs::path out(options.out);
  WritePngAtomically(Mosaic(worst, options.worst, false), (out / "worst.png").string());
  if (!options.baseline.empty())
    WritePngAtomically(Mosaic(worst_baseline, options.worst, true),
                       (out / "before-after.png").string());
  if (!composites.empty())
    WritePngAtomically(Mosaic(composites[0].worst, options.worst, false),
                       (out / "composites-worst.png").string());
  WriteFileAtomically((out / "summary.json").string(), summary.dump(2) + "\n");
  WriteFileAtomically((out / "table.md").string(), table.str());
  WriteFileAtomically((out / "frames.jsonl").string(), frame_lines);
  std::cout << table.str();
  return 0;
}

}  // namespace

void AddEvalHandsCommand(CLI::App& app, int* exit_code) {
  auto common = std::make_shared<CommonOptions>();
  auto options = std::make_shared<EvalHandsOptions>();
  CLI::App* command = AddCommand(
      app, "eval-hands",
      "hand extraction and the marker pose on synthetic scenes over a pool of photos", common,
      exit_code, [options](const Config& config) { return RunEvalHands(*options, config); });
  command->add_option("--background", options->backgrounds,
                      "background photo(s) or folder(s) of photos (default: assets/backgrounds)");
  command->add_option("--seeds", options->seeds, "seed or FIRST-LAST (default 500-519)");
  command->add_option("--frames", options->frames, "frames per run (default 30)");
  command->add_option("--sequence", options->sequences,
                      "sequence kind(s) (default: smooth static fast flip leave two-hands)");
  command->add_option("--baseline", options->baseline,
                      "a config file run side by side: its figures, and OUT/before-after.png "
                      "(its worst frames beside the same frames under --config)")
      ->check(CLI::ExistingFile);
  command->add_option("--worst", options->worst,
                      "frames in the mosaic of the worst runs (default 12)");
  command->add_option("--out", options->out,
                      "folder for summary.json, table.md, frames.jsonl, worst.png")
      ->required();
  command->add_option("--hands", options->hands,
                      "sign-digit photos (<digit>/ folders) whose hands are pasted over the "
                      "pool (default: tests/data/sign-digits)");
  command->add_option("--composites", options->composites,
                      "real-hand composites (default: each hand once; 0: none)");
  command->add_option("--run-frames", options->run_frames,
                      "write every frame of the runs whose name contains this text to "
                      "OUT/runs/<run>/ (skin tinted red, truth in green, palm in cyan)");
  command->add_option("--face-labels", options->face_labels,
                      "the labelled faces of the photos, a line each: file name, tab, "
                      "x,y,width,height boxes (default: assets/background_faces.tsv)");
  command->add_flag("--hands-alone", options->hands_alone,
                    "the rendered hands over flat grey (their exact masks, no room): what the "
                    "stages after the skin mask make of them; the composites are unchanged");
  AddHandModelOption(command, &options->hand_model);
}

}  // namespace handar
