#include "vision/faces.h"

#include <algorithm>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "core/errors.h"

namespace handar {

std::string FacesCascadePath(const std::string& name) {
  const std::string root = "/usr/share/opencv4/";
  if (name == "lbp_improved") return root + "lbpcascades/lbpcascade_frontalface_improved.xml";
  if (name == "lbp") return root + "lbpcascades/lbpcascade_frontalface.xml";
  if (name == "haar_alt2") return root + "haarcascades/haarcascade_frontalface_alt2.xml";
  return root + "haarcascades/haarcascade_frontalface_default.xml";
}

FaceExcluder::FaceExcluder(const FaceParams& params) : params_(params) {
  ValidateParams(params_, "faces");
  if (!params_.enabled) return;
  cascade_ = std::make_unique<cv::CascadeClassifier>();
  const std::string path = FacesCascadePath(params_.cascade);
  if (!std::filesystem::is_regular_file(path) || !cascade_->load(path))
    throw InputError("faces: cannot load the face cascade " + path +
                     " (Debian package opencv-data; or set faces.enabled to false)");
}

FaceExcluder::~FaceExcluder() = default;

void FaceExcluder::Detect(const cv::Mat& bgr, const std::vector<Hand>& hands) {
  cv::cvtColor(bgr, grey_, cv::COLOR_BGR2GRAY);
  const double scale = std::min(1.0, static_cast<double>(params_.detect_width) / bgr.cols);
  if (scale < 1)
    cv::resize(grey_, small_, cv::Size(), scale, scale, cv::INTER_AREA);
  else
    grey_.copyTo(small_);
  cv::equalizeHist(small_, small_);
  const int least = std::max(12, static_cast<int>(params_.min_face * small_.cols));
  cascade_->detectMultiScale(small_, found_, params_.scale_step, params_.min_neighbors, 0,
                             cv::Size(least, least));
  for (cv::Rect& r : found_)
    r = cv::Rect(cvRound(r.x / scale), cvRound(r.y / scale), cvRound(r.width / scale),
                 cvRound(r.height / scale));
  const auto is_hand = [&](const cv::Rect& r) {
    for (const Hand& hand : hands) {
      int inside = 0;
      for (const Fingertip& tip : hand.fingertips) inside += r.contains(tip.position);
      if (inside >= params_.hand_tips) return true;
    }
    return false;
  };
  found_.erase(std::remove_if(found_.begin(), found_.end(), is_hand), found_.end());
}

int FaceExcluder::Observe(const cv::Mat& bgr, bool sequence, const std::vector<Hand>& hands) {
  CV_Assert(bgr.type() == CV_8UC3 && !bgr.empty());
  if (!params_.enabled) return 0;
  if (!sequence) {
    Detect(bgr, hands);
    faces_.clear();
    for (const cv::Rect& r : found_) faces_.push_back({r, 0});
    frame_ = 0;
    return static_cast<int>(faces_.size());
  }
  for (Face& face : faces_) ++face.age;
  const bool search = SearchDue(true);
  ++frame_;
  if (search) {
    Detect(bgr, hands);
    // A face found again replaces the older ones it overlaps (this search's are of age 0).
    for (const cv::Rect& r : found_) {
      faces_.erase(std::remove_if(faces_.begin(), faces_.end(),
                                  [&](const Face& f) { return f.age > 0 && (f.box & r).area() > 0; }),
                   faces_.end());
      faces_.push_back({r, 0});
    }
  }
  faces_.erase(std::remove_if(faces_.begin(), faces_.end(),
                              [&](const Face& f) { return f.age > params_.hold_frames; }),
               faces_.end());
  return static_cast<int>(faces_.size());
}

void FaceExcluder::Remove(cv::Mat* mask) const {
  CV_Assert(mask->type() == CV_8UC1);
  for (const Face& face : faces_) {
    const cv::Rect& b = face.box;
    const double half_w = params_.grow_width * b.width / 2;
    const double top = b.y - params_.grow_up * b.height, bottom = b.y + params_.grow_height * b.height;
    const double half_h = (bottom - top) / 2;
    const cv::Point centre(cvRound(b.x + b.width / 2.0), cvRound(top + half_h));
    cv::ellipse(*mask, centre, cv::Size(cvRound(half_w), cvRound(half_h)), 0, 0, 360,
                cv::Scalar(0), cv::FILLED);
  }
}

std::vector<cv::Rect> FaceExcluder::faces() const {
  std::vector<cv::Rect> boxes;
  for (const Face& face : faces_) boxes.push_back(face.box);
  return boxes;
}

}  // namespace handar
