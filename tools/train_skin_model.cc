// Trains the learned skin model (vision/skin_model.h, docs/vision.md "Learned colour"):
// histograms of quantised BGR colour over hand pixels and over room pixels, smoothed, and
// their log ratio written as a table. Hand pixels come from the sign-digit hands (real
// skin) and from rendered synthetic hands of all six skin tones; room pixels from the
// pool's tuning photos, labelled faces left out. Each source is seen under several
// gains and colour casts, so the table holds for lights the photos do not show.
//
//   handar_train_skin_model --photos DIR --hands DIR --out FILE [--report]
//
// --report: the two folds of the tuning photos and hands (even and odd in name order),
// each trained on one and measured on the other: hand and room pixel rates per
// threshold, beside the colour box's.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/errors.h"
#include "synth/background_pool.h"
#include "synth/hand_composite.h"
#include "synth/scene_generator.h"
#include "synth/scene_random.h"
#include "vision/skin_model.h"
#include "vision/skin_segmenter.h"

namespace fs = std::filesystem;
using namespace handar;

namespace {

using Hist = std::vector<double>;

// The lights every source is seen under: a gain and a cast (blue and red factors).
struct Light {
  double gain, blue, red;
};
const std::vector<Light>& Lights() {
  static const std::vector<Light> lights = {{1.0, 1.0, 1.0},  {0.6, 1.0, 1.0},   {1.3, 1.0, 1.0},
                                            {0.9, 0.85, 1.1}, {0.9, 1.12, 0.9}, {0.4, 1.0, 1.0}};
  return lights;
}

cv::Mat UnderLight(const cv::Mat& bgr, const Light& light) {
  cv::Mat out;
  bgr.convertTo(out, CV_32FC3);
  cv::multiply(out, cv::Scalar(light.gain * light.blue, light.gain, light.gain * light.red), out);
  out.convertTo(out, CV_8UC3);
  return out;
}

void AddPixels(const cv::Mat& bgr, const cv::Mat& mask, double weight, Hist* hist) {
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const uint8_t* m = mask.ptr<uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x)
      if (m[x]) (*hist)[SkinModel::Index(p[x][0], p[x][1], p[x][2])] += weight;
  }
}

// The hand's pixels away from its rim (blended with the wall there).
cv::Mat Core(const cv::Mat& mask) {
  cv::Mat core;
  cv::erode(mask, core, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5)));
  return core;
}

struct Sources {
  std::vector<std::string> photos;
  std::vector<HandCutout> hands;
  FaceLabels faces;
};

// The photo at most 640 px wide, and its non-face pixels.
std::pair<cv::Mat, cv::Mat> RoomPixels(const std::string& path, const FaceLabels& faces) {
  cv::Mat photo = cv::imread(path, cv::IMREAD_COLOR);
  if (photo.empty()) throw InputError("cannot read " + path);
  cv::Mat room(photo.size(), CV_8U, cv::Scalar(255));
  const auto it = faces.find(fs::path(path).filename().string());
  if (it != faces.end())
    for (const cv::Rect& f : it->second) {
      // Forehead to neck and the ears.
      const cv::Rect grown(f.x - f.width / 2, f.y - f.height / 3, f.width * 2, f.height * 2);
      cv::rectangle(room, grown & cv::Rect(0, 0, photo.cols, photo.rows), cv::Scalar(0), cv::FILLED);
    }
  if (photo.cols > 640) {
    const double s = 640.0 / photo.cols;
    cv::resize(photo, photo, cv::Size(), s, s, cv::INTER_AREA);
    cv::resize(room, room, photo.size(), 0, 0, cv::INTER_NEAREST);
  }
  return {photo, room};
}

// Hand and room histograms of the photos and hands whose index has parity `fold` (-1: all).
void Accumulate(const Sources& s, int fold, Hist* hand, Hist* room) {
  hand->assign(SkinModel::kBins, 0);
  room->assign(SkinModel::kBins, 0);
  Hist real(SkinModel::kBins, 0), synth(SkinModel::kBins, 0);
  for (size_t i = 0; i < s.photos.size(); ++i) {
    if (fold >= 0 && static_cast<int>(i % 2) != fold) continue;
    const auto [photo, mask] = RoomPixels(s.photos[i], s.faces);
    for (const Light& light : Lights()) AddPixels(UnderLight(photo, light), mask, 1, room);
    // Rendered hands over this photo, every skin tone.
    for (int tone = 1; tone <= 6; ++tone) {
      SynthParams params;
      params.backgrounds = {s.photos[i]};
      params.skin_tone = tone;
      params.sequence = "smooth";
      SceneGenerator generator(params, 100 + i * 7 + tone);
      for (int frame = 0; frame < 60; frame += 30) {
        cv::Mat bgr, hand_mask;
        FrameTruth truth;
        generator.Render(frame, &bgr, &hand_mask, &truth);
        AddPixels(bgr, Core(hand_mask), 1, &synth);
      }
    }
  }
  for (size_t i = 0; i < s.hands.size(); ++i) {
    if (fold >= 0 && static_cast<int>(i % 2) != fold) continue;
    const cv::Mat core = Core(s.hands[i].mask);
    for (const Light& light : Lights()) AddPixels(UnderLight(s.hands[i].bgr, light), core, 1, &real);
  }
  // Real and rendered skin weigh the same.
  double real_sum = 0, synth_sum = 0;
  for (int b = 0; b < SkinModel::kBins; ++b) real_sum += real[b], synth_sum += synth[b];
  for (int b = 0; b < SkinModel::kBins; ++b)
    (*hand)[b] = real[b] / std::max(1.0, real_sum) + synth[b] / std::max(1.0, synth_sum);
}

