#include "app/hand_occluder.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <utility>

namespace handar {
namespace {

// The pixel a point of the camera frame (mm, in front of the camera) projects to.
cv::Point2f Project(const CameraModel& camera, const cv::Vec3d& c) {
  return {static_cast<float>(camera.fx() * c[0] / c[2] + camera.cx()),
          static_cast<float>(camera.fy() * c[1] / c[2] + camera.cy())};
}

}  // namespace

HandOccluder::HandOccluder(const HandOccluderParams& params, PalmRelief relief)
    : params_(params), relief_(std::move(relief)), radius_mm_(params.palm_radius_mm) {}

void HandOccluder::Build(const std::vector<Hand>& hands, const Hand* marker,
                         const std::optional<Plane>& plane, const CameraModel& camera) {
  labels_.create(camera.image_size, CV_8U);
  labels_.setTo(0);
  pointers_.clear();
  boxes_.clear();
  for (const Hand& hand : hands) {
    if (hand.contour.size() < 3 || pointers_.size() >= 254) continue;
    pointers_.push_back(&hand);
    boxes_.push_back(cv::boundingRect(hand.contour));
    const cv::Point* points = hand.contour.data();
    const int count = static_cast<int>(hand.contour.size());
    cv::fillPoly(labels_, &points, &count, 1, cv::Scalar(static_cast<double>(pointers_.size())));
  }
  Fill(pointers_, marker, plane, camera);
}

void HandOccluder::Build(const std::vector<const Hand*>& hands, const std::vector<cv::Mat>& regions,
                         const Hand* marker, const std::optional<Plane>& plane,
                         const CameraModel& camera) {
  CV_Assert(hands.size() == regions.size() && hands.size() < 255);
  labels_.create(camera.image_size, CV_8U);
  labels_.setTo(0);
  boxes_.clear();
  for (size_t i = 0; i < regions.size(); ++i) {
    CV_Assert(regions[i].type() == CV_8UC1 && regions[i].size() == camera.image_size);
    labels_.setTo(static_cast<double>(i + 1), regions[i]);
    boxes_.push_back(cv::boundingRect(regions[i]));
  }
  Fill(hands, marker, plane, camera);
}

void HandOccluder::Fill(const std::vector<const Hand*>& hands, const Hand* marker,
                        const std::optional<Plane>& plane, const CameraModel& camera) {
  depth_.create(camera.image_size, CV_32F);
  depth_.setTo(0);
  coverage_.create(camera.image_size, CV_8U);
  coverage_.setTo(0);
  if (!params_.enabled) return;
  const bool on_plane = plane && plane->tvec[2] > 0;
  // The marker hand: the one under the pose's palm centre, where the model stands, else
  // the one named; not one whose palm is more than nearer_ratio times as wide as the
  // marker's (the widest seen while measured, fading by radius_decay a frame): that is a
  // nearer hand over the marker, or joined to it when its wide palm lies over the
  // marker's (then split).
  int marker_label = 0, split_label = 0;
  if (on_plane) {
    marker_radius_px_ *= static_cast<float>(params_.radius_decay);
    const double expected = marker_radius_px_ > 0 ? marker_radius_px_
                                                  : camera.fx() * radius_mm_ / plane->tvec[2];
    const cv::Point2f palm_px = Project(camera, plane->tvec);
    const auto wider = [&](int label) {
      return hands[static_cast<size_t>(label - 1)]->palm_radius > params_.nearer_ratio * expected;
    };
    int named = 0, under = 0;
    for (size_t i = 0; i < hands.size(); ++i)
      if (hands[i] == marker) named = static_cast<int>(i) + 1;
    const cv::Point palm(static_cast<int>(std::lround(palm_px.x)),
                         static_cast<int>(std::lround(palm_px.y)));
    if (cv::Rect(0, 0, labels_.cols, labels_.rows).contains(palm)) under = labels_.at<uint8_t>(palm);
    if (under == 0) {
      marker_label = named;
    } else if (under != named) {
      // Another hand over the palm centre: a nearer one when wider, else the marker.
      marker_label = wider(under) ? named : under;
    } else {
      // The named marker itself, wider: its forearm (wider than a palm seen edge on) or a
      // hand beside it when the wide palm is off the marker's, a nearer hand joined to it
      // when the pixels split off as that hand's would cover the marker's palm.
      const Hand& h = *hands[static_cast<size_t>(under - 1)];
      const cv::Point2f off = h.palm_center - palm_px;
      const bool over = off.dot(off) <= std::pow(params_.split_reach * h.palm_radius, 2);
      if (wider(under) && over)
        split_label = under;
      else
        marker_label = under;
    }
    if (marker_label > 0 && plane->measured) {
      // What this frame's measured pose says of the marker's palm: its width in pixels,
      // and, when it is whole (not cut by a hand in front), its radius in mm.
      const float r = hands[static_cast<size_t>(marker_label - 1)]->palm_radius;
      if (r >= 0.9 * expected)
        radius_mm_ += params_.radius_smoothing * (r * plane->tvec[2] / camera.fx() - radius_mm_);
      marker_radius_px_ = std::max(marker_radius_px_, r);
    }
  }
  for (size_t i = 0; i < hands.size(); ++i) {
    const Hand& hand = *hands[i];
    const int label = static_cast<int>(i) + 1;
    const cv::Rect box = boxes_[i] & cv::Rect(0, 0, labels_.cols, labels_.rows);
    if (on_plane && (label == marker_label || label == split_label))
      FillOnPlane(label, box, *plane, camera);
    if (hand.palm_radius > 0 && label != marker_label) {
      const float distance = static_cast<float>(camera.fx() * radius_mm_ / hand.palm_radius);
      if (label == split_label)
        FillFacing(label, box, distance, hand.palm_center, params_.split_reach * hand.palm_radius);
      else
        FillFacing(label, box, distance);
    }
  }
  // Coverage: 255 inside, less within soft_edge_px of the border (a box blur of the hands,
  // kept inside them).
  cv::compare(depth_, 0, coverage_, cv::CMP_GT);
  if (params_.soft_edge_px > 0) {
    const int k = 2 * params_.soft_edge_px + 1;
    cv::blur(coverage_, soft_, {k, k});
    soft_.copyTo(coverage_, coverage_);
  }
}

void HandOccluder::FillOnPlane(int label, const cv::Rect& box, const Plane& plane,
                               const CameraModel& camera) {
  cv::Matx33d r;
  cv::Rodrigues(plane.rvec, r);
  // The palm plane in the camera: n . X = n . t + height, n the palm normal.
  const cv::Vec3d n(r(0, 2), r(1, 2), r(2, 2));
  const double origin = n.dot(plane.tvec), skin = origin + plane.surface_mm;
  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy();
  const cv::Rect frame(0, 0, labels_.cols, labels_.rows);
  const auto project = [&](const cv::Vec3d& hand_point, double* distance) {
    const cv::Vec3d c = r * hand_point + plane.tvec;
    *distance = c[2];
    return Project(camera, c);
  };
  // Fingers of the outstretched model with no skin anywhere along them in the image (and
  // in the frame): curled up over their knuckle.
  std::vector<Curl>& curls = curls_;
  curls.clear();
  const bool relief = !relief_.height.empty();
  for (size_t f = 0; relief && f < 5; ++f) {
    const cv::Vec3d knuckle(relief_.knuckles[f]), tip(relief_.tips[f]);
    bool in_frame = false, skin_along = false;
    for (double t : {0.4, 0.6, 0.8, 1.0}) {
      cv::Vec3d p = knuckle + t * (tip - knuckle);
      p[2] = relief_.At(p[0], p[1]);
      double d = 0;
      const cv::Point2f q = project(p, &d);
      const cv::Point pixel(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
      if (d <= 0 || !frame.contains(pixel)) continue;
      in_frame = true;
      skin_along = skin_along || labels_.at<uint8_t>(pixel) != 0;
    }
    if (!in_frame || skin_along) continue;
    const cv::Vec3d middle(knuckle[0], knuckle[1], plane.surface_mm + params_.curled_height_mm);
    double d = 0;
    const cv::Point2f centre = project(middle, &d);
    if (d <= 0) continue;
    const double radius = params_.curl_reach * cv::norm(tip - knuckle) * fx / d;
    curls.push_back({centre, static_cast<float>(radius * radius)});
  }
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uint8_t* l = labels_.ptr<uint8_t>(y);
    float* z = depth_.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (l[x] != label) continue;
      const cv::Vec3d ray((x - cx) / fx, (y - cy) / fy, 1);
      const double nd = n.dot(ray);
      if (std::abs(nd) < 1e-3) {
        z[x] = static_cast<float>(plane.tvec[2]);
        continue;
      }
      double distance = (skin - params_.palm_behind_mm) / nd;
      // Onto the relief: where the ray meets the plane at the height found, the relief's
      // height there, twice.
      for (int k = 0; relief && k < 2 && distance > 0; ++k) {
        const cv::Vec3d on_hand = r.t() * (distance * ray - plane.tvec);
        distance = (origin + relief_.At(on_hand[0], on_hand[1]) - params_.palm_behind_mm) / nd;
      }
      const cv::Point2f p(static_cast<float>(x), static_cast<float>(y));
      for (const Curl& c : curls) {
        const cv::Point2f d = p - c.centre;
        if (d.dot(d) <= c.radius2)
          distance = std::min(distance, (skin + params_.curled_height_mm) / nd);
      }
      z[x] = static_cast<float>(distance > 0 ? distance : plane.tvec[2]);
    }
  }
}

void HandOccluder::FillFacing(int label, const cv::Rect& box, float distance, cv::Point2f centre,
                              float reach) {
  const float reach2 = reach * reach;
  for (int y = box.y; y < box.y + box.height; ++y) {
    const uint8_t* l = labels_.ptr<uint8_t>(y);
    float* z = depth_.ptr<float>(y);
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (l[x] != label) continue;
      const cv::Point2f d = cv::Point2f(static_cast<float>(x), static_cast<float>(y)) - centre;
      if (reach < 0 || d.dot(d) <= reach2) z[x] = distance;
    }
  }
}

}  // namespace handar
