// The hand map (beyond 004): a small convolutional network, trained on rendered hands and
// on real hands pasted over photos of rooms (scripts/hand-net), that tells for every cell
// of a coarse grid whether it shows a hand or forearm. Colour alone cannot part a hand
// from a wall, a door or a face of its colour; the network sees the shapes around each
// cell (123 px of the 160x120 input, most of the frame) as well. Its map gates
// the colour box region by region: a skin region mostly in the map is kept whole, the
// others keep only their pixels in it, so the box still gives the outline (docs/vision.md,
// "The hand map").
//
// The network (ONNX, read with OpenCV's dnn module) takes the frame shrunk to
// kInputRows lines (its width kept in proportion, a multiple of 8) in YCrCb, each
// channel as (v - 128) / 64, and gives one logit per 2x2 cell of that input.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "core/params.h"

namespace handar {

struct HandMapParams {
  bool enabled = false;
  double threshold = 0.5;  // a cell is hand when its probability is at least this
  double grow = 2;         // the map grown by this many px (480-line frame) at its edge
  // A skin region with at least this share of its pixels in the map is kept whole (a
  // lone hand keeps the highlights and creases the network doubts); the others keep only
  // their pixels in the map (a hand joined to a wall or face parts from it). 1: every
  // region is gated pixel by pixel.
  double keep_share = 0.8;
  // The network (ONNX); empty: the bundled assets/hand_map.onnx. Not in the config file:
  // paths are given on the command line.
  std::string model;

  template <class Self, class V>
  static void Fields(Self& self, V& v) {
    v("enabled", self.enabled, "gate the skin mask by the hand map network");
    v("threshold", self.threshold, RealRange{0.01, 0.99},
      "probability at which a cell of the map is hand");
    v("grow", self.grow, RealRange{0, 32}, "growth of the map at its edge, px at 480 lines");
    v("keep_share", self.keep_share, RealRange{0, 1},
      "a skin region with this share of its pixels in the map is kept whole (1: none)");
  }
};

class HandMap {
 public:
  static constexpr int kInputRows = 120;

  // Reads the network when enabled; InputError when it cannot be read or is not a map.
  explicit HandMap(const HandMapParams& params);
  ~HandMap();
  HandMap(const HandMap&) = delete;
  HandMap& operator=(const HandMap&) = delete;

  bool enabled() const { return params_.enabled; }
  // map: CV_8UC1 of bgr's size (CV_8UC3), 255 where the network sees a hand or forearm.
  void Process(const cv::Mat& bgr, cv::Mat* map);
  // The gate: each 8-connected region of `mask` (CV_8UC1, 0/255, the size of `map`) with
  // at least keep_share of its pixels in `map` is kept whole, the others lose their
  // pixels outside it.
  void Gate(const cv::Mat& map, cv::Mat* mask);
  // The network's input size for a frame of `frame` size.
  static cv::Size InputSize(cv::Size frame);

 private:
  struct Network;  // the dnn module's net, kept out of this header
  HandMapParams params_;
  std::unique_ptr<Network> net_;
  cv::Mat small_, blob_, up_, labels_;
  std::vector<int> area_, inside_;
};

}  // namespace handar