// Rates of pixels the model (threshold t) and the box call skin.
struct Rates {
  double hand_real = 0, hand_synth = 0, room = 0;
};

void Report(const Sources& s, double sigma) {
  const std::vector<double> thresholds = {-3, -2, -1, -0.5, 0, 0.5, 1, 2};
  std::vector<Rates> rates(thresholds.size()), box(1);
  const SkinParams box_params;
  for (int fold = 0; fold < 2; ++fold) {
    Hist hand, room;
    Accumulate(s, fold, &hand, &room);
    const SkinModel model = SkinModel::Train(hand, room, sigma);
    // Measure on the other fold, under the plain light.
    std::vector<double> hand_real(thresholds.size()), hand_synth(thresholds.size()),
        room_px(thresholds.size());
    double box_real = 0, box_synth = 0, box_room = 0, n_real = 0, n_synth = 0, n_room = 0;
    auto count = [&](const cv::Mat& bgr, const cv::Mat& mask, std::vector<double>* into,
                     double* box_into, double* n) {
      cv::Mat ycrcb;
      cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
      for (int y = 0; y < bgr.rows; ++y)
        for (int x = 0; x < bgr.cols; ++x) {
          if (!mask.at<uint8_t>(y, x)) continue;
          const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x), q = ycrcb.at<cv::Vec3b>(y, x);
          const double score = model.Score(p[0], p[1], p[2]);
          for (size_t t = 0; t < thresholds.size(); ++t)
            if (score >= thresholds[t]) (*into)[t] += 1;
          if (q[2] >= box_params.cb_min && q[2] <= box_params.cb_max && q[1] >= box_params.cr_min &&
              q[1] <= box_params.cr_max)
            *box_into += 1;
          *n += 1;
        }
    };
    for (size_t i = 0; i < s.photos.size(); ++i) {
      if (static_cast<int>(i % 2) == fold) continue;
      const auto [photo, mask] = RoomPixels(s.photos[i], s.faces);
      count(photo, mask, &room_px, &box_room, &n_room);
      SynthParams params;
      params.backgrounds = {s.photos[i]};
      params.skin_tone = 1 + static_cast<int>(i % 6);
      SceneGenerator generator(params, 900 + i);
      cv::Mat bgr, hand_mask;
      FrameTruth truth;
      generator.Render(10, &bgr, &hand_mask, &truth);
      count(bgr, Core(hand_mask), &hand_synth, &box_synth, &n_synth);
    }
    for (size_t i = 0; i < s.hands.size(); ++i) {
      if (static_cast<int>(i % 2) == fold) continue;
      count(s.hands[i].bgr, Core(s.hands[i].mask), &hand_real, &box_real, &n_real);
    }
    for (size_t t = 0; t < thresholds.size(); ++t) {
      rates[t].hand_real += hand_real[t] / n_real / 2;
      rates[t].hand_synth += hand_synth[t] / n_synth / 2;
      rates[t].room += room_px[t] / n_room / 2;
    }
    box[0].hand_real += box_real / n_real / 2;
    box[0].hand_synth += box_synth / n_synth / 2;
    box[0].room += box_room / n_room / 2;
  }
  std::printf("sigma %.2f\n%-10s %10s %10s %10s\n", sigma, "threshold", "real hand", "synth hand",
              "room");
  for (size_t t = 0; t < thresholds.size(); ++t)
    std::printf("%-10.2f %9.1f%% %9.1f%% %9.1f%%\n", thresholds[t], 100 * rates[t].hand_real,
                100 * rates[t].hand_synth, 100 * rates[t].room);
  std::printf("%-10s %9.1f%% %9.1f%% %9.1f%%\n", "box", 100 * box[0].hand_real,
              100 * box[0].hand_synth, 100 * box[0].room);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Train the learned skin model");
  std::string photos_dir, hands_dir, out;
  bool report = false;
  double sigma = 1.0;
  app.add_option("--photos", photos_dir, "folder of room photos (the pool's tuning half)")->required();
  app.add_option("--hands", hands_dir, "sign-digit photos in <digit>/ folders")->required();
  app.add_option("--out", out, "the table to write (PNG)");
  app.add_option("--sigma", sigma, "smoothing of the histograms, bins");
  app.add_flag("--report", report, "cross-validated pixel rates instead of training");
  CLI11_PARSE(app, argc, argv);
  try {
    Sources s;
    s.photos = ResolveBackgrounds({photos_dir});
    s.hands = LoadSignDigitHands(hands_dir);
    s.faces = LoadFaceLabels();
    if (report) {
      Report(s, sigma);
      return 0;
    }
    if (out.empty()) throw InputError("--out is required unless --report");
    Hist hand, room;
    Accumulate(s, -1, &hand, &room);
    SkinModel::Train(hand, room, sigma).Save(out);
    return 0;
  } catch (const Error& e) {
    std::cerr << "handar_train_skin_model: " << e.what() << "\n";
    return static_cast<int>(e.code());
  }
}
